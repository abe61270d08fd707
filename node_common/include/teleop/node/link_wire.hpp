#pragma once
// How a link sample (teleop/system/link_sample.hpp) travels in a wire message (idl/teleop_msgs.idl):
// one codec per wire type and direction of the table in link_sample.hpp.
//   codec             dir  wire type     values (topic suffix)                         controller.type
//   MasterStateLink   fwd  MasterState   q_m, qdot_m, E_m^in (master_state)            arc, hashemzadeh, tdpa
//   WaveForwardLink   fwd  WaveVariable  u_m, q_m (wave_fwd)                           wave
//   EnvEstimateLink   bwd  EnvEstimate   theta_ext_hat (env_estimate)                  arc
//   WaveBackwardLink  bwd  WaveVariable  v_s, q_s (wave_bwd)                           wave
//   SlaveStateLink    bwd  SlaveState    q_s, qdot_s, F_s, E_s^in (slave_state)        hashemzadeh, tdpa
// A codec flattens every field its type carries to width(n) doubles for an arm of n joints
// (the model's, at run time), field by field: value f * n + j is field f of joint j, named
// "<field>[j]" (names(n)). pack(sample, n, msg) and sample(values, n) for the loop,
// get(msg, n, values) and put(values, n, count, msg) for the wire, bounds(cfg) for the listener's
// checks (plausibility.hpp, against the sender's limits). The messages keep fixed arrays of
// MAX_JOINTS (idl/): a sender writes n_joints = n and the first n entries (the rest zero); a
// receiver refuses n_joints != n as wrong_count, never truncated or padded. The nodes
// (link_traits.hpp) and channel_shaper (its slot pool keeps the flat values) share them;
// with_links(type, f) is the one mapping from controller.type to the pair of codecs.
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

/// The most values a sample of any codec carries: SlaveState's 4 fields x MAX_JOINTS.
constexpr int kMaxWireValues = 4 * teleop_msgs_MAX_JOINTS;

/// One per-joint array of a message and the link-sample field it carries.
template <class Msg, class Sample>
struct JointField {
  double (Msg::*msg)[teleop_msgs_MAX_JOINTS];
  JointVec Sample::*sample;
  LinkValue kind;
  const char* name;  ///< in the drop log: "<name>[j]"
};

/// A codec for a message of per-joint arrays and n_joints (Spec: Msg, Sample, kSender, kRawSuffix,
/// kDelayedSuffix, kFields, descriptor()).
template <class Spec>
struct JointLink : Spec {
  using Msg = typename Spec::Msg;
  using Sample = typename Spec::Sample;
  static constexpr int kFields = static_cast<int>(std::size(Spec::kFields));
  static constexpr std::uint32_t kMaxCount = teleop_msgs_MAX_JOINTS;  ///< the most n_joints a message carries
  static_assert(kFields * teleop_msgs_MAX_JOINTS <= kMaxWireValues, "kMaxWireValues is the largest codec's");

  /// Values per sample of an arm of n joints.
  static std::uint32_t width(int n) { return static_cast<std::uint32_t>(kFields * n); }
  /// n_joints of a valid sample of an arm of n joints.
  static std::uint32_t count_for(int n) { return static_cast<std::uint32_t>(n); }
  static std::uint32_t count(const Msg& m) { return m.n_joints; }
  static std::uint32_t flags(const Msg& m) { return m.flags; }
  /// The first n entries of each field, n <= kMaxCount (whatever n_joints says: the receiver checks it).
  static void get(const Msg& m, int n, double* v) {
    if (n < 0 || static_cast<std::uint32_t>(n) > kMaxCount)  // the receiver's own n: a caller's error
      throw std::invalid_argument("JointLink::get: " + std::to_string(n) + " joints, the message carries at most " +
                                  std::to_string(kMaxCount));
    for (int f = 0; f < kFields; ++f)
      for (int j = 0; j < n; ++j) v[f * n + j] = (m.*(Spec::kFields[f].msg))[j];
  }
  /// Values of stride n (n <= kMaxCount) into the first min(count, n) entries of each field,
  /// n_joints = count; the header is set apart. The nodes put count = n; channel_shaper forwards
  /// the count it received.
  static void put(const double* v, int n, std::uint32_t count, Msg& m) {
    m.n_joints = count;
    const int k = count < static_cast<std::uint32_t>(n) ? static_cast<int>(count) : n;
    for (int f = 0; f < kFields; ++f)
      for (int j = 0; j < k; ++j) (m.*(Spec::kFields[f].msg))[j] = v[f * n + j];
  }
  /// The sample of an arm of n joints into m (n_joints = n, the first n entries; the rest as m had them).
  static void pack(const Sample& s, int n, Msg& m) {
    m.n_joints = static_cast<std::uint32_t>(n);
    for (int f = 0; f < kFields; ++f)
      for (int j = 0; j < n; ++j) (m.*(Spec::kFields[f].msg))[j] = (s.*(Spec::kFields[f].sample))(j);
  }
  static Sample sample(const double* v, int n) {
    Sample s(n);
    for (int f = 0; f < kFields; ++f)
      for (int j = 0; j < n; ++j) (s.*(Spec::kFields[f].sample))(j) = v[f * n + j];
    return s;
  }
  /// Each value against the sender's limits (plausibility.hpp); positions with the jump bound,
  /// energies nondecreasing.
  static runtime::StreamBounds bounds(const ExperimentConfig& cfg) {
    const int n = wire_joints(cfg);
    runtime::StreamBounds b = periodic_stream_bounds(cfg, width(n));
    for (int f = 0; f < kFields; ++f)
      for (int j = 0; j < n; ++j) {
        const auto i = static_cast<std::size_t>(f * n + j);
        const ValueBound vb = link_value_bound(cfg, Spec::kSender, Spec::kFields[f].kind, static_cast<std::size_t>(j));
        b.lo[i] = vb.lo;
        b.hi[i] = vb.hi;
        b.rate[i] = vb.rate;
        b.nondecreasing[i] = vb.nondecreasing ? 1 : 0;
        if (Spec::kFields[f].kind == LinkValue::kPosition) b.jump = true;
      }
    b.jump_margin = cfg.safety.jump_margin_rad;
    return b;
  }
  /// "q_m[0]", ..., in packing order.
  static ValueNames names(int n) {
    const char* fields[kFields];
    for (int f = 0; f < kFields; ++f) fields[f] = Spec::kFields[f].name;
    return ValueNames(fields, kFields, n);
  }
};

namespace link_spec {

struct MasterState {
  using Msg = teleop_msgs_MasterState;
  using Sample = ForwardSample;
  static constexpr const char* kSender = "master";
  static constexpr const char* kRawSuffix = kMasterStateRaw;
  static constexpr const char* kDelayedSuffix = kMasterStateDelayed;
  static constexpr JointField<Msg, Sample> kFields[] = {{&Msg::q, &Sample::q, LinkValue::kPosition, "q_m"},
                                                        {&Msg::qdot, &Sample::qdot, LinkValue::kVelocity, "qdot_m"},
                                                        {&Msg::energy, &Sample::energy, LinkValue::kEnergy, "E_m_in"}};
  static const dds_topic_descriptor_t& descriptor() { return teleop_msgs_MasterState_desc; }
};

struct WaveForward {
  using Msg = teleop_msgs_WaveVariable;
  using Sample = ForwardSample;
  static constexpr const char* kSender = "master";
  static constexpr const char* kRawSuffix = kWaveForwardRaw;
  static constexpr const char* kDelayedSuffix = kWaveForwardDelayed;
  static constexpr JointField<Msg, Sample> kFields[] = {{&Msg::w, &Sample::w, LinkValue::kWave, "u_m"},
                                                        {&Msg::q, &Sample::q, LinkValue::kPosition, "q_m"}};
  static const dds_topic_descriptor_t& descriptor() { return teleop_msgs_WaveVariable_desc; }
};

struct WaveBackward {
  using Msg = teleop_msgs_WaveVariable;
  using Sample = BackwardSample;
  static constexpr const char* kSender = "slave";
  static constexpr const char* kRawSuffix = kWaveBackwardRaw;
  static constexpr const char* kDelayedSuffix = kWaveBackwardDelayed;
  static constexpr JointField<Msg, Sample> kFields[] = {{&Msg::w, &Sample::w, LinkValue::kWave, "v_s"},
                                                        {&Msg::q, &Sample::q, LinkValue::kPosition, "q_s"}};
  static const dds_topic_descriptor_t& descriptor() { return teleop_msgs_WaveVariable_desc; }
};

struct SlaveState {
  using Msg = teleop_msgs_SlaveState;
  using Sample = BackwardSample;
  static constexpr const char* kSender = "slave";
  static constexpr const char* kRawSuffix = kSlaveStateRaw;
  static constexpr const char* kDelayedSuffix = kSlaveStateDelayed;
  static constexpr JointField<Msg, Sample> kFields[] = {{&Msg::q, &Sample::q, LinkValue::kPosition, "q_s"},
                                                        {&Msg::qdot, &Sample::qdot, LinkValue::kVelocity, "qdot_s"},
                                                        {&Msg::effort, &Sample::effort, LinkValue::kEffort, "F_s"},
                                                        {&Msg::energy, &Sample::energy, LinkValue::kEnergy, "E_s_in"}};
  static const dds_topic_descriptor_t& descriptor() { return teleop_msgs_SlaveState_desc; }
};

}  // namespace link_spec

using MasterStateLink = JointLink<link_spec::MasterState>;
using WaveForwardLink = JointLink<link_spec::WaveForward>;
using WaveBackwardLink = JointLink<link_spec::WaveBackward>;
using SlaveStateLink = JointLink<link_spec::SlaveState>;

/// arc's backward link: theta_ext_hat = [B, K, C] (3.38), a fixed three (no n_joints) for any n.
struct EnvEstimateLink {
  using Msg = teleop_msgs_EnvEstimate;
  using Sample = BackwardSample;
  static constexpr std::uint32_t kMaxCount = kEnvParams;
  static constexpr const char* kRawSuffix = kEnvEstimateRaw;
  static constexpr const char* kDelayedSuffix = kEnvEstimateDelayed;
  static const dds_topic_descriptor_t& descriptor() { return teleop_msgs_EnvEstimate_desc; }

  static std::uint32_t width(int) { return kEnvParams; }
  static std::uint32_t count_for(int) { return kMaxCount; }
  static std::uint32_t count(const Msg&) { return kMaxCount; }
  static std::uint32_t flags(const Msg& m) { return m.flags; }
  static void get(const Msg& m, int, double* v) {
    for (int i = 0; i < kEnvParams; ++i) v[i] = m.theta_ext[i];
  }
  static void put(const double* v, int, std::uint32_t count, Msg& m) {
    for (std::uint32_t i = 0; i < count && i < kMaxCount; ++i) m.theta_ext[i] = v[i];
  }
  static void pack(const Sample& s, int, Msg& m) {
    for (int i = 0; i < kEnvParams; ++i) m.theta_ext[i] = s.theta_ext(i);
  }
  static Sample sample(const double* v, int n) {
    Sample s(n);
    s.theta_ext = EnvVec(v[0], v[1], v[2]);
    return s;
  }
  static runtime::StreamBounds bounds(const ExperimentConfig& cfg) { return theta_ext_bounds(cfg); }
  static ValueNames names(int) { return ValueNames::whole(kThetaExtNames, kEnvParams); }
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
