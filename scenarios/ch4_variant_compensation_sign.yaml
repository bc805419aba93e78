# VARIANT (not the thesis as printed): (4.21) with the opposite sign,
# v_i = +epshat^2 phi^2 / sqrt(|W delta|^2 epshat^2 phi^2 + eps) W delta,
# the sign the proof of Theorem 4.5.1 needs (docs/thesis-notes.md,
# docs/results.md). Everything else as ch4_power_grid.yaml.
extends: ch4_power_grid.yaml
name: ch4_variant_compensation_sign
description: >-
  Labelled variant of ch4_power_grid: the compensation (4.21) with the sign
  the stability proof uses (+1 instead of the printed -1).
agent_defaults:
  event_resilient:
    compensation_sign: 1
