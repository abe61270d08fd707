#pragma once
// Private: the YAML layout of ExperimentConfig, written once. The reader (config_reader.cpp),
// the writer (config_writer.cpp) and the finiteness check (config_validate.cpp) all walk the
// config through visit_experiment(), so key names cannot drift between them.
//
// A visitor V provides:
//   section(key, body)                 nested map; body() visits its fields
//   field(key, T& value)               T = std::string, double, std::uint64_t, int, bool
//   list(key, std::array<double,N>&, Shape::kList)           exactly N numbers
//   list(key, std::vector<double>&, Shape)                   sized by the arm: n joints or P parameters
//   optional_list(key, bool& is_set, std::vector<double>&, Shape)   Shape kParams (P numbers) or
//                                      kTargetParams; null/absent = not set (empty)
//   windows(key, std::vector<OutageWindow>&)   a list of [start_s, end_s] pairs; null = none
//   enumeration(key, E& value, const EnumName<E> (&names)[N])
// Cfg may be const (writer, checks) or not (reader).
#include <cstddef>
#include <string>
#include <vector>

#include "teleop/config/experiment_config.hpp"

namespace teleop::config_detail {

/// How a numeric list may be written in YAML.
enum class Shape {
  kList,         ///< exactly N numbers (a std::array)
  kJoints,       ///< n numbers (one per joint, arm_joint_count), or one number meaning all n
  kParams,       ///< P numbers (arm_param_count), or one number meaning all P
  kJointsOfArm,  ///< arm.J: for arm.model linear its length is n (a list); else unused, kept as written
  kLinearJoints, ///< arm.damping: for arm.model linear as kJoints; else unused, kept as written
  kTargetParams, ///< target.theta: arm_target_param_count numbers (urdf: the 10 n standard parameters)
};

template <class E>
struct EnumName {
  E value;
  const char* name;
};

inline constexpr EnumName<CoriolisForm> kCoriolisNames[] = {
    {CoriolisForm::kChristoffel, "christoffel"}, {CoriolisForm::kPrinted, "printed"}};
inline constexpr EnumName<AdaptiveLawSign> kAdaptiveLawNames[] = {
    {AdaptiveLawSign::kResolved, "resolved"}, {AdaptiveLawSign::kPrinted, "printed"}};
inline constexpr EnumName<EstimatorSign> kEstimatorSignNames[] = {
    {EstimatorSign::kResolved, "resolved"}, {EstimatorSign::kPrinted, "printed"}};
inline constexpr EnumName<MeasurementSource> kSourceNames[] = {
    {MeasurementSource::kSensor, "sensor"}, {MeasurementSource::kObserver, "observer"}};
inline constexpr EnumName<UpdateOrder> kUpdateOrderNames[] = {
    {UpdateOrder::kUpdateFirst, "update_first"}, {UpdateOrder::kTorqueFirst, "torque_first"}};
inline constexpr EnumName<HumanInputConfig::Kind> kHumanKindNames[] = {
    {HumanInputConfig::Kind::kSine, "sine"},
    {HumanInputConfig::Kind::kSquare, "square"},
    {HumanInputConfig::Kind::kStep, "step"},
    {HumanInputConfig::Kind::kZero, "zero"},
    {HumanInputConfig::Kind::kCsv, "csv"}};
inline constexpr EnumName<ReceiverPolicy> kPolicyNames[] = {
    {ReceiverPolicy::kNewestByStamp, "newest"}, {ReceiverPolicy::kLatestArrival, "latest_arrival"}};
inline constexpr EnumName<DelayProcessConfig::Kind> kProcessNames[] = {
    {DelayProcessConfig::Kind::kConstant, "constant"},
    {DelayProcessConfig::Kind::kUniform, "uniform"},
    {DelayProcessConfig::Kind::kPiecewise, "piecewise"},
    {DelayProcessConfig::Kind::kSmooth, "smooth"},
    {DelayProcessConfig::Kind::kTrace, "trace"}};
inline constexpr EnumName<LossModelKind> kLossModelNames[] = {
    {LossModelKind::kBernoulli, "bernoulli"}, {LossModelKind::kGilbertElliott, "gilbert_elliott"}};

inline constexpr EnumName<ArmModelKind> kArmModelNames[] = {
    {ArmModelKind::kTwoLink, "two_link"}, {ArmModelKind::kLinear, "linear"}, {ArmModelKind::kChain, "urdf"}};
inline constexpr EnumName<ControllerType> kControllerNames[] = {{ControllerType::kArc, "arc"},
                                                               {ControllerType::kWave, "wave"},
                                                               {ControllerType::kHashemzadeh, "hashemzadeh"},
                                                               {ControllerType::kTdpa, "tdpa"}};

inline constexpr EnumName<DriverSafeAction> kDriverSafeActionNames[] = {
    {DriverSafeAction::kHoldDamped, "hold_damped"}, {DriverSafeAction::kZeroTorque, "zero_torque"}};

template <class E, std::size_t N>
const char* enum_name(E value, const EnumName<E> (&names)[N]) {
  for (const auto& n : names)
    if (n.value == value) return n.name;
  return "?";
}

template <class E, std::size_t N>
std::string enum_choices(const EnumName<E> (&names)[N]) {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) s += (i ? "|" : "") + std::string(names[i].name);
  return s;
}

/// master and slave share the controller keys (3.12, 3.28).
template <class V, class A>
void visit_arm_controller(V& v, A& a) {
  v.list("K1", a.K1, Shape::kJoints);
  v.list("K2", a.K2, Shape::kJoints);
  v.list("Kd", a.Kd, Shape::kJoints);
  v.list("gamma", a.gamma, Shape::kParams);
  v.optional_list("theta_hat0", a.theta_hat0_set, a.theta_hat0, Shape::kParams);
  v.enumeration("adaptive_law", a.adaptive_law, kAdaptiveLawNames);
  v.enumeration("update_order", a.update_order, kUpdateOrderNames);
  v.field("boundary_layer", a.boundary_layer);
  v.section("projection", [&] {
    v.field("enabled", a.projection.enabled);
    v.list("min", a.projection.min, Shape::kParams);
    v.list("max", a.projection.max, Shape::kParams);
  });
  v.list("q0", a.q0, Shape::kJoints);
  v.list("qdot0", a.qdot0, Shape::kJoints);
}

template <class V, class L>
void visit_arm_limits(V& v, L& l) {
  v.list("tau_max", l.tau_max, Shape::kJoints);
  v.list("qdot_max", l.qdot_max, Shape::kJoints);
  v.list("q_min", l.q_min, Shape::kJoints);
  v.list("q_max", l.q_max, Shape::kJoints);
  v.list("tau_rate_max", l.tau_rate_max, Shape::kJoints);
  v.field("limit_rate", l.limit_rate);
  v.field("tau_cutoff_hz", l.tau_cutoff_hz);
  v.list("tau_interaction_max", l.tau_interaction_max, Shape::kJoints);
}

template <class V, class D>
void visit_delay_process(V& v, D& d) {
  v.enumeration("process", d.kind, kProcessNames);
  v.field("value_s", d.value_s);
  v.field("min_s", d.min_s);
  v.field("max_s", d.max_s);
  v.field("hold_s", d.hold_s);
  v.field("max_rate", d.max_rate);
  v.field("trace_path", d.trace_path);
  v.enumeration("loss_model", d.loss_model, kLossModelNames);
  v.field("loss", d.loss);
  v.section("ge", [&] {  // Gilbert-Elliott two-state chain, per sample
    v.field("p_good_to_bad", d.ge.p_good_to_bad);
    v.field("p_bad_to_good", d.ge.p_bad_to_good);
    v.field("loss_good", d.ge.loss_good);
    v.field("loss_bad", d.ge.loss_bad);
  });
  v.windows("outage", d.outage);
}

template <class V, class Cfg>
void visit_experiment(V& v, Cfg& c) {
  v.section("run", [&] {
    v.field("name", c.run.name);
    v.field("duration_s", c.run.duration_s);
    v.field("rate_hz", c.run.rate_hz);
    v.field("seed", c.run.seed);
    v.field("telemetry_rate_hz", c.run.telemetry_rate_hz);
    v.field("window_s", c.run.window_s);
    v.field("settle_threshold", c.run.settle_threshold);
    v.field("divergence_bound", c.run.divergence_bound);
  });
  v.section("arm", [&] {
    v.enumeration("model", c.arm.model, kArmModelNames);
    v.field("m1", c.arm.m1);
    v.field("m2", c.arm.m2);
    v.field("l1", c.arm.l1);
    v.field("l2", c.arm.l2);
    v.field("g", c.arm.g);
    v.enumeration("coriolis", c.arm.coriolis, kCoriolisNames);
    v.field("urdf_path", c.arm.urdf_path);
    v.field("base_link", c.arm.base_link);
    v.field("tip_link", c.arm.tip_link);
    v.list("J", c.arm.J, Shape::kJointsOfArm);
    v.list("damping", c.arm.damping, Shape::kLinearJoints);
  });
  v.section("disturbance", [&] {
    v.list("amplitude", c.disturbance.amplitude, Shape::kJoints);
    v.list("period_s", c.disturbance.period_s, Shape::kJoints);
    v.list("phase_rad", c.disturbance.phase_rad, Shape::kJoints);
  });
  v.section("human", [&] {
    v.enumeration("kind", c.human.kind, kHumanKindNames);
    v.list("amplitude", c.human.amplitude, Shape::kJoints);
    v.list("period_s", c.human.period_s, Shape::kJoints);
    v.list("offset", c.human.offset, Shape::kJoints);
    v.list("step_time_s", c.human.step_time_s, Shape::kJoints);
    v.field("csv_path", c.human.csv_path);
  });
  v.section("environment", [&] {
    v.field("B", c.environment.B);
    v.field("K", c.environment.K);
    v.field("C", c.environment.C);
    v.section("contact", [&] {
      v.field("enabled", c.environment.contact_enabled);
      v.list("q_contact", c.environment.q_contact, Shape::kJoints);
    });
  });
  v.section("controller", [&] {
    v.enumeration("type", c.controller.type, kControllerNames);
    v.section("wave", [&] {
      v.list("b", c.controller.wave.b, Shape::kJoints);
      v.list("slave_kv", c.controller.wave.slave_kv, Shape::kJoints);
      v.field("gravity_compensation", c.controller.wave.gravity_compensation);
    });
    v.section("hashemzadeh", [&] {
      v.list("K", c.controller.hashemzadeh.K, Shape::kJoints);
      v.list("K_delta", c.controller.hashemzadeh.K_delta, Shape::kJoints);
      v.list("gamma_m", c.controller.hashemzadeh.gamma_m, Shape::kParams);
      v.list("gamma_s", c.controller.hashemzadeh.gamma_s, Shape::kParams);
      v.field("boundary_layer", c.controller.hashemzadeh.boundary_layer);
      v.field("eps_min", c.controller.hashemzadeh.eps_min);
    });
    v.section("tdpa", [&] {
      v.list("kp", c.controller.tdpa.kp, Shape::kJoints);
      v.list("kd", c.controller.tdpa.kd, Shape::kJoints);
      v.field("passivity_controller", c.controller.tdpa.passivity_controller);
      v.list("master_damping", c.controller.tdpa.master_damping, Shape::kJoints);
      v.list("alpha_max", c.controller.tdpa.alpha_max, Shape::kJoints);
      v.field("gravity_compensation", c.controller.tdpa.gravity_compensation);
    });
  });
  v.section("target", [&] { v.optional_list("theta", c.target.theta_set, c.target.theta, Shape::kTargetParams); });
  v.section("master", [&] { visit_arm_controller(v, c.master); });
  v.section("slave", [&] {
    visit_arm_controller(v, c.slave);
    v.field("Z_r", c.slave.Z_r);
  });
  v.section("estimator", [&] {
    v.field("nu", c.estimator.nu);
    v.field("alpha", c.estimator.alpha);
    v.field("beta_max", c.estimator.beta_max);
    v.field("gamma0", c.estimator.gamma0);
    v.list("theta0", c.estimator.theta0, Shape::kList);
    v.list("min", c.estimator.min, Shape::kList);
    v.list("max", c.estimator.max, Shape::kList);
    v.enumeration("sign", c.estimator.sign, kEstimatorSignNames);
    v.enumeration("source", c.estimator.source, kSourceNames);
    v.field("observer_gain", c.estimator.observer_gain);
  });
  v.section("channel", [&] {
    v.enumeration("policy", c.channel.policy, kPolicyNames);
    v.section("forward", [&] { visit_delay_process(v, c.channel.forward); });
    v.section("backward", [&] { visit_delay_process(v, c.channel.backward); });
  });
  v.section("safety", [&] {
    v.section("master", [&] { visit_arm_limits(v, c.safety.master); });
    v.section("slave", [&] { visit_arm_limits(v, c.safety.slave); });
    v.field("jump_margin_rad", c.safety.jump_margin_rad);
    v.field("start_tolerance_rad", c.safety.start_tolerance_rad);
    v.list("hold_kp", c.safety.hold_kp, Shape::kJoints);
    v.list("hold_kd", c.safety.hold_kd, Shape::kJoints);
    v.field("ramp_s", c.safety.ramp_s);
    v.field("reference_gap_s", c.safety.reference_gap_s);
    v.field("fault_log_ticks", c.safety.fault_log_ticks);
    v.field("driver_deadline_periods", c.safety.driver_deadline_periods);
    v.enumeration("driver_safe_action", c.safety.driver_safe_action, kDriverSafeActionNames);
    v.list("driver_damping", c.safety.driver_damping, Shape::kJoints);
  });
  v.section("dds", [&] {
    v.field("domain", c.dds.domain);
    v.field("topic_prefix", c.dds.topic_prefix);
  });
  v.section("security", [&] {
    v.field("enabled", c.security.enabled);
    v.field("dir", c.security.dir);
  });
}

}  // namespace teleop::config_detail
