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
# PLACEHOLDER GAINS: K_i (8x2) = 0 and L = -1 * I_8 only make the file valid;
# they are to be replaced by designed gains.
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
  estimator: luenberger
  luenberger:
    augmented: true           # n = n_x + n_d = 8
    L: {eye: 8, scale: -1}    # PLACEHOLDER: L_ij = -c I_8 with c = 1
    z0: 0                     # zero initial estimate (8 entries)

agents:
  - id: 1
    luenberger:
      K: [[0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0]]   # PLACEHOLDER 8x2
  - id: 2
    luenberger:
      K: [[0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0]]   # PLACEHOLDER 8x2
  - id: 3
    luenberger:
      K: [[0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0]]   # PLACEHOLDER 8x2
  - id: 4
    luenberger:
      K: [[0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0]]   # PLACEHOLDER 8x2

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
