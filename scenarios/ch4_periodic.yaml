# Section 4.6 with continuous (every-step) communication instead of the
# event-based scheme (4.7): the transmission and accuracy baseline of the
# event-triggered run. Same plant, seed, attacks and gains.
extends: ch4_power_grid.yaml
name: ch4_periodic
description: >-
  ch4_power_grid with periodic communication: every agent transmits s_i in
  every step (DoS still blocks the attacked steps).
agent_defaults:
  event_resilient:
    trigger: periodic
