# Periodic communication for the labelled VARIANT (ch4_variant_compensation_sign.yaml):
# every agent transmits in every step.
extends: ch4_variant_compensation_sign.yaml
name: ch4_variant_periodic
description: >-
  ch4_variant_compensation_sign with periodic communication (every step).
agent_defaults:
  event_resilient:
    trigger: periodic
