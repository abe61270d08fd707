# Case 2 of the thesis (section 4.6): square-wave human input, random delays of 0-2 s,
# environment estimate started from zero. Every key is listed; see config/README.md.
# Equation numbers are the thesis's; "digest Cn" are the project's resolutions of the
# thesis's contradictions (shared/spec/thesis-digest.md).

run:
  name: case2_square
  duration_s: 60            # long enough for K_hat's tens-of-seconds convergence (digest 7)
  rate_hz: 1000             # control and simulation rate, 1 kHz (digest 8)
  seed: 1                   # seeds the delay processes and losses (reproducible runs)
  telemetry_rate_hz: 100    # rate of logged samples (<= rate_hz)
  window_s: 20              # the summary's "final window": the last 20 s
  settle_threshold: 0.001   # rad: |e| below this counts as settled (ripple ~1e-3 rad, digest 10)
  divergence_bound: 1000    # |state| above this (or non-finite) = diverged

arm:                        # point masses at the link ends (4.3); master and slave identical
  model: two_link           # two_link: the planar arm of 4.3; linear: J qddot + B qdot = tau per joint (6.8); urdf: a serial chain
  m1: 4.0                   # kg (4.3)
  m2: 0.5                   # kg (4.3)
  l1: 0.5                   # m (4.3)
  l2: 0.5                   # m (4.3)
  g: 9.81                   # m/s^2; also in G1's second term (digest C1)
  coriolis: christoffel     # C = h [[-q2dot, -(q1dot+q2dot)], [q1dot, 0]] (digest C2); "printed" = thesis form
  J: [4.0, 3.0]             # kg m^2, linear model only: J_m = J_s = diag(4, 3) (6.9)
  damping: [2.0, 2.0]       # N m s/rad, linear model only: B_m = B_s = 2 I (6.9)
  urdf_path: ""             # urdf model only: the arm's URDF, relative to this file's folder (models/README.md)
  base_link: ""             # urdf model only: the chain from this link ...
  tip_link: ""              # ... down to this one

disturbance:                # Delta_m = Delta_s = 3 sin(4 pi t / 3) on both joints (4.4)
  amplitude: [3.0, 3.0]     # N m (4.4)
  period_s: [1.5, 1.5]      # s: 2 pi / (4 pi / 3) (4.4)
  phase_rad: [0.0, 0.0]     # rad (4.4: none)

human:                      # tau_hum, Case 2 (4.2, 4.6)
  kind: square              # square wave; Fig. 4.2 is missing (digest 3)
  amplitude: [1.0, 1.0]     # N m: not stated, 1 N m as in Case 1 (digest 3)
  period_s: [20.0, 10.0]    # s: not stated, Case 1's fundamental frequencies (digest 3)
  offset: [0.0, 0.0]        # N m added to the waveform (none in the thesis)
  step_time_s: [1.0, 1.0]   # s: used only by kind step
  csv_path: ""              # used only by kind csv (header t,tau1,tau2)

environment:                # tau_ext_j = B q_s_j_dot + K q_s_j + C, "foam" (2.7, 4.2)
  B: 4.5                    # N m s/rad (4.2)
  K: 100.0                  # N m/rad (4.2)
  C: -0.2                   # N m (4.2)
  contact:                  # optional boundary: contact only where q_s_j >= q_contact_j (digest 4)
    enabled: false          # the thesis's simulation is always in contact
    q_contact: [0.0, 0.0]   # rad

controller:                 # the bilateral scheme; all run through the same loop cores (issue 7)
  type: arc                 # arc (chapter 3) | wave (6.1) | hashemzadeh (6.2) | tdpa (time-domain passivity)
  wave:                     # wave variables u = (b qdot + F)/sqrt(2b), v = (b qdot - F)/sqrt(2b) (6.2)
    b: [2.0, 2.0]           # N m s/rad: characteristic impedance (6.2); b = B (6.9), matched to the plant damping (docs/controllers/wave.md)
    slave_kv: [20.0, 20.0]  # N m s/rad: slave velocity loop on the decoded command; kv/J = 5, 6.7 rad/s, about 8x the operator frequency 0.2 pi (4.2)
    gravity_compensation: true  # two_link arms: both sides add G(q) of the nominal arm
  hashemzadeh:              # adaptive control for asymmetric varying delays (6.11)-(6.14)
    K: [3.0, 3.0]           # K_m = K_s = 3 I (6.13)
    K_delta: [3.0, 3.0]     # K_Delta_m = K_Delta_s = 3 I (6.13)
    gamma_m: 40             # adaptation gain; not given in 6.2, Gamma_m of 4.4
    gamma_s: 60             # adaptation gain; not given in 6.2, Gamma_s of 4.4
    boundary_layer: 0.0     # 0: sgn(eps) as printed; phi > 0: sat(eps/phi)
    eps_min: 0.05           # rad/s: floor of |eps| in the 1/|eps|^2 term of (6.13) (docs/controllers/hashemzadeh.md)
  tdpa:                     # position-force coupling with a passivity observer/controller per port
    kp: [200.0, 100.0]      # N m/rad: slave coupling on the received q_m
    kd: [20.0, 10.0]        # N m s/rad: slave coupling on the received qdot_m
    passivity_controller: true  # false: observe only (shows the energy the delayed channel generates)
    master_damping: [20.0, 5.0] # N m s/rad: local damping on the master (the operator's hand; a torque-source operator needs it)
    alpha_max: [1.0e6, 1.0e6]   # N m s/rad: master series damping bound; |alpha qdot| <= |F_s| anyway, 1e6 cancels tau_max down to 1e-4 rad/s (docs/controllers/tdpa.md)
    gravity_compensation: true  # two_link arms: both sides add G(q) of the nominal arm

target:                     # target impedance M_d qddot_d + C_d qdot_d = tau_hum - tau_ext_hat (3.3, digest 5)
  theta: null               # null: M_d, C_d from the nominal arm's true theta (4.3), G_d = 0 (digest 5)

master:                     # adaptive robust controller (3.1)-(3.17)
  K1: [1.0, 1.0]            # K_m1 (4.4)
  K2: [1.0, 1.0]            # K_m2 (4.4)
  Kd: [5.0, 5.0]            # K_Delta_m, above |Delta| = 3 (4.4)
  gamma: [40, 40, 40, 40, 40]   # Gamma_m = 40 I (4.4)
  theta_hat0: null          # null: start from the true theta (digest 8: the thesis gives none)
  adaptive_law: resolved    # theta_hat_dot = +Gamma Y^T delta (digest C3); "printed" = (3.17), diverges
  update_order: update_first  # update theta_hat, then torque with the new estimate (digest 5)
  boundary_layer: 0.0       # 0: sgn(delta) as in (3.12); phi > 0: sat(delta / phi) (digest 10)
  projection:               # optional box projection of theta_m_hat (digest 10; not in the thesis)
    enabled: false
    min: [0.0, 0.0, 0.0, 0.0, 0.0]
    max: [0.0, 0.0, 0.0, 0.0, 0.0]
  q0: [0.0, 0.0]            # rad: from rest at q = 0 (digest 8)
  qdot0: [0.0, 0.0]         # rad/s

slave:                      # adaptive robust controller (3.21)-(3.28)
  K1: [1.0, 1.0]            # K_s1 (4.4)
  K2: [1.0, 1.0]            # K_s2 (4.4)
  Kd: [5.0, 5.0]            # K_Delta_s (4.4)
  gamma: [60, 60, 60, 60, 60]   # Gamma_s = 60 I (4.4)
  theta_hat0: null          # null: start from the true theta (digest 8)
  adaptive_law: resolved    # digest C3, as on the master side
  update_order: update_first  # digest 5
  boundary_layer: 0.0       # digest 10
  projection:               # digest 10
    enabled: false
    min: [0.0, 0.0, 0.0, 0.0, 0.0]
    max: [0.0, 0.0, 0.0, 0.0, 0.0]
  q0: [0.0, 0.0]            # rad (digest 8)
  qdot0: [0.0, 0.0]         # rad/s
  Z_r: 0.05                 # s: H_r = 1/(Z_r s + 1)^2; the printed "Z_r = 20" is impossible (digest C8)

estimator:                  # environment estimator (3.38)-(3.44), values of 4.4
  nu: 0.02                  # forgetting factor (4.4)
  alpha: 0.1                # normalisation (4.4)
  beta_max: 5000            # covariance bound (4.4)
  gamma0: 100               # Gamma_ext(0) = 100 I (4.4)
  theta0: [0.0, 0.0, 0.0]   # theta_ext_hat(0) = [B, K, C], Case 2 (4.4)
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

safety:                     # bounded commands, safe stops, safe modes (issue 6; config/README.md)
  master:                   # limits of the master arm
    tau_max: [100, 50]      # N m; commands are saturated here (thesis peaks about 34 / 12)
    qdot_max: [3, 3]        # rad/s; above it: safe stop
    q_min: [-2.9, -2.9]     # rad; joint limits: outside them, safe stop
    q_max: [2.9, 2.9]
    tau_rate_max: [1000, 1000]  # N m/s (libfranka's kMaxTorqueRate); steps above it are counted
    limit_rate: false       # true: each command within tau_rate_max dt of the last (the thesis's sgn terms step 11-39 N m a tick)
    tau_cutoff_hz: 0        # Hz; > 0: each command low-pass filtered first (libfranka's cutoff_frequency, its default 100); 0: off
    tau_interaction_max: [100, 50]  # N m; |tau_hum| (master) / |tau_ext| (slave) measured above it: safe stop (libfranka's collision thresholds)
  slave:                    # limits of the slave arm
    tau_max: [100, 50]
    qdot_max: [3, 3]
    q_min: [-2.9, -2.9]
    q_max: [2.9, 2.9]
    tau_rate_max: [1000, 1000]
    limit_rate: false
    tau_cutoff_hz: 0
    tau_interaction_max: [100, 50]
  jump_margin_rad: 0.05     # rad; wire check: allowed jump beyond qdot_max * dt from the last sample
  start_tolerance_rad: 0.05 # rad; the first arm state must lie this close to master.q0, else a fault hold
  hold_kp: [20, 5]          # N m/rad; safe hold G_hat(q) + hold_kp (q_hold - q) - hold_kd qdot
  hold_kd: [5, 1]           # N m s/rad
  ramp_s: 1.0               # s; leaving the slave's safe hold, the reference ramps to the live q_m
  reference_gap_s: 3.0      # s; a q_m this much newer than any before (a hole), or one after refused ones: its step fades over ramp_s
  fault_log_ticks: 50       # ticks of state kept for the fault record in summary.json
  driver_deadline_periods: 20   # arm state / command older than this: safe stop / safe action
  driver_safe_action: hold_damped  # hold_damped | zero_torque: an arm driver's action at its deadline
  driver_damping: [5, 1]    # N m s/rad; hold_damped: tau = -driver_damping qdot

dds:                        # DDS runtime only; the simulator ignores it
  domain: 0                 # DDS domain id, 0..232 (233..252: config/cyclonedds/high_domains.xml)
  topic_prefix: teleop      # topics are named from this prefix

security:                   # the secure DDS profile (README "Secure profile"); the simulator ignores it
  enabled: false            # true: DDS Security (authentication, access control, encryption)
  dir: ""                   # the folder launch_scripts/make_security.sh wrote
