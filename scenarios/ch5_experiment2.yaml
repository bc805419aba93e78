# Thesis section 5.5.2, Experiment 2 (estimation-based control), simulated,
# attack-free as printed: the backstepping law (5.32)-(5.36) with
# c1 = c2 = 2 on the secure estimate, x(0) = [0.2, 0] (reading 114),
# x1d = 0.5 sin t (not printed: reading 113), z1 = y_eta - x1d (reading 111).
extends: ch5_simulation.yaml
name: ch5_experiment2
description: >-
  Experiment 2 (simulated, attack-free as in the thesis): backstepping
  tracking of x1d = 0.5 sin t on the secure K-filter estimate.
plant:
  x0: [0.2, 0]
agents:
  - id: 1
    algorithm: secure_kfilter
    secure_kfilter:
      control: backstepping
      desired: {offset: 0, amplitude: 0.5, omega: 1, phase: 0}
      c1: 2
      c2: 2
      z1_source: switched_measurement
    actuations: [{channel: 0}]
attacks: []
