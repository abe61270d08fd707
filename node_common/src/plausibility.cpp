#include "teleop/node/plausibility.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace teleop::node {

const char* const kThetaExtNames[kEnvParams] = {"theta_ext[0] (B)", "theta_ext[1] (K)", "theta_ext[2] (C)"};

ValueNames q_m_names(int n) {
  const char* f[] = {"q_m"};
  return ValueNames(f, 1, n);
}
ValueNames arm_state_names(int n) {
  const char* f[] = {"q", "qdot", "tau_ext"};
  return ValueNames(f, 3, n);
}
ValueNames arm_command_names(int n) {
  const char* f[] = {"tau"};
  return ValueNames(f, 1, n);
}

const ArmLimitsConfig& arm_limits(const ExperimentConfig& cfg, const std::string& side) {
  if (side == "master") return cfg.safety.master;
  if (side == "slave") return cfg.safety.slave;
  throw std::invalid_argument("arm_limits: side must be 'master' or 'slave', got '" + side + "'");
}

double wave_bound(double b, double qdot_max, double tau_max) {
  if (!(b > 0.0)) throw std::invalid_argument("wave_bound: b must be > 0, got " + std::to_string(b));
  return (b * qdot_max + tau_max) / std::sqrt(2.0 * b);  // (6.2)
}

ValueBound link_value_bound(const ExperimentConfig& cfg, const std::string& sender, LinkValue kind, std::size_t j) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const ArmLimitsConfig& l = arm_limits(cfg, sender);
  switch (kind) {
    case LinkValue::kPosition: return {l.q_min[j], l.q_max[j], l.qdot_max[j]};
    case LinkValue::kVelocity: return {-kWireQdotFactor * l.qdot_max[j], kWireQdotFactor * l.qdot_max[j], kInf};
    case LinkValue::kWave: {
      const double w = wave_bound(cfg.controller.wave.b[j], kWireQdotFactor * l.qdot_max[j], l.tau_max[j]);
      return {-w, w, kInf};
    }
    case LinkValue::kEffort: return {-l.tau_max[j], l.tau_max[j], kInf};
    case LinkValue::kEnergy: {  // E^in (tdpa): the receiver's core latches a divergence beyond this bound
      const double e = cfg.run.divergence_bound;
      return {-e, e, kInf, true};  // a sum of nonnegative works: never decreases
    }
  }
  throw std::invalid_argument("link_value_bound: unknown value kind");
}

runtime::StreamBounds periodic_stream_bounds(const ExperimentConfig& cfg, std::size_t width) {
  runtime::StreamBounds b(width);
  b.seq_rate_hz = cfg.run.rate_hz;
  return b;
}

runtime::StreamBounds q_m_bounds(const ExperimentConfig& cfg) {
  const ArmLimitsConfig& m = cfg.safety.master;  // q_m is the master's position: its joint limits
  const auto n = static_cast<std::size_t>(arm_joint_count(cfg.arm));
  runtime::StreamBounds b = periodic_stream_bounds(cfg, n);
  for (std::size_t j = 0; j < n; ++j) {
    b.lo[j] = m.q_min[j];
    b.hi[j] = m.q_max[j];
    b.rate[j] = m.qdot_max[j];
  }
  b.jump = true;
  b.jump_margin = cfg.safety.jump_margin_rad;
  return b;
}

runtime::StreamBounds theta_ext_bounds(const ExperimentConfig& cfg) {
  runtime::StreamBounds b = periodic_stream_bounds(cfg, kEnvParams);  // the estimator projects theta_ext_hat into this box (3.44)
  for (std::size_t i = 0; i < kEnvParams; ++i) {
    b.lo[i] = cfg.estimator.min[i];
    b.hi[i] = cfg.estimator.max[i];
  }
  return b;
}

runtime::StreamBounds arm_state_bounds(const ExperimentConfig& cfg, const std::string& side) {
  const ArmLimitsConfig& l = arm_limits(cfg, side);
  const auto n = static_cast<std::size_t>(arm_joint_count(cfg.arm));
  runtime::StreamBounds b = periodic_stream_bounds(cfg, arm_state_width(static_cast<int>(n)));
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < n; ++j) {  // q, qdot, tau_ext of joint j at j, n + j, 2n + j
    b.lo[j] = l.q_min[j] - kArmStateQMarginRad;
    b.hi[j] = l.q_max[j] + kArmStateQMarginRad;
    b.rate[j] = kArmStateQdotFactor * l.qdot_max[j];  // a position moves no faster than its velocity may read
    b.rate[n + j] = kInf;
    b.rate[2 * n + j] = kInf;
    b.lo[n + j] = -kArmStateQdotFactor * l.qdot_max[j];
    b.hi[n + j] = kArmStateQdotFactor * l.qdot_max[j];
    b.lo[2 * n + j] = -kInteractionTauFactor * l.tau_max[j];
    b.hi[2 * n + j] = kInteractionTauFactor * l.tau_max[j];
  }
  b.jump = true;
  b.jump_margin = cfg.safety.jump_margin_rad;
  return b;
}

runtime::StreamBounds arm_command_bounds(const ExperimentConfig& cfg, const std::string& side) {
  const ArmLimitsConfig& l = arm_limits(cfg, side);
  const auto n = static_cast<std::size_t>(arm_joint_count(cfg.arm));
  runtime::StreamBounds b = periodic_stream_bounds(cfg, n);
  for (std::size_t j = 0; j < n; ++j) {
    b.lo[j] = -l.tau_max[j];
    b.hi[j] = l.tau_max[j];
  }
  return b;
}

}  // namespace teleop::node
