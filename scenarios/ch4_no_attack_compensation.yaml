# Figure 4.5: section 4.6 without attack compensation. Same plant, seed,
# attacks and gains as ch4_power_grid.yaml; v_i = 0 (no (4.21)-(4.22)).
extends: ch4_power_grid.yaml
name: ch4_no_attack_compensation
description: >-
  Ablation of Figure 4.5: ch4_power_grid without the adaptive deception
  compensation (v_i = 0).
agent_defaults:
  event_resilient:
    compensation: none
