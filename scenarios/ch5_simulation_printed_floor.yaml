# Ablation, the simple observable choice: varpi from y_eta - xhat1 against psi (5.21) as printed (reading 107).
extends: ch5_simulation.yaml
name: ch5_simulation_printed_floor
description: >-
  Ablation, the simple observable choice: varpi from y_eta - xhat1 against psi (5.21) as printed (reading 107).
agents:
  - id: 1
    algorithm: secure_kfilter
    secure_kfilter:
      control: open_loop
      input: {offset: 0, amplitude: 0.004, omega: 1, phase: 0}
      monitoring: output_residual_printed_floor
    actuations: [{channel: 0}]
