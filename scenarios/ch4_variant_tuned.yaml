# VARIANT (not the thesis as printed), on top of ch4_variant_compensation_sign.yaml:
# also eps_i = 0.5 instead of the printed 0.005 in (4.21). The smoothing
# width of v_i is then |W_i delta_i| ~ sqrt(eps_i)/epshat_i ~ 0.3 instead of
# 0.03, so measurement noise no longer makes v_i switch between +-epshat_i phi
# before the attack starts (docs/results.md).
extends: ch4_variant_compensation_sign.yaml
name: ch4_variant_tuned
description: >-
  Labelled variant of ch4_power_grid: the sign of the proof in (4.21) and
  eps_i = 0.5.
agent_defaults:
  event_resilient:
    epsilon: 0.5
