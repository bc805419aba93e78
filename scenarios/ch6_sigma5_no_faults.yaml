# VARIANT (not printed): sigma = 5 for every agent (filters and event rules), no faults.
# With the printed sigma = 1 the filter residual (Lemma 6.3.1, ~1/sigma) keeps the followers
# outside the thin leader triangle; sigma = 5 brings them inside (docs/results.md, chapter 6).
extends: ch6_containment.yaml
name: ch6_sigma5_no_faults
description: >-
  VARIANT: ch6_containment with sigma = 5 and without faults.
agents:
  # Followers: every key defaults to §6.5 (rho = 2, sigma = 1, lambda = 0.05,
  # kbar = (2, 1), c = 5, gamma = gamma_bar = 1, g = 5, Gamma1 = 2, Xi = Lambda = I6).
  - {id: 1, algorithm: containment_nussbaum, containment_nussbaum: {sigma: 5, lambda: 0.05}, actuations: [{channel: 0}]}
  - {id: 2, algorithm: containment_nussbaum, containment_nussbaum: {sigma: 5, lambda: 0.05}, actuations: [{channel: 1}]}
  - {id: 3, algorithm: containment_nussbaum, containment_nussbaum: {sigma: 5, lambda: 0.05}, actuations: [{channel: 2}]}
  # Leaders: y'' + 2y' + y = r~_j, r~_{j,c} = A_c sin(w_c t + pi phase_pi_c) (cos x = sin(x + pi/2)).
  - id: 4
    algorithm: containment_leader
    containment_leader: {amplitude: [1, 1], frequency: [0.3, 0.3], phase_pi: [0, 0.5], sigma: 5, lambda: 0.05}
  - id: 5
    algorithm: containment_leader
    containment_leader: {amplitude: [1.4, 1], frequency: [0.3, 0.3], phase_pi: [0.15, 0.65], sigma: 5, lambda: 0.05}
  - id: 6
    algorithm: containment_leader
    containment_leader: {amplitude: [1.6, 1.6], frequency: [0.3, 0.3], phase_pi: [0, 0.5], sigma: 5, lambda: 0.05}
attacks: []
