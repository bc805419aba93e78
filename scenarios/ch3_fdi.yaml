# Thesis chapter 3, section 3.6: three-stage resilient distributed estimation
# under multiple disturbances and FDI attacks (docs/results.md).
# Readings of the garbled text: docs/thesis-notes.md rows 22-38.
# Gains: `resbed design scenarios/ch3_fdi.yaml --out scenarios/gains/ch3_fdi.yaml`.
name: ch3_fdi
description: "Section 3.6: anti-disturbance estimator, optimal detector, detection-triggered attack-resilient estimator; FDI bias 5 on sensors 2-4 from 25 s, 10 on sensor 1 from 50 s"
duration: 100
step: 0.01
seed: 36
topology:
  laplacian:
    - [2, -1, 0, -1]
    - [-1, 2, 0, -1]
    - [-1, -1, 3, -1]
    - [-1, 0, -1, 2]
plant:
  model: ch3_multi_disturbance
  A: [[-0.98, 0.40], [0.15, -0.75]]
  Bw: [[0.16], [0.18]]       # thesis B; w scalar, ||w|| <= beta_1
  G: {eye: 2}                # thesis "G_i = 1": G = I_2 (g(x,t) in R^2)
  g_gain: 1.0                # g(x,t) = sin(10 pi t) x
  h_gain: 0.5                # h(x,t) = 0.5 sin(10 pi t) x
  omega: 31.41592653589793   # 10 pi rad/s
  U1: {eye: 2}
  U2: {eye: 2, scale: 0.5}
  w_bound: 1.0               # beta_1
  v_bound: 1.0               # beta_2
  x0: [5, 5]                 # "x_0 = 5"
  integrator: {rtol: 1.0e-9, atol: 1.0e-11}
  sensors:
    - {agent: 1, C: [[0.82, 0.62]], H: [[1, 1]], Dv: [[0.18]], D1: [[0.22, 0.24]], D2: [[0.24]], S: [[0, -0.1], [0.1, 0]], d0: [4, 4]}
    - {agent: 2, C: [[0.75, 0.60]], H: [[1, 1]], Dv: [[0.12]], D1: [[0.20, 0.20]], D2: [[0.20]], S: [[0, -0.1], [0.1, 0]], d0: [4, 4]}
    - {agent: 3, C: [[0.74, 0.75]], H: [[1, 1]], Dv: [[0.16]], D1: [[0.10, 0.10]], D2: [[0.10]], S: [[0, -1], [1, 0]], d0: [4, 4]}
    - {agent: 4, C: [[0.75, 0.65]], H: [[1, 1]], Dv: [[0.14]], D1: [[0.16, 0.16]], D2: [[0.10]], S: [[0, -0.1], [0.1, 0]], d0: [4, 4]}
agent_defaults:
  algorithm: three_stage
  three_stage:
    M2: 1.0                  # M_2 = I (not given)
    switch_window: 10.0      # observable switch: RMS of delta_i over the last 10 s ...
    switch_level: 0.15       # ... <= 0.15 (noise alone: D_i beta_2 / sqrt(3) <= 0.104)
    switch_min_time: 0.0     # no time gate (a 2 s window alone switched at ~6.7 s, too early: docs/results.md)
    alarm_hold: 0.0          # the detection logic of section 3.4 as written
    substeps: 4
agents: [{id: 1}, {id: 2}, {id: 3}, {id: 4}]
attacks:
  - {name: fdi_sensors_2_3_4, kind: fdi, links: ["measurement:plant->2", "measurement:plant->3", "measurement:plant->4"], from: 25, bias: 5}
  - {name: fdi_sensor_1, kind: fdi, links: ["measurement:plant->1"], from: 50, bias: 10}
recording: {every: 5}
metrics:
  windows:
    pre_attack: [20, 25]
    after_2_3_4: [40, 50]
    after_1: [85, 100]
design:
  kind: ch3_three_stage
  gamma: 0.3                 # requested (infeasible, see the design report)
  gamma_n: 0.3
  gamma_factor: 1.1
  uncertainty: nominal       # variant: the Lipschitz Omega (3.14) is infeasible for every gamma
  decay: 0.2                 # variant: guaranteed decay 0.2 1/s of the nominal error
  M_inf: [[1, 1]]
  margin: 1.0e-3
  p_min: 1.0e-2
  bound: 100
  detector_bound: 10
  varepsilon: 0.05
  M2: 1.0
gains_file: gains/ch3_fdi.yaml
