# Beyond the thesis: s = 3, encoders 2, 3 and 4 attacked by 5 rad (reading 118).
extends: ch5_simulation.yaml
name: ch5_simulation_s3_three_attacked
description: >-
  Beyond the thesis: s = 3, encoders 2, 3 and 4 attacked by 5 rad (reading 118).
agents:
  - id: 1
    algorithm: secure_kfilter
    secure_kfilter:
      control: open_loop
      input: {offset: 0, amplitude: 0.004, omega: 1, phase: 0}
      attacked: 3
    actuations: [{channel: 0}]
attacks:
  - {name: sparse_2_3_4, kind: sparse, links: ["measurement:plant->1"], channels: [1, 2, 3], signal: "5"}
