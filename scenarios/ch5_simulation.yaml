# Thesis section 5.5, the simulation study: the single-link arm (5.4) with
# four encoders, encoders 2 and 4 attacked by a = [0 5 0 5] from t = 0, the
# secure estimator (5.5)-(5.23) with mu = 50, k1 = 2, k2 = 1, alpha(j) = j + 1,
# open-loop input u = 0.004 sin t. gamma: white noise bounded by 0.1, per unit
# inertia (reading 101 of docs/thesis-notes.md; the torque reading is
# ch5_simulation_torque.yaml). Monitoring: the observable model residual
# (reading 107); the printed varpi with the true x1 is ch5_simulation_diagnostic.yaml.
# Full length: 200000 steps of h = 1e-4 s (reading 110).
name: ch5_simulation
description: >-
  Section 5.5 simulation study: secure K-filter estimation of the robot arm
  under the sparse attack a = [0 5 0 5] on encoders 2 and 4.
duration: 20
step: 1.0e-4
seed: 5
plant:
  model: robot_arm
  J: 8.5e-5
  m: 0.08
  phi: 0.055
  g: 9.8
  disturbance_scale: per_unit_inertia
  disturbance_bound: 0.1
  x0: [0.6, 0]
  encoders: 4
  integrator: {rtol: 1.0e-10, atol: 1.0e-12}
topology:
  adjacency: [[0]]
agents:
  - id: 1
    algorithm: secure_kfilter
    secure_kfilter:
      attacked: 2
      order: lexicographic
      mu: 50
      k: [2, 1]
      beta: 0.1
      monitoring: model_residual
      alpha_offset: 1
      alpha_slope: 1
      velocity_bound: 20
      control: open_loop
      input: {offset: 0, amplitude: 0.004, omega: 1, phase: 0}
    actuations: [{channel: 0}]
attacks:
  - {name: sparse_2_4, kind: sparse, links: ["measurement:plant->1"], channels: [1, 3], signal: "5"}
recording: {every: 10}
