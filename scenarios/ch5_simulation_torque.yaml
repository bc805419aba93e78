# Reading 101, variant: gamma itself bounded by 0.1 N m (a torque), not gamma/J.
extends: ch5_simulation.yaml
name: ch5_simulation_torque
description: >-
  Reading 101, variant: gamma itself bounded by 0.1 N m (a torque), not gamma/J.
plant:
  disturbance_scale: torque
