#pragma once
// How a link sample (teleop/system/link_sample.hpp) travels in a wire message (idl/teleop_msgs.idl):
// one codec per wire type and direction of the table in link_sample.hpp.
//   codec             dir  wire type     values (topic suffix)                         controller.type
//   MasterStateLink   fwd  MasterState   q_m, qdot_m, E_m^in (master_state)            arc, hashemzadeh, tdpa
//   WaveForwardLink   fwd  WaveVariable  u_m, q_m (wave_fwd)                           wave
//   EnvEstimateLink   bwd  EnvEstimate   theta_ext_hat (env_estimate)                  arc
//   WaveBackwardLink  bwd  WaveVariable  v_s, q_s (wave_bwd)                           wave
//   SlaveStateLink    bwd  SlaveState    q_s, qdot_s, F_s, E_s^in (slave_state)        hashemzadeh, tdpa
// A codec flattens every field its type carries to kValues doubles, field by field (value
// f * kArmJoints + j is field f of joint j, named kNames[f * kArmJoints + j]): values(sample) and
// sample(values) for the loop, get(msg) and put(values, count, msg) for the wire, bounds(cfg) for the
// listener's checks (plausibility.hpp, against the sender's limits). The nodes (link_traits.hpp) and
// channel_shaper (its slot pool keeps the flat values) share them; with_links(type, f) is the one
// mapping from controller.type to the pair of codecs.
#include <array>
#include <cstdint>
#include <iterator>
#include <stdexcept>
#include <string>

#include "teleop/config/experiment_config.hpp"
#include "teleop/node/plausibility.hpp"
#include "teleop/node/topics.hpp"
#include "teleop/runtime/stream_check.hpp"
#include "teleop/system/link_sample.hpp"
#include "teleop/system/side_controller.hpp"
#include "teleop_msgs.h"

namespace teleop::node {

/// The header every wire message has.
template <class Msg>
void set_header(Msg& m, std::uint64_t seq, std::int64_t stamp_ns, double t_exp, std::uint32_t flags) {
  m.seq = seq;
  m.source_stamp_ns = stamp_ns;
  m.t_exp = t_exp;
  m.flags = flags;
}

/// The codecs still carry kArmJoints joints per field: an arm model of another n is refused at
/// the node's start (config error) rather than sent truncated.
inline void require_wire_joints(const ExperimentConfig& cfg) {
  const int n = experiment_joints(cfg);
  if (n != kArmJoints)
    throw std::invalid_argument("arm: the nodes' wire codecs carry " + std::to_string(kArmJoints) +
                                " joints; the arm model has " + std::to_string(n) + " (teleop_sim runs any n)");
}

/// One per-joint array of a message and the link-sample field it carries.
template <class Msg, class Sample>
struct JointField {
  double (Msg::*msg)[teleop_msgs_MAX_JOINTS];
  JointVec Sample::*sample;
  LinkValue kind;
};

/// A codec for a message of per-joint arrays and n_joints (Spec: Msg, Sample, kSender, kRawSuffix,
/// kDelayedSuffix, kFields, kNames, descriptor()).
template <class Spec>
struct JointLink : Spec {
  using Msg = typename Spec::Msg;
  using Sample = typename Spec::Sample;
  static constexpr int kFields = static_cast<int>(std::size(Spec::kFields));
  static constexpr int kValues = kFields * kArmJoints;
  static constexpr std::uint32_t kMaxCount = kArmJoints;  ///< n_joints of a valid sample
  using Values = std::array<double, kValues>;
  static_assert(kArmJoints <= teleop_msgs_MAX_JOINTS, "the arm has more joints than the wire types carry");

  static std::uint32_t count(const Msg& m) { return m.n_joints; }
  static std::uint32_t flags(const Msg& m) { return m.flags; }
  /// The first kArmJoints entries of each field (whatever n_joints says: the receiver checks it).
  static void get(const Msg& m, double* v) {
    for (int f = 0; f < kFields; ++f)
      for (int j = 0; j < kArmJoints; ++j) v[f * kArmJoints + j] = (m.*(Spec::kFields[f].msg))[j];
  }
  /// The values of `n` joints (n <= kMaxCount) and n_joints = n; the header is set apart.
  static void put(const double* v, std::uint32_t n, Msg& m) {
    m.n_joints = n;
    for (int f = 0; f < kFields; ++f)
      for (std::uint32_t j = 0; j < n && j < kMaxCount; ++j) (m.*(Spec::kFields[f].msg))[j] = v[f * kArmJoints + j];
  }
  static Values values(const Sample& s) {
    Values v{};
    for (int f = 0; f < kFields; ++f)
      for (int j = 0; j < kArmJoints; ++j) v[static_cast<std::size_t>(f * kArmJoints + j)] = (s.*(Spec::kFields[f].sample))(j);
    return v;
  }
  static Sample sample(const Values& v) {
    Sample s(kArmJoints);
    for (int f = 0; f < kFields; ++f)
      for (int j = 0; j < kArmJoints; ++j) (s.*(Spec::kFields[f].sample))(j) = v[static_cast<std::size_t>(f * kArmJoints + j)];
    return s;
  }
  /// Each value against the sender's limits (plausibility.hpp); positions with the jump bound.
  static runtime::StreamBounds<kValues> bounds(const ExperimentConfig& cfg) {
    require_wire_joints(cfg);
    runtime::StreamBounds<kValues> b;
    for (int f = 0; f < kFields; ++f)
      for (int j = 0; j < kArmJoints; ++j) {
        const auto i = static_cast<std::size_t>(f * kArmJoints + j);
        const ValueBound vb = link_value_bound(cfg, Spec::kSender, Spec::kFields[f].kind, static_cast<std::size_t>(j));
        b.lo[i] = vb.lo;
        b.hi[i] = vb.hi;
        b.rate[i] = vb.rate;
        if (Spec::kFields[f].kind == LinkValue::kPosition) b.jump = true;
      }
    b.jump_margin = cfg.safety.jump_margin_rad;
    return b;
  }
};

namespace link_spec {

struct MasterState {
  using Msg = teleop_msgs_MasterState;
  using Sample = ForwardSample;
  static constexpr const char* kSender = "master";
  static constexpr const char* kRawSuffix = kMasterStateRaw;
  static constexpr const char* kDelayedSuffix = kMasterStateDelayed;
  static constexpr JointField<Msg, Sample> kFields[] = {{&Msg::q, &Sample::q, LinkValue::kPosition},
                                                        {&Msg::qdot, &Sample::qdot, LinkValue::kVelocity},
                                                        {&Msg::energy, &Sample::energy, LinkValue::kEnergy}};
  static constexpr const char* kNames[] = {"q_m[0]", "q_m[1]", "qdot_m[0]", "qdot_m[1]", "E_m_in[0]", "E_m_in[1]"};
  static const dds_topic_descriptor_t& descriptor() { return teleop_msgs_MasterState_desc; }
};

struct WaveForward {
  using Msg = teleop_msgs_WaveVariable;
  using Sample = ForwardSample;
  static constexpr const char* kSender = "master";
  static constexpr const char* kRawSuffix = kWaveForwardRaw;
  static constexpr const char* kDelayedSuffix = kWaveForwardDelayed;
  static constexpr JointField<Msg, Sample> kFields[] = {{&Msg::w, &Sample::w, LinkValue::kWave},
                                                        {&Msg::q, &Sample::q, LinkValue::kPosition}};
  static constexpr const char* kNames[] = {"u_m[0]", "u_m[1]", "q_m[0]", "q_m[1]"};
  static const dds_topic_descriptor_t& descriptor() { return teleop_msgs_WaveVariable_desc; }
};

struct WaveBackward {
  using Msg = teleop_msgs_WaveVariable;
  using Sample = BackwardSample;
  static constexpr const char* kSender = "slave";
  static constexpr const char* kRawSuffix = kWaveBackwardRaw;
  static constexpr const char* kDelayedSuffix = kWaveBackwardDelayed;
  static constexpr JointField<Msg, Sample> kFields[] = {{&Msg::w, &Sample::w, LinkValue::kWave},
                                                        {&Msg::q, &Sample::q, LinkValue::kPosition}};
  static constexpr const char* kNames[] = {"v_s[0]", "v_s[1]", "q_s[0]", "q_s[1]"};
  static const dds_topic_descriptor_t& descriptor() { return teleop_msgs_WaveVariable_desc; }
};

struct SlaveState {
  using Msg = teleop_msgs_SlaveState;
  using Sample = BackwardSample;
  static constexpr const char* kSender = "slave";
  static constexpr const char* kRawSuffix = kSlaveStateRaw;
  static constexpr const char* kDelayedSuffix = kSlaveStateDelayed;
  static constexpr JointField<Msg, Sample> kFields[] = {{&Msg::q, &Sample::q, LinkValue::kPosition},
                                                        {&Msg::qdot, &Sample::qdot, LinkValue::kVelocity},
                                                        {&Msg::effort, &Sample::effort, LinkValue::kEffort},
                                                        {&Msg::energy, &Sample::energy, LinkValue::kEnergy}};
  static constexpr const char* kNames[] = {"q_s[0]", "q_s[1]", "qdot_s[0]", "qdot_s[1]",
                                           "F_s[0]", "F_s[1]", "E_s_in[0]", "E_s_in[1]"};
  static const dds_topic_descriptor_t& descriptor() { return teleop_msgs_SlaveState_desc; }
};

}  // namespace link_spec

using MasterStateLink = JointLink<link_spec::MasterState>;
using WaveForwardLink = JointLink<link_spec::WaveForward>;
using WaveBackwardLink = JointLink<link_spec::WaveBackward>;
using SlaveStateLink = JointLink<link_spec::SlaveState>;

/// arc's backward link: theta_ext_hat = [B, K, C] (3.38), a fixed three (no n_joints).
struct EnvEstimateLink {
  using Msg = teleop_msgs_EnvEstimate;
  using Sample = BackwardSample;
  static constexpr int kValues = kEnvParams;
  static constexpr std::uint32_t kMaxCount = kEnvParams;
  using Values = std::array<double, kValues>;
  static constexpr const char* kRawSuffix = kEnvEstimateRaw;
  static constexpr const char* kDelayedSuffix = kEnvEstimateDelayed;
  static constexpr const char* const* kNames = kThetaExtNames;
  static const dds_topic_descriptor_t& descriptor() { return teleop_msgs_EnvEstimate_desc; }

  static std::uint32_t count(const Msg&) { return kMaxCount; }
  static std::uint32_t flags(const Msg& m) { return m.flags; }
  static void get(const Msg& m, double* v) {
    for (int i = 0; i < kValues; ++i) v[i] = m.theta_ext[i];
  }
  static void put(const double* v, std::uint32_t n, Msg& m) {
    for (std::uint32_t i = 0; i < n && i < kMaxCount; ++i) m.theta_ext[i] = v[i];
  }
  static Values values(const Sample& s) { return {s.theta_ext(0), s.theta_ext(1), s.theta_ext(2)}; }
  static Sample sample(const Values& v) {
    Sample s(kArmJoints);
    s.theta_ext = EnvVec(v[0], v[1], v[2]);
    return s;
  }
  static runtime::StreamBounds<kValues> bounds(const ExperimentConfig& cfg) {
    require_wire_joints(cfg);
    return theta_ext_bounds(cfg);
  }
};

/// The codecs of one controller.type, forward and backward.
template <class Fwd, class Bwd>
struct Links {
  using Forward = Fwd;
  using Backward = Bwd;
};

/// f(Links<forward codec, backward codec>{}) for controller.type (link_sample.hpp's table).
template <class F>
decltype(auto) with_links(ControllerType type, F&& f) {
  switch (type) {
    case ControllerType::kArc: return f(Links<MasterStateLink, EnvEstimateLink>{});
    case ControllerType::kWave: return f(Links<WaveForwardLink, WaveBackwardLink>{});
    case ControllerType::kHashemzadeh:
    case ControllerType::kTdpa: return f(Links<MasterStateLink, SlaveStateLink>{});
  }
  throw std::invalid_argument("controller.type: no wire types for this type");
}

}  // namespace teleop::node
