# Figure 4.4's ablation for the labelled VARIANT (ch4_variant_compensation_sign.yaml):
# the same run without the disturbance observer (dhat_i = 0).
extends: ch4_variant_compensation_sign.yaml
name: ch4_variant_no_disturbance_rejection
description: >-
  ch4_variant_compensation_sign without the distributed disturbance observer.
agent_defaults:
  event_resilient:
    disturbance_observer: false
