# Ablation, the issue's reference finding: the simple observable choice (y_eta - xhat1 against (5.21) as printed) never switches in closed loop (reading 107).
extends: ch5_experiment2_attacked.yaml
name: ch5_experiment2_attacked_printed_floor
description: >-
  Ablation, the issue's reference finding: the simple observable choice (y_eta - xhat1 against (5.21) as printed) never switches in closed loop (reading 107).
agents:
  - id: 1
    algorithm: secure_kfilter
    secure_kfilter:
      control: backstepping
      desired: {offset: 0, amplitude: 0.5, omega: 1, phase: 0}
      monitoring: output_residual_printed_floor
    actuations: [{channel: 0}]
