# Periodic communication for ch4_variant_tuned.yaml: a transmission in every step.
extends: ch4_variant_tuned.yaml
name: ch4_variant_tuned_periodic
description: >-
  ch4_variant_tuned with periodic communication (every step).
agent_defaults:
  event_resilient:
    trigger: periodic
