# Thesis section 5.5.1, Experiment 1 (state estimation), simulated: the arm
# "is programmed to follow a desired trajectory" (not printed) while encoders
# 2 and 4 are attacked by a = [0 5 0 5] from t = 0; x(0) = [0.2, 0], filters
# at zero, mu = 50, k1 = 2, k2 = 1. The program is read as the computed-torque
# feedforward along x1d = 0.2 cos t (reading 122), known to the estimator as
# its input u; it does not use the estimate.
extends: ch5_simulation.yaml
name: ch5_experiment1
description: >-
  Experiment 1 (simulated): the arm follows x1d = 0.2 cos t by a feedforward
  torque program while the secure estimator identifies the attack on
  encoders 2 and 4.
plant:
  x0: [0.2, 0]
agents:
  - id: 1
    algorithm: secure_kfilter
    secure_kfilter:
      control: feedforward
      desired: {offset: 0, amplitude: 0.2, omega: 1, phase: 1.5707963267948966}
    actuations: [{channel: 0}]
