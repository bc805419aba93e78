# Figure 4.4: section 4.6 without disturbance rejection. Same plant, seed,
# attacks and gains as ch4_power_grid.yaml; the agents run (4.17) with the
# disturbance observer switched off (dhat = 0, so G_i, J_i are unused).
extends: ch4_power_grid.yaml
name: ch4_no_disturbance_rejection
description: >-
  Ablation of Figure 4.4: ch4_power_grid without the distributed disturbance
  observer (dhat_i = 0).
agent_defaults:
  event_resilient:
    disturbance_observer: false
