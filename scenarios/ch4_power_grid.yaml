# Chapter 4 of the thesis, section 4.6: event-based resilient distributed
# estimation of the four-DEG power grid under aperiodic DoS on the
# agent-to-agent links and a deception attack f(t) = 2 + sin(pi t + 0.2) from
# t = 20 s, entering the plant through F (4.1).
#
#   x' = A x + B d + F f(t),   d' = S d + gamma,   y_i = C_i x + D_i d
#
# Every agent runs (4.17)-(4.22) with the event-based communication
# (4.4)-(4.8), (4.13) (agents/event_resilient_estimator.hpp). Parameters as
# printed in section 4.6; the readings of garbled or missing values (F, D_i,
# d0, sigma, varpi0, the sign of (4.21)) are in docs/thesis-notes.md.
# The gains K_i, G_i, M_i, J_i come from the LMI of Theorem 4.5.1
# (`resbed design scenarios/ch4_power_grid.yaml`), see gains_file below.
name: ch4_power_grid
description: >-
  Thesis section 4.6: event-triggered resilient estimation of the IEEE 4-bus
  grid, DoS intervals H_j on every agent-to-agent link, deception attack
  f(t) = 2 + sin(pi t + 0.2) on the plant input from 20 s (equations as printed).
duration: 30        # [s], the horizon of Figures 4.3-4.7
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
  F: [[1], [1], [1], [1]]     # F = 1_4: the deception input (printed "F = I_4", see docs/thesis-notes.md)
  noise: {kind: uniform_ball, bound_sq: 0.1}   # gamma_m = 0.1
  integrator: {rtol: 1.0e-8, atol: 1.0e-10, max_internal_step: 0, max_num_steps: 100000}
  sensors:
    - agent: 1
      C: [[1, 0, 0, 0], [0, 1, 0, 0]]
      D: [[0.24, 0.42, 0.16, 0.18], [0.22, 0.4, 0.16, 0.16]]   # transpose of the printed D_i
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

gains_file: gains/ch4_power_grid.yaml   # K, G, M, J per agent (resbed design, Theorem 4.5.1)

# Merged into every agent (agent keys win).
agent_defaults:
  algorithm: event_resilient
  event_resilient:
    x0: 0                     # estimates start at zero (plant x(0) = 5)
    d0: 0
    eps_hat0: 0
    compensation: adaptive    # (4.21)-(4.22)
    compensation_sign: -1     # (4.21) as printed
    a1: 0.03
    a2: 0.25
    epsilon: 0.005
    phi: "tanh(0.2*t)"
    disturbance_observer: true
    trigger: event            # (4.7)
    rho: 1.1
    q: 0.2
    varsigma: 0.005
    varpi0: 0.01              # > varsigma / rho (not given in the thesis)
    sigma: 0.05               # [s] fixed interval under DoS (not given in the thesis)

agents:
  - id: 1
    actuations: [{channel: 0, nominal: [0]}]   # the input the deception f(t) rides on (nominal u = 0)
    event_resilient:
      W: [[3.7, 1.4]]
  - id: 2
    event_resilient:
      W: [[3.09, 1.56]]
  - id: 3
    event_resilient:
      W: [[1.5, 1.29]]
  - id: 4
    event_resilient:
      W: [[2.78, 1.42]]

attacks:
  - name: dos_H_j              # the random intervals H_j printed in section 4.6
    kind: dos
    links: ["estimate:*"]
    intervals: [[1.54, 2.49], [4.97, 5.88], [6.69, 7.98], [8.05, 8.25], [8.58, 9.09], [10.48, 10.86], [11.16, 12.97], [14.51, 15.24], [15.38, 15.6], [17.2, 17.74], [19.16, 22.38], [23.69, 23.73], [24.59, 25.47], [25.59, 26.22], [26.65, 29.27]]
  - name: deception_f          # f(t) on the plant input channel (through F), from 20 s
    kind: fdi
    links: ["actuation:1->plant#0"]
    from: 20
    signal: "2 + sin(pi*t + 0.2)"

metrics:
  windows: {pre_attack: [10, 20], post_attack: [20, 30]}

recording:
  every: 10

lockstep:
  step_timeout: 10
  discovery_timeout: 30


# LMI design of K_i, G_i, M_i, J_i: Theorem 4.5.1, (4.23) with the equality
# (4.24) for the agents' W_i (docs/lmi.md). Regenerate the gains file with
#   resbed design scenarios/ch4_power_grid.yaml --out scenarios/gains/ch4_power_grid.yaml
design: {kind: event_resilient}
