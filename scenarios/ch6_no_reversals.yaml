# VARIANT: the §6.5 faults that keep the sign only (delta > 0: 0.7, 0.3, 0.5); completes.
extends: ch6_containment.yaml
name: ch6_no_reversals
description: >-
  VARIANT: ch6_containment with only the loss-of-effectiveness faults.
attacks:
  - {name: fault_1_2, kind: actuator_fault, links: ["actuation:1->plant#0"], elements: [1], from: 5, delta: 0.7}
  - {name: fault_2_1, kind: actuator_fault, links: ["actuation:2->plant#1"], elements: [0], from: 10, delta: 0.3}
  - {name: fault_3_2, kind: actuator_fault, links: ["actuation:3->plant#2"], elements: [1], from: 20, delta: 0.5}
