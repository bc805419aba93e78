# Thesis §6.5 as printed (chapter 6, chapters/ch6/README.md): event-triggered
# containment control of three inverted double pendulums (followers 1-3,
# plant double_pendulum_group) by three leaders (agents 4-6, no sensor)
# whose outputs span the hull Z(t) (6.7), under the actuator faults (6.3) of
# §6.5 applied by the middlebox (`actuator_fault` with `elements:`: one
# torque of a follower's two-torque actuation channel; the agents never see
# them). Duration 60 s: 40 s after the last fault (20 s) and 2.9 leader
# periods (thesis-notes row 221); h = 1 ms (row 219).
#
# As printed, this run FAILS: follower 1's Nussbaum gain cannot follow the
# reversal δ̄_{1,1} = -1 at 1 s and the agent ends the run at t = 2.938 s with
# a SolverError naming agent 1 and the exploding quantity (docs/results.md,
# chapter 6). The variants that complete: ch6_no_faults.yaml,
# ch6_sigma5_no_faults.yaml, ch6_no_reversals.yaml, ch6_fixed_minus_no_faults.yaml.
#
# --set-able: duration, step, seed (unused: nothing is random),
# agents[k].containment_nussbaum.* (sigma, lambda, c1, gain, ...),
# agents[k].containment_leader.* (sigma, lambda, start), attacks (attacks=[]
# removes the faults), plant.bodies[b].*.
name: ch6_containment
description: >-
  Thesis section 6.5: three double pendulums (followers 1-3) contained by three
  leaders (4-6), event-triggered auxiliary filters (6.11)-(6.16), K-filters and
  Nussbaum backstepping (6.36)-(6.65), unknown-direction actuator faults (6.3).
duration: 60
step: 0.001
seed: 6
plant:
  model: double_pendulum_group
  bodies:
    - {agent: 1, M1: 1, M2: 1, M3: 0.25, x0: [0.1, 0.4, 0, 0]}
    - {agent: 2, M1: 1, M2: 1, M3: 0.5, x0: [0.6, 0.3, 0, 0]}
    - {agent: 3, M1: 1, M2: 1, M3: 0.3, x0: [0, 0.2, 0, 0]}
  integrator: {rtol: 1.0e-10, atol: 1.0e-12}
topology:
  # a_ij: agent i receives from agent j. a12 = a21 = a23 = a32 = a14 = a34 = a25 = a36 = 1.
  adjacency:
    - [0, 1, 0, 1, 0, 0]
    - [1, 0, 1, 0, 1, 0]
    - [0, 1, 0, 1, 0, 1]
    - [0, 0, 0, 0, 0, 0]
    - [0, 0, 0, 0, 0, 0]
    - [0, 0, 0, 0, 0, 0]
agents:
  # Followers: every key defaults to §6.5 (rho = 2, sigma = 1, lambda = 0.05,
  # kbar = (2, 1), c = 5, gamma = gamma_bar = 1, g = 5, Gamma1 = 2, Xi = Lambda = I6).
  - {id: 1, algorithm: containment_nussbaum, containment_nussbaum: {sigma: 1, lambda: 0.05}, actuations: [{channel: 0}]}
  - {id: 2, algorithm: containment_nussbaum, containment_nussbaum: {sigma: 1, lambda: 0.05}, actuations: [{channel: 1}]}
  - {id: 3, algorithm: containment_nussbaum, containment_nussbaum: {sigma: 1, lambda: 0.05}, actuations: [{channel: 2}]}
  # Leaders: y'' + 2y' + y = r~_j, r~_{j,c} = A_c sin(w_c t + pi phase_pi_c) (cos x = sin(x + pi/2)).
  - id: 4
    algorithm: containment_leader
    containment_leader: {amplitude: [1, 1], frequency: [0.3, 0.3], phase_pi: [0, 0.5], sigma: 1, lambda: 0.05}
  - id: 5
    algorithm: containment_leader
    containment_leader: {amplitude: [1.4, 1], frequency: [0.3, 0.3], phase_pi: [0.15, 0.65], sigma: 1, lambda: 0.05}
  - id: 6
    algorithm: containment_leader
    containment_leader: {amplitude: [1.6, 1.6], frequency: [0.3, 0.3], phase_pi: [0, 0.5], sigma: 1, lambda: 0.05}
attacks:
  # (6.3): delta_{i,j} from T_{i,j} on actuator j of follower i (element j-1 of its channel).
  - {name: fault_1_1, kind: actuator_fault, links: ["actuation:1->plant#0"], elements: [0], from: 1, delta: -1}
  - {name: fault_1_2, kind: actuator_fault, links: ["actuation:1->plant#0"], elements: [1], from: 5, delta: 0.7}
  - {name: fault_2_1, kind: actuator_fault, links: ["actuation:2->plant#1"], elements: [0], from: 10, delta: 0.3}
  - {name: fault_3_1, kind: actuator_fault, links: ["actuation:3->plant#2"], elements: [0], from: 2, delta: -1}
  - {name: fault_3_2, kind: actuator_fault, links: ["actuation:3->plant#2"], elements: [1], from: 20, delta: 0.5}
recording: {every: 1}
