# VARIANT of ch3_fdi.yaml (not the thesis as written): the alarm stays up
# 1000 s after the last exceedance, i.e. once raised it is latched for the
# run, so the attack observer f_hat' = J delta^n keeps running and converges
# to the injected bias instead of stopping at rho <= beta
# (docs/thesis-notes.md row 35, docs/results.md). Same plant, seed,
# attacks and gains.
extends: ch3_fdi.yaml
name: ch3_variant_alarm_hold
description: >-
  Variant of ch3_fdi: alarm held (latched) after the first exceedance, so the
  attack observer (3.25) keeps integrating.
agent_defaults:
  three_stage:
    alarm_hold: 1000
