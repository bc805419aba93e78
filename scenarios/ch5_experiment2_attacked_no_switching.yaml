# Ablation: Experiment 2 under the attack without switching, all four encoders averaged (reading 117).
extends: ch5_experiment2_attacked.yaml
name: ch5_experiment2_attacked_no_switching
description: >-
  Ablation: Experiment 2 under the attack without switching, all four encoders averaged (reading 117).
agents:
  - id: 1
    algorithm: secure_kfilter
    secure_kfilter:
      control: backstepping
      desired: {offset: 0, amplitude: 0.5, omega: 1, phase: 0}
      attacked: 0
      switching: false
    actuations: [{channel: 0}]
