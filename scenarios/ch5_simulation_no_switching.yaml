# Ablation (issue 16): without switching, all four encoders averaged (s = 0, one mode; reading 117).
extends: ch5_simulation.yaml
name: ch5_simulation_no_switching
description: >-
  Ablation (issue 16): without switching, all four encoders averaged (s = 0, one mode; reading 117).
agents:
  - id: 1
    algorithm: secure_kfilter
    secure_kfilter:
      control: open_loop
      input: {offset: 0, amplitude: 0.004, omega: 1, phase: 0}
      attacked: 0
      switching: false
    actuations: [{channel: 0}]
