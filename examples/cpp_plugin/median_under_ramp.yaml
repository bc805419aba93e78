# Four agents on a ring measure the same decaying state x (x' = -0.2 x) and
# agree on it with the plugin's resilient median consensus, while the
# plugin's stealthy ramp corrupts agent 1's estimate on its way to agent 2
# (never more than 0.3 above the truth: below a residual threshold of 0.5).
# Build the plugin into build/ next to this file first (README there).
name: median_under_ramp
duration: 2
step: 0.01
seed: 7
plugins: [build/libresbed_example_kinds.so]
plant:
  model: linear_exosystem
  A: [[-0.2]]
  S: []
  B: []
  x0: [2]
  sensors:
    - {agent: 1, C: [[1]]}
    - {agent: 2, C: [[1]]}
    - {agent: 3, C: [[1]]}
    - {agent: 4, C: [[1]]}
topology:
  adjacency:
    - [0, 1, 0, 1]
    - [1, 0, 1, 0]
    - [0, 1, 0, 1]
    - [1, 0, 1, 0]
agent_defaults:
  algorithm: median_consensus
  median_consensus: {gain: 0.5}
agents:
  - {id: 1}
  - {id: 2}
  - {id: 3}
  - {id: 4, median_consensus: {gain: 0.8, z0: [1]}}
attacks:
  - name: ramp
    kind: stealthy_ramp
    links: ["estimate:1->2"]
    from: 0.5
    rate: 0.5
    cap: 0.3
