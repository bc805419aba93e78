# Flagship scenario: the four-DEG power grid of thesis section 4.6
# (IEEE 4-bus distribution line, distributed energy generators), with the
# distributed Luenberger estimator (1.3) on the augmented model z = [x; d].
#
#   x' = A x + B d,   d' = S d + gamma,   y_i = C_i x + D_i d,  i = 1..4
#
# Provenance of every number (thesis section 4.6 unless noted):
#   A, S, B = I_4, gamma_m = 0.1 (noise bound_sq), ring Laplacian: as printed.
#   D_i: printed as a 4x2 matrix, but y_i is in R^2 and n_d = 4, so D_i must be
#        2x4; we use the TRANSPOSE of the printed matrix, for every sensor.
#   C_i: sensor i measures state coordinates i and i+1 (mod 4); the thesis
#        prints C_4 = [[0,0,0,1],[1,0,0,0]].
#   F:   the thesis also prints "F = I_4" (the attack/fault input matrix of
#        (4.1)); resbed's F is the control input matrix and the estimation
#        study has no control input, so F is omitted (n_u = 0).
#   x0:  "x_i(0) = 5" -> x(0) = [5, 5, 5, 5].
#   d0:  the thesis prints d_i(0) = [0.3 0.3 0.3]^T (3 entries although
#        n_d = 4); we use [0.3, 0.3, 0.3, 0.3].
#   DoS: one attack on the estimate link 1 -> 2 over [10, 15) s (the thesis'
#        random interval set H_j is not reproduced here).
# Gains: K_i and L = -6 I_8 from tools/design_flagship_gains.py (a CARE
# design on the stacked augmented model, distributed per agent; slowest
# continuous error mode -1.84/s, sampled spectral radius 0.99817 at h = 1 ms,
# stable also with neighbour values one step late). The LMI design of the
# thesis comes with the LMI layer.
name: grid_luenberger
description: >-
  Thesis section 4.6 four-DEG grid, distributed Luenberger estimation on the
  augmented state [x; d], DoS on estimate link 1->2 during [10, 15) s.
duration: 30        # [s]
step: 0.001         # [s] lockstep sample interval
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

# Merged into every agent (agent keys win).
agent_defaults:
  algorithm: luenberger
  luenberger:
    augmented: true           # n = n_x + n_d = 8
    L: {eye: 8, scale: -6}    # L_ij = -6 I_8 (consensus gain; sign as in (1.3))
    z0: 0                     # zero initial estimate (8 entries)

agents:
  - id: 1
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
  - name: dos_estimate_1_to_2
    kind: dos
    links: ["estimate:1->2"]
    intervals: [[10, 15]]

recording:
  every: 10

lockstep:
  step_timeout: 10
  discovery_timeout: 30

# LMI design of the gains (docs/lmi.md): `resbed design scenarios/grid_luenberger.yaml`
# (He{P A_cl} + 2 alpha P < -margin I, I <= P_i <= bound I, minimise the gain bound).
design: {kind: luenberger_decay, decay: 0.5, margin: 1.0e-3, bound: 100}
