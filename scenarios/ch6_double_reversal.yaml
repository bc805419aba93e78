# Case the thesis does not run: both actuators of follower 2 reversed at 10 s, no other fault
# (thesis-notes row 222; with the other §6.5 faults the run already fails at 2.938 s).
extends: ch6_containment.yaml
name: ch6_double_reversal
description: >-
  Both actuators of follower 2 reversed at 10 s.
attacks:
  - {name: reversal_2_1, kind: actuator_fault, links: ["actuation:2->plant#1"], elements: [0], from: 10, delta: -1}
  - {name: reversal_2_2, kind: actuator_fault, links: ["actuation:2->plant#1"], elements: [1], from: 10, delta: -1}
