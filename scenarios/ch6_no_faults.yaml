# Ablation: §6.5 without the actuator faults (completes; reading 201-N21 duration).
extends: ch6_containment.yaml
name: ch6_no_faults
description: >-
  ch6_containment without actuator faults.
attacks: []
