# Figure 4.4's ablation for ch4_variant_tuned.yaml: no disturbance observer.
extends: ch4_variant_tuned.yaml
name: ch4_variant_tuned_no_disturbance_rejection
description: >-
  ch4_variant_tuned without the distributed disturbance observer.
agent_defaults:
  event_resilient:
    disturbance_observer: false
