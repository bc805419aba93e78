# Ablation: Experiment 2 under the attack with mu = 5, violating (5.24).
extends: ch5_experiment2_attacked.yaml
name: ch5_experiment2_attacked_mu5
description: >-
  Ablation: Experiment 2 under the attack with mu = 5, violating (5.24).
agents:
  - id: 1
    algorithm: secure_kfilter
    secure_kfilter:
      control: backstepping
      desired: {offset: 0, amplitude: 0.5, omega: 1, phase: 0}
      mu: 5
    actuations: [{channel: 0}]
