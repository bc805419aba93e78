# Experiment 2 under the sparse attack a = [0 5 0 5] on encoders 2 and 4 from
# t = 0, which the thesis never ran (reading 115).
extends: ch5_experiment2.yaml
name: ch5_experiment2_attacked
description: >-
  Experiment 2 closed loop under the sparse attack on encoders 2 and 4
  (not run in the thesis).
attacks:
  - {name: sparse_2_4, kind: sparse, links: ["measurement:plant->1"], channels: [1, 3], signal: "5"}
