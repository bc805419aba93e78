# Labelled diagnostic: varpi = lmin(P0) x~1^2 as printed in (5.22), with the true x1 read from the plant's true angle channel (no real agent has it; reading 106).
extends: ch5_simulation.yaml
name: ch5_simulation_diagnostic
description: >-
  Labelled diagnostic: varpi = lmin(P0) x~1^2 as printed in (5.22), with the true x1 read from the plant's true angle channel (no real agent has it; reading 106).
plant:
  true_angle_channel: true
agents:
  - id: 1
    algorithm: secure_kfilter
    secure_kfilter:
      control: open_loop
      input: {offset: 0, amplitude: 0.004, omega: 1, phase: 0}
      monitoring: true_state_diagnostic
    actuations: [{channel: 0}]
