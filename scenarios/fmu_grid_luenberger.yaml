# The flagship (scenarios/grid_luenberger.yaml) with its plant as an FMI 2.0
# FMU: the same four-DEG grid, x' = A x + d, d' = S d + gamma, y_i = C_i x + D d,
# exported as build/fmu/linear_exosystem.fmu, which the build makes from the C
# source tests/fmu/linear_exosystem.c (target test_fmus, part of the default
# build: `cmake --build build --target test_fmus`). The agents are the
# flagship's distributed Luenberger estimators; they are designed with the
# linear model, given here as plant.agents_model (its sensors and inputs must
# match the FMU's). Model Exchange through resbed's CVODE with the flagship's
# tolerances; `--set plant.interface=co_simulation` runs the FMU's own RK4
# (10 substeps per 1 ms step) through fmi2DoStep instead. docs/scenarios.md
# "A plant from an FMU".
name: fmu_grid_luenberger
description: >-
  grid_luenberger with its plant as an FMI 2.0 FMU (Model Exchange), the
  estimators designed with the linear model; DoS on estimate link 1->2 during [10, 15) s.
duration: 30        # [s]
step: 0.001         # [s] lockstep sample interval
seed: 1

plant:
  model: fmu
  path: ../build/fmu/linear_exosystem.fmu
  interface: model_exchange
  parameters:                 # the flagship's A (the FMU's start values are the same)
    - {name: "A[1,1]", value: -0.837}
    - {name: "A[1,2]", value: 0.5427}
    - {name: "A[2,1]", value: -0.5427}
    - {name: "A[2,2]", value: -0.837}
    - {name: "A[3,3]", value: -0.9851}
    - {name: "A[4,4]", value: -0.9556}
  sensors:
    - {agent: 1, channels: [[y1_1, y1_2]]}
    - {agent: 2, channels: [[y2_1, y2_2]]}
    - {agent: 3, channels: [[y3_1, y3_2]]}
    - {agent: 4, channels: [[y4_1, y4_2]]}
  state_names: [x1, x2, x3, x4, d1, d2, d3, d4]
  compared_states: 4          # the agents' estimates are compared with x (mse metrics)
  noise: {kind: uniform_ball, bound_sq: 0.1, inputs: [gamma1, gamma2, gamma3, gamma4]}
  integrator: {rtol: 1.0e-8, atol: 1.0e-10, max_internal_step: 0, max_num_steps: 100000}
  agents_model:               # the model the Luenberger estimators (1.3) are designed with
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
