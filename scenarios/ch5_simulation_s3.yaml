# Beyond the thesis: the estimator assumes s = 3 of l = 4 against the two-encoder attack (reading 118).
extends: ch5_simulation.yaml
name: ch5_simulation_s3
description: >-
  Beyond the thesis: the estimator assumes s = 3 of l = 4 against the two-encoder attack (reading 118).
agents:
  - id: 1
    algorithm: secure_kfilter
    secure_kfilter:
      control: open_loop
      input: {offset: 0, amplitude: 0.004, omega: 1, phase: 0}
      attacked: 3
    actuations: [{channel: 0}]
