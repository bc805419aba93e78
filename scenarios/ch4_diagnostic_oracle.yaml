# DIAGNOSTIC (reads what no real agent could): the compensation is handed the
# true deception signal, v_i = f(t) = 2 + sin(pi t + 0.2) from 20 s. It shows
# the best any compensation through F can do with these gains and triggers.
extends: ch4_power_grid.yaml
name: ch4_diagnostic_oracle
description: >-
  Diagnostic of ch4_power_grid: oracle compensation v_i = f(t) (the true
  attack signal), for comparison with the adaptive law (4.21)-(4.22).
agent_defaults:
  event_resilient:
    compensation: oracle
    oracle_signal: "2 + sin(pi*t + 0.2)"
    oracle_from: 20
