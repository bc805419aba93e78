# resbed design scenarios/ch3_fdi.yaml -- chapter 3 gains (ch3_three_stage)
# design ch3_fdi: ch3_three_stage (4 agents, n_x = 2, margin 0.001, p_min 0.01, mu 100)
#   Omega (3.14), Theorem 3.3.1, uncertainty nominal, decay 0.2:
#     size:          56 unknowns, 29 LMIs, largest block 24
#     gamma_min:     5.218162829687442 (CSDP solved, code 0, 0.0105976 s)
#     gamma 0.3:     INFEASIBLE; designed at gamma = 5.7399791126561865 (gamma_factor x gamma_min)
#     CSDP:          solved (code 0) in 0.00333344 s
#     verification:  passed, min slack over required 0.00138954
#     error system:  max Re lambda = -0.232801 (Hurwitz)
#   Omega_1, Theorem 3.4.1 (minimise epsilon, M_2 = 1 I, P_i <= 10 I):
#     size:          37 unknowns, 17 LMIs, largest block 20
#     CSDP:          solved (code 0) in 0.00501154 s; verification passed
#     epsilon:       0.149115   (thesis: 0.5681)
#     lambda_max(P): 9.99997
#     beta (3.23):   0.81029   (thesis: 0.748) with varepsilon = 0.05, beta_2 = 1
#     (3.23) with the thesis' epsilon 0.5681 and lambda_max(P) = 0 gives at least 0.772337 > 0.748
#   Omega_2 (3.31), Theorem 3.5.1, uncertainty nominal, decay 0.2:
#     size:          44 unknowns, 29 LMIs, largest block 20
#     gamma_min:     7.776917422455106 (CSDP solved, code 0, 0.00637728 s)
#     gamma 0.3:     INFEASIBLE; designed at gamma = 8.554609164700617 (gamma_factor x gamma_min)
#     CSDP:          solved (code 0) in 0.00239278 s
#     verification:  passed, min slack over required 0.00222837
#     error system:  max Re lambda = -0.585732 (Hurwitz)
section: three_stage
scenario: ch3_fdi
report:
  omega: {lmi: "Omega (3.14), Theorem 3.3.1", uncertainty: "nominal", decay: 0.2, gamma_requested: 0.3, gamma_min: 5.218162829687442, requested_feasible: false, gamma_design: 5.7399791126561865, status: "solved", verified: true, min_slack_over_required: 0.0013895412572488414, max_real_eigenvalue: -0.2328013910407709}
  omega_1: {epsilon: 0.14911521076328152, lambda_max_P: 9.99996815254286, beta: 0.8102896882773398, status: "solved", verified: true, thesis_epsilon: 0.5681, thesis_beta: 0.748}
  omega_2: {lmi: "Omega_2 (3.31), Theorem 3.5.1", uncertainty: "nominal", decay: 0.2, gamma_requested: 0.3, gamma_min: 7.776917422455106, requested_feasible: false, gamma_design: 8.554609164700617, status: "solved", verified: true, min_slack_over_required: 0.002228373050688948, max_real_eigenvalue: -0.5857319000251643}
agents:
  - id: 1
    K:
      - [0.4566282802020442]
      - [0.3580509462019118]
    M:
      - [-0.7565911130976796, 0.07580803279647443]
      - [0.08002698036133452, -0.658269322213254]
    L:
      - [356.8786656445678]
      - [-123.43591168333823]
    Kn:
      - [0.4551666500472878]
      - [0.3778094608787735]
    Mn:
      - [-0.6698128765859382, 0.14656911415319115]
      - [0.15707958962984345, -0.6026531467305057]
    J: [[159.7125421704767]]
    threshold: 0.8102896882773398
    epsilon: 0.14911521076328152
  - id: 2
    K:
      - [0.44256020961386144]
      - [0.36851466980447967]
    M:
      - [-0.6693808399402678, 0.2101134046326094]
      - [0.19234503679357623, -0.5384166072837632]
    L:
      - [240.55374938784303]
      - [-104.51965405328019]
    Kn:
      - [0.4330527103506811]
      - [0.38130492769422225]
    Mn:
      - [-0.5828808313037954, 0.2813839751423862]
      - [0.2816914768045866, -0.4741237442467736]
    J: [[147.37343252384807]]
    threshold: 0.8102896882773398
    epsilon: 0.14911521076328152
  - id: 3
    K:
      - [0.3185340891443637]
      - [0.28675618250677626]
    M:
      - [-0.775241788961369, 0.20028841378546453]
      - [0.18053201574715472, -0.584880575280576]
    L:
      - [325.02372241011614]
      - [151.70483303168407]
    Kn:
      - [0.31678576129433583]
      - [0.31117694431446946]
    Mn:
      - [-0.7366851384069766, 0.22730250080827982]
      - [0.20247608725670327, -0.5794532943260585]
    J: [[598.5608926132107]]
    threshold: 0.8102896882773398
    epsilon: 0.14911521076328152
  - id: 4
    K:
      - [0.4189286794366434]
      - [0.3509974475721665]
    M:
      - [-0.8002843072231035, 0.06061403299076855]
      - [0.06803039040360441, -0.6940589385440359]
    L:
      - [359.6777412834886]
      - [-143.7433744707071]
    Kn:
      - [0.3704991883413831]
      - [0.321930225116144]
    Mn:
      - [-0.8297280282827046, 0.03451431387921162]
      - [0.01888887859169266, -0.7493663408389277]
    J: [[513.499483052752]]
    threshold: 0.8102896882773398
    epsilon: 0.14911521076328152
