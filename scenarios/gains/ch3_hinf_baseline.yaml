# resbed design scenarios/ch3_hinf_baseline.yaml -- chapter 3 gains (ch3_hinf_baseline)
# design ch3_hinf_baseline: ch3_hinf_baseline (4 agents, n_x = 2, margin 0.001, p_min 0.01, mu 100)
#   distributed H-infinity LMI (Omega without augmented part), uncertainty nominal, decay 0.2:
#     size:          36 unknowns, 17 LMIs, largest block 16
#     gamma_min:     0.20323244035318783 (CSDP solved, code 0, 0.00361981 s)
#     gamma 0.3:     feasible; designed at gamma = 0.3
#     CSDP:          solved (code 0) in 0.00138818 s
#     verification:  passed, min slack over required 0.0122918
#     error system:  max Re lambda = -1.14756 (Hurwitz)
section: hinf_baseline
scenario: ch3_hinf_baseline
report:
  baseline: {lmi: "distributed H-infinity LMI (Omega without augmented part)", uncertainty: "nominal", decay: 0.2, gamma_requested: 0.3, gamma_min: 0.20323244035318783, requested_feasible: true, gamma_design: 0.3, status: "solved", verified: true, min_slack_over_required: 0.012291817599949743, max_real_eigenvalue: -1.1475569447311738}
agents:
  - id: 1
    K:
      - [0.9564966402900396]
      - [1.0340264539094486]
    M:
      - [-15.529123819256947, -16.229623233021737]
      - [-15.822181415255887, -18.13045835615098]
  - id: 2
    K:
      - [2.0379465680611157]
      - [2.029788276301791]
    M:
      - [-10.187177530195932, -10.525742085823548]
      - [-10.215863265206364, -12.213375052193305]
  - id: 3
    K:
      - [1.2348162902434219]
      - [1.2796588771199393]
    M:
      - [-5.1719953312996685, -4.995451287247267]
      - [-4.82039567648972, -6.409821462433062]
  - id: 4
    K:
      - [1.5818988973253012]
      - [1.5980949142897627]
    M:
      - [-15.371677371886804, -16.02671377393869]
      - [-15.639567010898785, -17.938123777603327]
