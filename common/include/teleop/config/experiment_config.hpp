#pragma once
// The whole experiment in one struct, read from one YAML file (config/*.yaml).
// Defaults are the thesis's Case 1 values with the digest's resolutions applied.
// Loaded and validated by load_experiment_config() (config_loader.hpp).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "teleop/delay/delay_process.hpp"
#include "teleop/delay/receiver.hpp"
#include "teleop/control/options.hpp"
#include "teleop/plant/plant_params.hpp"
#include "teleop/types.hpp"

namespace teleop {

/// A per-joint list, length n = arm_joint_count(arm) (arm_size.hpp); a scalar in YAML means all n.
using JointList = std::vector<double>;
/// A list over the arm's parameters, length P = arm_param_count(arm) (two_link 5 (4.3), linear 2n).
using ParamList = std::vector<double>;
using EnvParamArray = std::array<double, 3>;  ///< [B, K, C]


struct ArmConfig {  // (4.3): point masses at the link ends
  ArmModelKind model = ArmModelKind::kTwoLink;
  double m1 = 4.0, m2 = 0.5, l1 = 0.5, l2 = 0.5, g = 9.81;
  CoriolisForm coriolis = CoriolisForm::kChristoffel;
  JointList J{4.0, 3.0};        ///< linear: J_m = J_s = diag(4, 3) (6.9), kg m^2
  JointList damping{2.0, 2.0};  ///< linear: B_m = B_s = 2 I (6.9), N m s/rad
  std::string urdf_path;         ///< urdf: the arm's URDF (relative to the config file's folder; absolute after loading)
  std::string base_link, tip_link;  ///< urdf: the chain from base_link down to tip_link (urdf_chain.hpp)
};

struct ProjectionConfig {  // optional box projection of an arm-parameter estimate (digest 10)
  bool enabled = false;
  ParamList min{0.0, 0.0, 0.0, 0.0, 0.0}, max{0.0, 0.0, 0.0, 0.0, 0.0};  // the two_link's theta (4.3); sized by P on load
};

/// Gains and adaptation of one side's adaptive robust controller (3.12 master, 3.28 slave).
struct ArmControllerConfig {
  JointList K1{1.0, 1.0};     // K_m1 / K_s1 (3.1, 3.21)
  JointList K2{1.0, 1.0};     // K_m2 / K_s2
  JointList Kd{5.0, 5.0};     // K_Delta_m / K_Delta_s
  ParamList gamma{40, 40, 40, 40, 40};  // Gamma_m (or Gamma_s) diagonal
  bool theta_hat0_set = false;               // false: start from the true theta
  ParamList theta_hat0;  ///< empty when not set
  AdaptiveLawSign adaptive_law = AdaptiveLawSign::kResolved;
  UpdateOrder update_order = UpdateOrder::kUpdateFirst;
  double boundary_layer = 0.0;  // phi > 0: sat(delta/phi) instead of sgn(delta)
  ProjectionConfig projection;
  JointList q0{0.0, 0.0}, qdot0{0.0, 0.0};  // initial plant state
};

struct TargetConfig {  // target impedance, G_d = 0 (digest 5)
  bool theta_set = false;  // false: the nominal arm's true theta
  ParamList theta;  ///< empty when not set; length arm_target_param_count (urdf: the 10 n standard parameters)
};

struct SlaveConfig : ArmControllerConfig {
  SlaveConfig() { gamma = {60, 60, 60, 60, 60}; }  // Gamma_s = 60 I (4.4)
  double Z_r = 0.05;  // reference filter H_r = 1/(Z_r s + 1)^2 (digest C8)
};

struct EstimatorConfig {  // (3.38) - (3.44), values of 4.4, bounds of digest C5
  double nu = 0.02, alpha = 0.1, beta_max = 5000.0, gamma0 = 100.0;
  EnvParamArray theta0{2.0, 50.0, 0.0};
  EnvParamArray min{0.0, 0.0, -10.0};
  EnvParamArray max{20.0, 200.0, 10.0};
  EstimatorSign sign = EstimatorSign::kResolved;
  MeasurementSource source = MeasurementSource::kSensor;
  double observer_gain = 50.0;  // momentum observer bandwidth (1/s), source = observer
};

/// The bilateral controller, master and slave together (issue 7). Every type runs through the
/// same loop cores, channel and safety layer; they differ in what crosses the channel
/// (teleop/system/link_sample.hpp).
enum class ControllerType {
  kArc,          ///< the thesis's adaptive robust scheme (§3.3, §3.4, §3.5)
  kWave,         ///< wave variables (§6.1, (6.2) - (6.7))
  kHashemzadeh,  ///< adaptive control for asymmetric varying delays (§6.2, (6.11) - (6.14))
  kTdpa,         ///< time-domain passivity approach, delayed two-port (Ryu & Hannaford; Artigas et al.)
};

struct WaveConfig {  // §6.1
  JointList b{2.0, 2.0};         ///< characteristic impedance b of (6.2), N m s/rad
  JointList slave_kv{20.0, 20.0};  ///< slave's local velocity loop on the decoded velocity command, N m s/rad
  bool gravity_compensation = true;  ///< two_link plant: both sides add G(q) of the nominal arm
};

struct HashemzadehConfig {  // §6.2
  JointList K{3.0, 3.0};        ///< K_m = K_s = 3 I (6.13)
  JointList K_delta{3.0, 3.0};  ///< K_Delta_m = K_Delta_s = 3 I (6.13)
  ParamList gamma_m{40, 40, 40, 40, 40};  ///< adaptation gains: not given in §6.2; Gamma_m of §4.4
  ParamList gamma_s{60, 60, 60, 60, 60};  ///< Gamma_s of §4.4
  double boundary_layer = 0.0;   ///< phi > 0: sat(eps/phi) instead of sgn(eps)
  double eps_min = 0.05;         ///< rad/s: floor of |eps| in the quotient of (6.13) (docs/controllers/hashemzadeh.md)
};

struct TdpaConfig {  // position-force architecture with a passivity observer/controller per port
  JointList kp{200.0, 100.0};   ///< slave's coupling on the received master position, N m/rad
  JointList kd{20.0, 10.0};     ///< and on the received master velocity, N m s/rad
  bool passivity_controller = true;  ///< false: the observer runs, nothing dissipates (to show why it is needed)
  JointList master_damping{20.0, 5.0};  ///< local viscous damping on the master, outside the channel, N m s/rad (docs/controllers/tdpa.md)
  JointList alpha_max{1.0e6, 1.0e6};  ///< master series damping bound, N m s/rad (docs/controllers/tdpa.md: |alpha qdot| <= |F_s| by construction; 1e6 cancels tau_max = 100 N m down to 1e-4 rad/s)
  bool gravity_compensation = true;  ///< two_link plant: both sides add G(q) of the nominal arm
};

struct ControllerConfig {
  ControllerType type = ControllerType::kArc;
  WaveConfig wave;
  HashemzadehConfig hashemzadeh;
  TdpaConfig tdpa;
};

struct ChannelConfig {  // the two directions of the communication channel (2.8)
  ReceiverPolicy policy = ReceiverPolicy::kNewestByStamp;
  DelayProcessConfig forward;   // T1: q_m master -> slave
  DelayProcessConfig backward;  // T2: theta_ext_hat slave -> master
};

struct RunConfig {
  std::string name = "experiment";
  double duration_s = 60.0;
  double rate_hz = 1000.0;
  std::uint64_t seed = 1;
  double telemetry_rate_hz = 100.0;
  double window_s = 20.0;        // "final window" of the summary
  double settle_threshold = 1e-3;  // rad, for e_*_settle_s
  double divergence_bound = 1e3;   // |state| above this (or non-finite) = diverged
};

/// Limits of one arm (issue 6 §1). Commands are saturated at tau_max (counted); a measured
/// |qdot| above qdot_max or q outside [q_min, q_max] is a fault (safe stop). Received positions
/// outside [q_min, q_max] are dropped on the wire. Defaults sit well above the thesis's peaks
/// (tau about 34 / 12 N m, |q| about 0.03 rad) so the default experiments are unaffected.
struct ArmLimitsConfig {
  JointList tau_max{100.0, 50.0};   // N m, per joint
  JointList qdot_max{3.0, 3.0};     // rad/s
  JointList q_min{-2.9, -2.9};      // rad: joint limits
  JointList q_max{2.9, 2.9};
  /// The commands' rate (libfranka's limitRate, kMaxTorqueRate 1000 N m/s): a command stepping more
  /// than tau_rate_max dt from the last one is counted (safety.*.rate_over_ticks) and, with
  /// limit_rate, moved to that bound. Off by default: the thesis's robust terms step 11-39 N m in a
  /// 1 ms tick (Case 1 / Case 2, measured), and its studies must stay as they are.
  JointList tau_rate_max{1000.0, 1000.0};  // N m/s, per joint
  bool limit_rate = false;
  /// libfranka's cutoff_frequency: each command low-pass filtered from the last one written,
  /// y = g x + (1 - g) y_last, g = dt / (dt + 1 / (2 pi f_c)), before the rate bound. 0: off
  /// (the default; libfranka's is 100 Hz); else at most run.rate_hz / 2.
  double tau_cutoff_hz = 0.0;
  /// The measured interaction torque's bound (libfranka's collision thresholds): |tau_ext| on the
  /// slave (2.16), |tau_hum| on the master (2.15) above it is a safe stop, the arm held where its
  /// last state passed. Uniform by default (any n); the shipped two-link configs set tau_max's
  /// [100, 50]: the thesis's peaks are 2.4 N m (Case 1) and 29.7 N m (Case 2, joint 2).
  JointList tau_interaction_max{100.0, 100.0};  // N m, per joint
};

/// What an arm driver does when its command stream stops (the driver-contract deadline).
enum class DriverSafeAction { kHoldDamped, kZeroTorque };

struct SafetyConfig {  // issue 6: bounded commands, plausibility on the wire, safe modes
  ArmLimitsConfig master, slave;
  /// A received position may move at most qdot_max * (t_exp - t_exp_last) + jump_margin_rad
  /// from the last accepted sample of the same stream.
  double jump_margin_rad = 0.05;
  /// The first arm state a core reads at tick 0 must lie within this of master.q0 (the master's
  /// target and the slave's reference start there), else a fault hold where the arm is
  /// (StartPositionCheck); a --join starts from the arm instead.
  double start_tolerance_rad = 0.05;
  /// Safe mode (hold with damping): tau = G_hat(q) + hold_kp (q_hold - q) - hold_kd qdot, saturated.
  JointList hold_kp{20.0, 5.0};     // N m/rad
  JointList hold_kd{5.0, 1.0};      // N m s/rad
  /// Leaving safe mode: the reference ramps from the held position to the live one over ramp_s;
  /// after a master's --join, arc's target feels tau_env_hat faded in over ramp_s.
  double ramp_s = 1.0;
  /// A q_m taken into use more than this newer (t_exp) than any before it (a hole in the stream: a
  /// loss burst, an outage), or after refused samples at all, is not continuous with the one in use:
  /// the slave fades the offset out over ramp_s (ReferenceStepFade) instead of stepping its
  /// reference. Above the holes of the thesis's own delay processes (the 0-200 s uniform of 5.3:
  /// 1.73 s at most in 600 s; Case 1: 0.17 s), which it must leave as they are.
  double reference_gap_s = 3.0;
  /// Ticks of state kept for the fault record in summary.json (libfranka's ControlException log).
  std::uint64_t fault_log_ticks = 50;
  /// Arm-driver deadline: no fresh command (driver) or state (node) for this many periods.
  std::uint64_t driver_deadline_periods = 20;
  DriverSafeAction driver_safe_action = DriverSafeAction::kHoldDamped;
  JointList driver_damping{5.0, 1.0};  // N m s/rad: the driver's hold_damped action, tau = -d qdot
};

struct DdsConfig {  // used by the DDS runtime (issue 3); the simulator ignores it
  int domain = 0;
  std::string topic_prefix = "teleop";
};

/// The optional secure DDS profile (DDS Security); the simulator ignores it.
struct SecurityConfig {
  bool enabled = false;
  std::string dir;  // what launch_scripts/make_security.sh wrote (security_files.hpp)
};

struct ExperimentConfig {
  std::string source_file;  // where it was loaded from (for messages)
  RunConfig run;
  ArmConfig arm;            // the true plant, master and slave identical (4.3)
  DisturbanceConfig disturbance;
  HumanInputConfig human;
  EnvironmentConfig environment;
  ControllerConfig controller;  // which bilateral scheme (issue 7); master/slave/target/estimator are arc's
  TargetConfig target;
  ArmControllerConfig master;
  SlaveConfig slave;
  EstimatorConfig estimator;
  ChannelConfig channel;
  SafetyConfig safety;
  DdsConfig dds;
  SecurityConfig security;
};

}  // namespace teleop
