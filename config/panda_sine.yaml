# Two Franka Emika Panda arms (models/panda.urdf, 7 joints) in Case 1's setting (§4.5): a sine
# operator input on every joint, the thesis's foam on every joint, random delays of 0-2 s.
# Gains, operator amplitudes, the environment check and the start (estimator.theta0, human.offset:
# rule 7): the procedure of docs/arms/panda.md, printed by `tools/arm_gains config/panda_sine.yaml
# --q0 0,0,0,-0.3,0,0.05,0 --tau-v 0.1 --disturbance 1 --amplitude 0.05 --period 20
# --gamma-scale 0.11`. Runs 60 s with no fault (tests/sim/test_sim_panda.cpp: 30 s with stated
# bounds). Every key is listed; see config/README.md.
# Equation numbers are the thesis's; "digest Cn" are the project's resolutions of the
# thesis's contradictions (shared/spec/thesis-digest.md).

run:
  name: panda_sine
  duration_s: 60            # long enough for K_hat's tens-of-seconds convergence (digest 7)
  rate_hz: 1000             # control and simulation rate, 1 kHz (digest 8)
  seed: 1                   # seeds the delay processes and losses (reproducible runs)
  telemetry_rate_hz: 100    # rate of logged samples (<= rate_hz)
  window_s: 20              # the summary's "final window": the last 20 s
  settle_threshold: 0.001   # rad: |e| below this counts as settled (ripple ~1e-3 rad, digest 10)
  divergence_bound: 1000    # |state| above this (or non-finite) = diverged

arm:                        # master and slave: the same Panda (models/README.md)
  model: urdf               # a serial chain from a URDF (teleop/model/urdf_chain.hpp)
  m1: 4.0                   # two_link only
  m2: 0.5                   # two_link only
  l1: 0.5                   # two_link only
  l2: 0.5                   # two_link only
  g: 9.81                   # two_link only (the chain: (0, 0, -9.81) in panda_link0)
  coriolis: christoffel     # the chain's C is Christoffel-consistent
  J: 1.0                    # linear model only
  damping: 1.0              # linear model only
  urdf_path: ../models/panda.urdf   # relative to this file's folder
  base_link: panda_link0
  tip_link: panda_link8     # the flange, without the hand

disturbance:                # Delta = D_j sin(4 pi t / 3): the design's bound 1 N m, below it where K_d is chatter-limited (rules 3a, 3b of docs/arms/panda.md)
  amplitude: [0.5382, 0.981, 0.4002, 0.9336, 0.3534, 0.8742, 0.0726]   # N m: 3/5 of K_d (the thesis's 3 : 5), at most 1
  period_s: 1.5             # s (4.4)
  phase_rad: 0.0            # rad

human:                      # tau_hum = offset + amplitude sin(2 pi t / 20 s) per joint
  kind: sine
  amplitude: [4.9995, 4.9871, 4.9997, 4.9976, 5.0003, 5.0003, 5.0005]   # N m: 0.05 rad of target motion against the foam (arm_gains)
  period_s: 20.0            # s: the design's period
  offset: [-0.2, -0.2, -0.2, -30.2, -0.2, 4.8, -0.2]   # N m: K_hat0 q0 + C_hat0, the torque the master displays at q0 at t = 0: holds the target at rest (arm_gains rule 7)
  step_time_s: 1.0          # s: used only by kind step
  csv_path: ""              # used only by kind csv

environment:                # tau_ext_j = B q_s_j_dot + K q_s_j + C, the thesis's foam (2.7, 4.2): not stiff for RK4 at 1 kHz on any Panda joint (largest |lambda| dt 0.89, joint 7; arm_gains)
  B: 4.5                    # N m s/rad (4.2)
  K: 100.0                  # N m/rad (4.2)
  C: -0.2                   # N m (4.2)
  contact:                  # optional boundary: contact only where q_s_j >= q_contact_j (digest 4)
    enabled: false          # the thesis's simulation is always in contact
    q_contact: 0.0          # rad

controller:                 # the bilateral scheme; all run through the same loop cores (issue 7)
  type: arc                 # arc (chapter 3) | wave (6.1) | hashemzadeh (6.2) | tdpa (time-domain passivity)
  wave:                     # wave variables u = (b qdot + F)/sqrt(2b), v = (b qdot - F)/sqrt(2b) (6.2)
    b: 2.0           # N m s/rad: characteristic impedance (6.2); b = B (6.9), matched to the plant damping (docs/controllers/wave.md)
    slave_kv: 20.0  # N m s/rad: slave velocity loop on the decoded command; kv/J = 5, 6.7 rad/s, about 8x the operator frequency 0.2 pi (4.2)
    gravity_compensation: true  # two_link arms: both sides add G(q) of the nominal arm
  hashemzadeh:              # adaptive control for asymmetric varying delays (6.11)-(6.14)
    K: 3.0           # K_m = K_s = 3 I (6.13)
    K_delta: 3.0     # K_Delta_m = K_Delta_s = 3 I (6.13)
    gamma_m: 40             # adaptation gain; not given in 6.2, Gamma_m of 4.4
    gamma_s: 60             # adaptation gain; not given in 6.2, Gamma_s of 4.4
    boundary_layer: 0.0     # 0: sgn(eps) as printed; phi > 0: sat(eps/phi)
    eps_min: 0.05           # rad/s: floor of |eps| in the 1/|eps|^2 term of (6.13) (docs/controllers/hashemzadeh.md)
  tdpa:                     # position-force coupling with a passivity observer/controller per port
    kp: 200.0      # N m/rad: slave coupling on the received q_m
    kd: 20.0        # N m s/rad: slave coupling on the received qdot_m
    passivity_controller: true  # false: observe only (shows the energy the delayed channel generates)
    master_damping: 20.0 # N m s/rad: local damping on the master (the operator's hand; a torque-source operator needs it)
    alpha_max: 1.0e6   # N m s/rad: master series damping bound; |alpha qdot| <= |F_s| anyway, 1e6 cancels tau_max down to 1e-4 rad/s (docs/controllers/tdpa.md)
    gravity_compensation: true  # two_link arms: both sides add G(q) of the nominal arm

target:                     # target impedance M_d qddot_d + C_d qdot_d = tau_hum - tau_ext_hat (3.3, digest 5)
  theta: null               # null: M_d, C_d from the nominal arm's true theta (4.3), G_d = 0 (digest 5)

master:                     # adaptive robust controller (3.1)-(3.17)
  K1: 1.0                   # position pole 1/s (arm_gains; the thesis's K_m1 = 1)
  K2: [2.0128, 27.2043, 1.6394, 5.9150, 0.3411, 0.3175, 0.0491]   # M_jj(q0) / 0.1 s (arm_gains)
  Kd: [0.897, 1.635, 0.667, 1.556, 0.589, 1.457, 0.121]   # 5/3 of the disturbance bound 1 N m (4.4), chatter-limited per joint (rule 3a: 6, 7) and with the joints' coupling (rule 3b: all) (arm_gains)
  gamma: [28.47, 0.008011, 28.47, 28.47, 28.47, 28.47, 0.008021, 6.324, 28.47, 28.47, 28.47, 28.47, 28.47, 0.004386, 3.178, 28.47, 28.47, 28.47, 28.47, 28.47, 0.004397, 0.08466, 0.04583, 28.47, 28.47, 28.47, 28.47, 28.47, 0.00285, 28.47, 28.47, 28.47, 28.47, 28.47, 0.002847, 0.05218, 0.04283, 28.47, 28.47, 28.47, 28.47, 28.47, 28.47]   # per base parameter (P_b = 43), arm_gains
  theta_hat0: null          # null: start from the true base parameters theta_b
  adaptive_law: resolved    # theta_hat_dot = +Gamma Y^T delta (digest C3); "printed" = (3.17), diverges
  update_order: update_first  # update theta_hat, then torque with the new estimate (digest 5)
  boundary_layer: 0.0       # 0: sgn(delta) as in (3.12); phi > 0: sat(delta / phi) (digest 10)
  projection:               # optional box projection of theta_m_hat (digest 10; not in the thesis)
    enabled: false
    min: 0.0
    max: 0.0
  q0: [0, 0, 0, -0.3, 0, 0.05, 0]   # rad: the design's q0 (joint 4's range excludes 0, joint 6's barely holds it)
  qdot0: 0.0                # rad/s

slave:                      # adaptive robust controller (3.21)-(3.28)
  K1: 1.0                   # as the master (arm_gains)
  K2: [2.0128, 27.2043, 1.6394, 5.9150, 0.3411, 0.3175, 0.0491]   # as the master
  Kd: [0.897, 1.635, 0.667, 1.556, 0.589, 1.457, 0.121]   # as the master
  gamma: [28.47, 0.008011, 28.47, 28.47, 28.47, 28.47, 0.008021, 6.324, 28.47, 28.47, 28.47, 28.47, 28.47, 0.004386, 3.178, 28.47, 28.47, 28.47, 28.47, 28.47, 0.004397, 0.08466, 0.04583, 28.47, 28.47, 28.47, 28.47, 28.47, 0.00285, 28.47, 28.47, 28.47, 28.47, 28.47, 0.002847, 0.05218, 0.04283, 28.47, 28.47, 28.47, 28.47, 28.47, 28.47]   # as the master: the update bound leaves no room for the thesis's 60 : 40
  theta_hat0: null          # null: the true base parameters
  adaptive_law: resolved    # digest C3, as on the master side
  update_order: update_first  # digest 5
  boundary_layer: 0.0       # digest 10
  projection:               # digest 10
    enabled: false
    min: 0.0
    max: 0.0
  q0: [0, 0, 0, -0.3, 0, 0.05, 0]   # rad
  qdot0: 0.0                # rad/s
  Z_r: 0.05                 # s: H_r = 1/(Z_r s + 1)^2; the printed "Z_r = 20" is impossible (digest C8)

estimator:                  # environment estimator (3.38)-(3.44), values of 4.4
  nu: 0.02                  # forgetting factor (4.4)
  alpha: 0.1                # normalisation (4.4)
  beta_max: 5000            # covariance bound (4.4)
  gamma0: 100               # Gamma_ext(0) = 100 I (4.4)
  theta0: [2.0, 100.0, -0.2]  # [B, K, C]: K, C fitted to the slave's torque at rest at q0, B the prior of Case 1 (4.4) (arm_gains rule 7, docs/arms/panda.md)
  min: [0.0, 0.0, -10.0]    # [B, K, C] lower bounds (digest C5; printed [-10]*3 excludes K = 100)
  max: [20.0, 200.0, 10.0]  # [B, K, C] upper bounds (digest C5)
  sign: resolved            # s = -sum Y eps / (1 + alpha Y^T Gamma Y) (digest C4); "printed" drops the minus
  source: sensor            # tau_ext reported by the plant, as in the thesis's simulation (digest C6)
  observer_gain: 50         # 1/s: momentum observer bandwidth, used by source observer (digest C6)

channel:                    # T1: q_m master -> slave; T2: theta_ext_hat slave -> master (2.8)
  policy: newest            # keep the sample with the newest send stamp (digest 9)
  forward:                  # T1(t)
    process: uniform        # independent per-sample delay, uniform in [min_s, max_s] (4.4, digest 9)
    value_s: 0.0            # s: used only by process constant
    min_s: 0.0              # s (4.4: random in [0, 2] s)
    max_s: 2.0              # s (4.4)
    hold_s: 1.0             # s: used only by process piecewise
    max_rate: 0.5           # |dT/dt| bound, used only by process smooth
    trace_path: ""          # used only by process trace (header t,delay)
    loss_model: bernoulli   # independent loss (gilbert_elliott: bursts from the ge chain)
    loss: 0.0               # loss probability per sample (the thesis has none)
    ge: {p_good_to_bad: 0.0, p_bad_to_good: 1.0, loss_good: 0.0, loss_bad: 1.0}  # used only by gilbert_elliott
    outage: []              # [[start_s, end_s], ...] of t_exp in which every sample is lost
  backward:                 # T2(t)
    process: uniform        # (4.4, digest 9)
    value_s: 0.0
    min_s: 0.0              # s (4.4)
    max_s: 2.0              # s (4.4)
    hold_s: 1.0
    max_rate: 0.5
    trace_path: ""
    loss_model: bernoulli
    loss: 0.0
    ge: {p_good_to_bad: 0.0, p_bad_to_good: 1.0, loss_good: 0.0, loss_bad: 1.0}
    outage: []

safety:                     # the Panda's datasheet limits (models/panda.urdf <limit>)
  master:
    tau_max: [87, 87, 87, 87, 12, 12, 12]     # N m
    qdot_max: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]  # rad/s
    q_min: [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
    q_max: [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
    tau_rate_max: 1000      # N m/s per joint (libfranka's kMaxTorqueRate); steps above it are counted
    limit_rate: false       # true: each command within tau_rate_max dt of the last (libfranka's limitRate)
    tau_cutoff_hz: 0        # Hz; > 0: each command low-pass filtered first (libfranka's cutoff_frequency, its default 100); 0: off
    tau_interaction_max: [87, 87, 87, 87, 12, 12, 12]  # N m; |tau_hum| (master) / |tau_ext| (slave) measured above it: safe stop (libfranka's collision thresholds)
  slave:
    tau_max: [87, 87, 87, 87, 12, 12, 12]
    qdot_max: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
    q_min: [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
    q_max: [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
    tau_rate_max: 1000
    limit_rate: false
    tau_cutoff_hz: 0
    tau_interaction_max: [87, 87, 87, 87, 12, 12, 12]
  jump_margin_rad: 0.05     # rad; wire check: allowed jump beyond qdot_max * dt from the last sample
  start_tolerance_rad: 0.05 # rad; the first arm state must lie this close to master.q0, else a fault hold
  hold_kp: [5.032, 68.011, 4.099, 14.788, 0.853, 0.794, 0.123]   # N m/rad: 25 M_jj(q0), a 5 rad/s hold
  hold_kd: [2.013, 27.204, 1.639, 5.915, 0.341, 0.318, 0.049]   # N m s/rad: 10 M_jj(q0)
  ramp_s: 1.0               # s; leaving the slave's safe hold, the reference ramps to the live q_m
  reference_gap_s: 3.0      # s; a q_m this much newer than any before (a hole), or one after refused ones: its step fades over ramp_s
  fault_log_ticks: 50       # ticks of state kept for the fault record in summary.json
  driver_deadline_periods: 20   # arm state / command older than this: safe stop / safe action
  driver_safe_action: hold_damped  # hold_damped | zero_torque: an arm driver's action at its deadline
  driver_damping: [2.013, 27.204, 1.639, 5.915, 0.341, 0.318, 0.049]   # N m s/rad: as hold_kd

dds:                        # DDS runtime only; the simulator ignores it
  domain: 0                 # DDS domain id, 0..232 (233..252: config/cyclonedds/high_domains.xml)
  topic_prefix: teleop      # topics are named from this prefix

security:                   # the secure DDS profile (README "Secure profile"); the simulator ignores it
  enabled: false            # true: DDS Security (authentication, access control, encryption)
  dir: ""                   # the folder launch_scripts/make_security.sh wrote
