# Beyond the thesis: a = 5 on encoders 2 and 4 from t = 10 s (support not constant, outside Assumption 5.2.1; reading 119).
extends: ch5_simulation.yaml
name: ch5_simulation_late_attack
description: >-
  Beyond the thesis: a = 5 on encoders 2 and 4 from t = 10 s (support not constant, outside Assumption 5.2.1; reading 119).
attacks:
  - {name: sparse_late_2_4, kind: sparse, links: ["measurement:plant->1"], channels: [1, 3], from: 10, signal: "5"}
