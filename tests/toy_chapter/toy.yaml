# The toy chapter's scenario (tests/toy_chapter/toy_kinds.hpp): one
# integrator tracked by agent 1 towards the ramp agent 2 (no sensor) sends,
# with a DoS on the reference link and one on the actuation link.
name: toy
duration: 0.3
step: 0.01
seed: 3
plant:
  model: toy_integrators
  x0: [0.5]
  sensed_by: [1]
topology:
  adjacency: [[0, 1], [0, 0]]      # agent 1 receives from agent 2
agents:
  - id: 1
    algorithm: toy_tracker
    toy_tracker: {gain: 4, reference_from: 2}
    actuations: [{channel: 0}]
  - id: 2
    algorithm: toy_reference
    toy_reference: {value: 1, slope: 2}
attacks:
  - {name: jam_reference, kind: dos, links: ["estimate:2->1"], intervals: [[0.045, 0.075]]}
  - {name: jam_actuator, kind: dos, links: ["actuation:1->plant#0"], intervals: [[0.095, 0.115]]}
recording: {every: 1}
