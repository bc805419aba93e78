# Attack gallery: every attack kind of the middlebox at least once, on the
# flagship grid scenario (scenarios/grid_luenberger.yaml: same A, B, S, C_i,
# D_i, topology and gains), shortened to 3 s. Two changes, both needed to
# reach every channel kind:
#   * F = e_1 with agent 1 driving input channel 0 with u = 0.2, so that an
#     actuation link exists (the estimator does not model F u; the gallery
#     is about attacks, not estimation quality);
#   * agent 1's sensor is written as two one-row channels (the same C_1, D_1),
#     so that a sparse attack can hit one encoder of the two.
# See docs/attacks.md for every kind and key. The attacks act in the order
# they are listed (each sees the sample as the previous one left it).
name: attack_gallery
description: >-
  Every attack kind (dos: intervals, random, Bernoulli, periodic; fdi: bias,
  signal, scale, replace; sparse; replay; actuator_fault; delay) on the
  four-DEG grid.
duration: 3         # [s]
step: 0.001         # [s]
seed: 1

plant:
  model: linear_exosystem
  A:
    - [-0.837,  0.5427,  0,       0     ]
    - [-0.5427, -0.837,  0,       0     ]
    - [ 0,       0,     -0.9851,  0     ]
    - [ 0,       0,      0,      -0.9556]
  B: {eye: 4}
  S:
    - [ 1.5,  0,   -3,    0]
    - [ 0,   -1.5,  0,    3]
    - [ 3,    0,   -1.5,  0]
    - [-3,    0,    1.5,  0]
  x0: 5                       # = [5, 5, 5, 5]
  d0: [0.3, 0.3, 0.3, 0.3]
  noise: {kind: uniform_ball, bound_sq: 0.1}   # gamma_m = 0.1
  integrator: {rtol: 1.0e-8, atol: 1.0e-10, max_internal_step: 0, max_num_steps: 100000}
  F: [[1], [0], [0], [0]]     # one input channel (gallery only: exercises the actuation link)
  sensors:
    - agent: 1                # the same C_1, D_1 split into two channels (two encoders), so that
      channels:               # a sparse attack can hit one of them; the estimator sees the same y_1
        - {C: [[1, 0, 0, 0]], D: [[0.24, 0.42, 0.16, 0.18]]}
        - {C: [[0, 1, 0, 0]], D: [[0.22, 0.4, 0.16, 0.16]]}
    - agent: 2
      C: [[0, 1, 0, 0], [0, 0, 1, 0]]
      D: [[0.24, 0.42, 0.16, 0.18], [0.22, 0.4, 0.16, 0.16]]   # transpose of the printed D_i
    - agent: 3
      C: [[0, 0, 1, 0], [0, 0, 0, 1]]
      D: [[0.24, 0.42, 0.16, 0.18], [0.22, 0.4, 0.16, 0.16]]   # transpose of the printed D_i
    - agent: 4
      C: [[0, 0, 0, 1], [1, 0, 0, 0]]
      D: [[0.24, 0.42, 0.16, 0.18], [0.22, 0.4, 0.16, 0.16]]   # transpose of the printed D_i

topology:
  laplacian:
    - [ 2, -1,  0, -1]
    - [-1,  2, -1,  0]
    - [ 0, -1,  2, -1]
    - [-1,  0, -1,  2]

# Merged into every agent (agent keys win).
agent_defaults:
  algorithm: luenberger
  luenberger:
    augmented: true           # n = n_x + n_d = 8
    L: {eye: 8, scale: -6}    # L_ij = -6 I_8 (consensus gain; sign as in (1.3))
    z0: 0                     # zero initial estimate (8 entries)

agents:
  - id: 1
    actuations: [{channel: 0, nominal: 0.2}]   # constant input u = 0.2 on channel 0
    luenberger:
      K:   # 8x2, tools/design_flagship_gains.py
        - [3.38948, -3.08578]
        - [0.0194677, 4.71064]
        - [-0.915123, -2.3648]
        - [-0.175634, 1.85915]
        - [4.30156, -4.50415]
        - [1.14491, 11.0217]
        - [1.1189, -7.42041]
        - [-1.72126, 11.4017]
  - id: 2
    luenberger:
      K:   # 8x2, tools/design_flagship_gains.py
        - [-3.30562, -1.38006]
        - [4.80025, 0.0568289]
        - [-2.49387, 2.9898]
        - [2.03044, 0.898746]
        - [-4.94126, -4.48921]
        - [11.7875, 4.3936]
        - [-8.00409, -1.6845]
        - [12.3519, 7.08045]
  - id: 3
    luenberger:
      K:   # 8x2, tools/design_flagship_gains.py
        - [-1.5999, -3.80847]
        - [0.146442, 1.41324]
        - [2.86072, -1.9688]
        - [1.07003, 6.25166]
        - [-4.92633, -8.53902]
        - [5.15935, 13.1826]
        - [-2.26819, -10.4453]
        - [8.03063, 17.3594]
  - id: 4
    luenberger:
      K:   # 8x2, tools/design_flagship_gains.py
        - [-4.02831, 3.60932]
        - [1.50285, -0.0701458]
        - [-2.09787, -0.786047]
        - [6.42294, -0.346921]
        - [-8.97613, 4.73868]
        - [13.9483, 0.379161]
        - [-11.029, 1.70258]
        - [18.3095, -2.67144]

attacks:
  # --- denial of service (chapter 4) --------------------------------------
  - name: dos_intervals           # explicit list of section 4.6 style
    kind: dos
    links: ["estimate:1->2"]
    intervals: [[0.5, 0.8], [2.0, 2.1]]
  - name: dos_random              # aperiodic windows from the seed
    kind: dos
    links: ["estimate:3->4", "estimate:4->3"]
    random: {min_duration: 0.05, max_duration: 0.15, min_gap: 0.2, max_gap: 0.5, start: 0.1, end: 2.9}
  - name: dos_bernoulli           # each sample lost with probability 0.3
    kind: dos
    links: ["estimate:2->3"]
    intervals: [[1.0, 2.0]]
    probability: 0.3
  - name: dos_jamming             # periodic jamming of sensor 2
    kind: dos
    links: ["measurement:plant->2"]
    periodic: {period: 0.5, on_time: 0.1, phase: 0.25}
  # --- deception (chapters 3 and 4) -----------------------------------------
  - name: fdi_bias                # constant bias on encoder 0 of sensor 1
    kind: fdi
    links: ["measurement:plant->1"]
    channels: [0]
    intervals: [[1.0, 1.5]]
    bias: 0.5
  - name: fdi_signal              # time function, switched on at t = 2 s
    kind: fdi
    links: ["estimate:4->1"]
    from: 2.0
    signal: "2 + sin(pi*t + 0.2)"
  - name: fdi_scale
    kind: fdi
    links: ["measurement:plant->3"]
    intervals: [[0.3, 0.6]]
    scale: 0.5
  - name: fdi_replace
    kind: fdi
    links: ["estimate:1->4"]
    intervals: [[2.2, 2.4]]
    value: 0
  # --- sparse sensor attack (chapter 5): unbounded ramp on encoder 1 of sensor 1
  - name: sparse_ramp
    kind: sparse
    links: ["measurement:plant->1"]
    channels: [1]
    from: 1.5
    signal: "4*(t - 1.5)"
  # --- replay: record sensor 4 over [0.2, 0.7), play it back from 1.5 s -----
  - name: replay_sensor_4
    kind: replay
    links: ["measurement:plant->4"]
    record: [0.2, 0.7]
    play_at: 1.5
  # --- actuator fault (chapter 6, (6.3)): reversal from T = 1 s -------------
  - name: actuator_reversal
    kind: actuator_fault
    links: ["actuation:1->plant#0"]
    from: 1.0
    delta: -1
  # --- delay: sensor 3 and estimate 2->1 consumed 50 steps late -------------
  - name: delay_50
    kind: delay
    links: ["measurement:plant->3", "estimate:2->1"]
    intervals: [[1.2, 1.8]]
    steps: 50

recording:
  every: 1

lockstep:
  step_timeout: 10
  discovery_timeout: 30
