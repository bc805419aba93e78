# ch3_fdi with one FDI bias attack whose sensors, onset and magnitude are
# meant to be swept (`resbed sweep --grid`, docs/sweeps.md; docs/results.md,
# chapter 3 over a grid of attacks). Same plant, estimator, gains and
# detector as ch3_fdi; 60 s. The results script reads the attack from the
# run's ground truth (summary.json bias_phases, checked against
# traces/attack_log.csv), so any grid cell is checked with the same rules:
#   resbed sweep scenarios/ch3_sweep_fdi.yaml scenarios/ch3_sweep_hinf_baseline.yaml --seeds 1-20 \
#     --grid 'attacks[0].links=["measurement:plant->1"],["measurement:plant->2","measurement:plant->3","measurement:plant->4"]' \
#     --grid attacks[0].bias=2,5,10 --grid attacks[0].from=20,35 --transport inproc --jobs 2 --out runs/sweeps/ch3-grid
extends: ch3_fdi.yaml
name: ch3_sweep_fdi
description: >-
  ch3_fdi for attack sweeps: one FDI bias on a set of sensors from a given
  time (default: bias 5 on sensors 2-4 from 30 s), 60 s.
duration: 60
attacks:
  - {name: fdi_sweep, kind: fdi, links: ["measurement:plant->2", "measurement:plant->3", "measurement:plant->4"], from: 30, bias: 5}
metrics:
  windows:
    pre_attack: [15, 20]     # before the earliest onset swept (20 s), after the stage switch (~13.5 s)
    after_2_3_4: [15, 60]    # (inherited names; whole windows inside the run)
    after_1: [50, 60]
