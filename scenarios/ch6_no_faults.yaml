# Ablation: §6.5 without the actuator faults (completes; thesis-notes row 221 duration).
extends: ch6_containment.yaml
name: ch6_no_faults
description: >-
  ch6_containment without actuator faults.
attacks: []
