# Ablation (issue 16): mu = 5, which violates (5.24) (mu >= 34.47 for beta = 0.1 rad).
extends: ch5_simulation.yaml
name: ch5_simulation_mu5
description: >-
  Ablation (issue 16): mu = 5, which violates (5.24) (mu >= 34.47 for beta = 0.1 rad).
agents:
  - id: 1
    algorithm: secure_kfilter
    secure_kfilter:
      control: open_loop
      input: {offset: 0, amplitude: 0.004, omega: 1, phase: 0}
      mu: 5
    actuations: [{channel: 0}]
