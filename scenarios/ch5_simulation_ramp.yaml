# Beyond the thesis: the unbounded ramp a_i(t) = 5 + 2t on encoders 2 and 4 (reading 119).
extends: ch5_simulation.yaml
name: ch5_simulation_ramp
description: >-
  Beyond the thesis: the unbounded ramp a_i(t) = 5 + 2t on encoders 2 and 4 (reading 119).
attacks:
  - {name: sparse_ramp_2_4, kind: sparse, links: ["measurement:plant->1"], channels: [1, 3], signal: "5 + 2*t"}
