# Labelled diagnostic: Experiment 2 under the attack with the printed varpi and the true x1 (reading 106).
extends: ch5_experiment2_attacked.yaml
name: ch5_experiment2_attacked_diagnostic
description: >-
  Labelled diagnostic: Experiment 2 under the attack with the printed varpi and the true x1 (reading 106).
plant:
  true_angle_channel: true
agents:
  - id: 1
    algorithm: secure_kfilter
    secure_kfilter:
      control: backstepping
      desired: {offset: 0, amplitude: 0.5, omega: 1, phase: 0}
      monitoring: true_state_diagnostic
    actuations: [{channel: 0}]
