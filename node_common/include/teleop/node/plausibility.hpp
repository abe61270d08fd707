#pragma once
// What is plausible on each received stream (issue 6 §1), from the config: the bounds that
// runtime::SampleGate applies before a sample may reach a controller, the estimator or an arm.
//   q_m on the slave         [safety.master.q_min, q_max], jump <= safety.master.qdot_max |dt| + safety.jump_margin_rad
//   theta_ext_hat on master  [estimator.min, estimator.max] (the estimator's own projection box, 3.44)
//   arm state from a driver  q within the side's joint limits +- kArmStateQMarginRad,
//                            jump <= kArmStateQdotFactor * qdot_max |dt| + safety.jump_margin_rad (a reading
//                            that moved faster than its velocity may read: a glitch, not a measurement),
//                            |qdot| <= kArmStateQdotFactor * qdot_max, |tau_interaction| <= kInteractionTauFactor * tau_max
//   arm command at a driver  |tau| <= the side's tau_max (refused, never clipped)
//   a link sample's values (issue 7, link_wire.hpp), each against the SENDER's limits
//   (safety.master forward, safety.slave backward):
//     position  [q_min, q_max], jump <= qdot_max |dt| + safety.jump_margin_rad (as q_m)
//     velocity  |qdot| <= kWireQdotFactor qdot_max
//     wave      |u|, |v| <= (b kWireQdotFactor qdot_max + tau_max) / sqrt(2 b)   (wave_bound)
//     effort    |F| <= tau_max
//     energy    |E| <= run.divergence_bound; nondecreasing along t_exp within the sender's stream
//               (tdpa's E^in, PortEnergy: only positive works are added): non_monotone
//               (runtime/stream_check.hpp rule 5). No rate bound: see link_value_bound.
// The split with the loop core's safe stop: a state beyond the limits but within these margins
// reaches the core, which stops safely (its fault, logged with the state); one beyond them is not
// a measurement (a sensor or transport error) and is dropped here, so the state's age grows and
// the core stops at the driver deadline (ArmState::periods_since_update).
#include <string>

#include "teleop/config/arm_size.hpp"
#include "teleop/config/experiment_config.hpp"
#include "teleop/node/arm_messages.hpp"
#include "teleop/node/value_names.hpp"
#include "teleop/runtime/stream_check.hpp"

namespace teleop::node {

constexpr double kArmStateQMarginRad = 0.1;   ///< beyond a joint limit a reading may lie
constexpr double kArmStateQdotFactor = 2.0;   ///< a reading above twice qdot_max is implausible
constexpr double kInteractionTauFactor = 10.0;  ///< a measured torque beyond 10 tau_max is not one

/// A received velocity may exceed the sender's qdot_max by this factor: the sample of the period
/// in which the sender's core faults on qdot_max still carries the measured value, and the sender's
/// arm reading is let through up to kArmStateQdotFactor qdot_max.
constexpr double kWireQdotFactor = kArmStateQdotFactor;

/// What one value of a link sample is, for its bound on the wire.
enum class LinkValue { kPosition, kVelocity, kWave, kEffort, kEnergy };

/// The largest wave variable a sender within its limits emits: u = (b qdot + F)/sqrt(2b),
/// v = (b qdot - F)/sqrt(2b) (6.2) with |qdot| <= qdot_max, |F| <= tau_max gives
/// |u|, |v| <= (b qdot_max + tau_max)/sqrt(2b). Throws std::invalid_argument unless b > 0.
double wave_bound(double b, double qdot_max, double tau_max);

/// lo, hi and jump rate (+inf: no jump bound) of value `kind` of joint j sent by `sender`
/// ("master" or "slave"), and whether it never decreases along t_exp. An energy (tdpa's E^in) is
/// boxed by run.divergence_bound: beyond it the receiving core would latch a divergence, so one
/// corrupt sample is dropped (out_of_range) instead of ending the run. It is nondecreasing (a sum
/// of the positive parts of the port's works, PortEnergy::add_work; arc and hashemzadeh send 0).
/// It has no rate bound, since none the config gives is tighter than the box:
///   master E_m^in: each period adds F_m (q_m(k) - q_m(k-1)); |F_m| <= |F_s received| <=
///     safety.slave.tau_max (the series PC keeps F_m between F_s and 0, and the master's wire box on
///     F_s), but the displacement is a measured position's, bounded per period only by the joint
///     range (the core checks q in [q_min, q_max] and |qdot| <= qdot_max, not dq against qdot dt):
///     tau_max (q_max - q_min) = 100 x 5.8 = 580 J a period on joint 0 with the shipped limits,
///     against the box of 1000 J;
///   slave E_s^in: each period adds -F_s v_r dt with F_s = K_p (q_r - q_s) + K_d (v_r - qdot_s); the
///     config bounds the applied tau_s (safety.slave.tau_max), not the booked F_s, nor q_r and v_r,
///     but for the core's run.divergence_bound fault: (divergence_bound)^2 dt = 1000 J a period at 1 kHz.
struct ValueBound {
  double lo, hi, rate;
  bool nondecreasing = false;
};
ValueBound link_value_bound(const ExperimentConfig& cfg, const std::string& sender, LinkValue kind, std::size_t j);

/// The limits of "master" or "slave" (throws std::invalid_argument otherwise).
const ArmLimitsConfig& arm_limits(const ExperimentConfig& cfg, const std::string& side);

// Sized by the arm model's n joints (experiment_joints(cfg)); value order as the unpack packs it.
/// `width` unbounded values of a stream of one sample a period (every stream here: the links, the
/// arm states and commands): seq_rate_hz = run.rate_hz, so a seq that runs ahead of its t_exp is refused.
runtime::StreamBounds periodic_stream_bounds(const ExperimentConfig& cfg, std::size_t width);
runtime::StreamBounds q_m_bounds(const ExperimentConfig& cfg);
runtime::StreamBounds theta_ext_bounds(const ExperimentConfig& cfg);
runtime::StreamBounds arm_state_bounds(const ExperimentConfig& cfg, const std::string& side);
runtime::StreamBounds arm_command_bounds(const ExperimentConfig& cfg, const std::string& side);

/// Value names for the drop log, in each stream's packing order, for an arm of n joints.
extern const char* const kThetaExtNames[kEnvParams];
ValueNames q_m_names(int n);           ///< "q_m[j]"
ValueNames arm_state_names(int n);     ///< "q[j]", "qdot[j]", "tau_ext[j]"
ValueNames arm_command_names(int n);   ///< "tau[j]"

}  // namespace teleop::node
