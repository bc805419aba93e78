# The flagship (scenarios/grid_luenberger.yaml, the C++ estimators) under a
# stealthy ramp written in Python (stealthy_ramp.py, attack kind `python`) on
# agent 1's sensor from t = 12 s, besides the flagship's DoS: the bias grows
# at 0.05 per second and saturates at 0.5. The test
# python_attack_matches_fdi runs it against the built-in fdi attack with the
# same signal, min(0.05 (t - 12), 0.5): the same traces, the same attack log.
extends: ../../scenarios/grid_luenberger.yaml
name: grid_stealthy_ramp
description: >-
  The flagship grid with a Python stealthy ramp injection on agent 1's
  sensor from 12 s (examples/python/stealthy_ramp.py).
attacks:
  - name: dos_estimate_1_to_2
    kind: dos
    links: ["estimate:1->2"]
    intervals: [[10, 15]]
  - name: stealthy_ramp_1
    kind: python
    links: ["measurement:plant->1"]
    from: 12
    module: stealthy_ramp
    class: StealthyRamp
    params: {rate: 0.05, limit: 0.5}
