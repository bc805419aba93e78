# ch4_variant_tuned_periodic with a random DoS pattern per seed, for `resbed sweep --seeds`
# (docs/results.md, chapter 4 over 20 seeds; docs/sweeps.md). Everything but
# the DoS is ch4_variant_tuned_periodic.yaml. The windows are drawn from the attack's own
# generator (derive_seed(seed, "attack.dos_random")), so every scenario of
# the family sees the same windows for the same seed. Bounds: the extremes of
# the intervals H_j printed in section 4.6 (durations 0.04-3.22 s, gaps
# 0.07-2.48 s, the first from t = 0); docs/attacks.md gives the frequency and
# duration bounds they imply. The deception is unchanged.
extends: ch4_variant_tuned_periodic.yaml
name: ch4_random_dos_variant_tuned_periodic
description: >-
  ch4_variant_tuned_periodic with aperiodic DoS windows drawn per seed within the bounds of the
  printed H_j (random: activation, docs/attacks.md).
attacks:
  - name: dos_random
    kind: dos
    links: ["estimate:*"]
    random: {min_duration: 0.04, max_duration: 3.22, min_gap: 0.07, max_gap: 2.48}
  - name: deception_f
    kind: fdi
    links: ["actuation:1->plant#0"]
    from: 20
    signal: "2 + sin(pi*t + 0.2)"
