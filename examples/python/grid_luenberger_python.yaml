# The flagship (scenarios/grid_luenberger.yaml) with every agent running the
# numpy Luenberger estimator of luenberger_agent.py (agent kind `python`)
# instead of the C++ kind `luenberger`: same plant, gains, DoS attack and
# seed, so its estimates equal the C++ run's to 1e-12 (the test
# python_luenberger_matches_cpp, tests/integration and tests/unit).
#
# The module is found next to this file (the default python_path: the
# directory of the scenario file that names `module:`).
extends: ../../scenarios/grid_luenberger.yaml
name: grid_luenberger_python
description: >-
  The flagship grid with the distributed Luenberger estimator (1.3) written
  in numpy (examples/python/luenberger_agent.py).

# Replaces the base's agent_defaults (a list or scalar replaces; a map would
# merge, and the base's luenberger: section would not belong to python).
agent_defaults: ~
# and its LMI design, which is for kind luenberger (the gains below are its K_i).
design: ~

agents:
  - id: 1
    algorithm: python
    python:
      module: luenberger_agent
      class: LuenbergerAgent
      params:
        L: {eye: 8, scale: -6}
        K:   # the base's K_i (tools/design_flagship_gains.py)
          - [3.38948, -3.08578]
          - [0.0194677, 4.71064]
          - [-0.915123, -2.3648]
          - [-0.175634, 1.85915]
          - [4.30156, -4.50415]
          - [1.14491, 11.0217]
          - [1.1189, -7.42041]
          - [-1.72126, 11.4017]
  - id: 2
    algorithm: python
    python:
      module: luenberger_agent
      class: LuenbergerAgent
      params:
        L: {eye: 8, scale: -6}
        K:   # the base's K_i (tools/design_flagship_gains.py)
          - [-3.30562, -1.38006]
          - [4.80025, 0.0568289]
          - [-2.49387, 2.9898]
          - [2.03044, 0.898746]
          - [-4.94126, -4.48921]
          - [11.7875, 4.3936]
          - [-8.00409, -1.6845]
          - [12.3519, 7.08045]
  - id: 3
    algorithm: python
    python:
      module: luenberger_agent
      class: LuenbergerAgent
      params:
        L: {eye: 8, scale: -6}
        K:   # the base's K_i (tools/design_flagship_gains.py)
          - [-1.5999, -3.80847]
          - [0.146442, 1.41324]
          - [2.86072, -1.9688]
          - [1.07003, 6.25166]
          - [-4.92633, -8.53902]
          - [5.15935, 13.1826]
          - [-2.26819, -10.4453]
          - [8.03063, 17.3594]
  - id: 4
    algorithm: python
    python:
      module: luenberger_agent
      class: LuenbergerAgent
      params:
        L: {eye: 8, scale: -6}
        K:   # the base's K_i (tools/design_flagship_gains.py)
          - [-4.02831, 3.60932]
          - [1.50285, -0.0701458]
          - [-2.09787, -0.786047]
          - [6.42294, -0.346921]
          - [-8.97613, 4.73868]
          - [13.9483, 0.379161]
          - [-11.029, 1.70258]
          - [18.3095, -2.67144]
