#pragma once
// LinkTraits<Side, Out, In>: the traits run_node's NodeRun needs (node_run.hpp), made from one
// side (master_node/master_traits.hpp, slave_node/slave_traits.hpp: name, core, simulated arm,
// status line) and the codecs of what it sends and receives (link_wire.hpp). Every field the
// input type carries is unpacked, checked (n_joints = the model's n, finite, stamps; then the
// stream's bounds) and offered to the core as a whole link sample; out() is packed whole. n is
// the arm model's joint count (experiment_joints), given at run time.
#include <cstdint>

#include "teleop/node/link_wire.hpp"
#include "teleop/runtime/inbox.hpp"
#include "teleop/runtime/sample_check.hpp"

namespace teleop::node {

template <class Side, class Out, class In>
struct LinkTraits : Side {
  using OutLink = Out;
  using InLink = In;
  static constexpr const char* kOutSuffix = Out::kRawSuffix;
  static constexpr const char* kInSuffix = In::kDelayedSuffix;
  using OutMsg = typename Out::Msg;
  using InMsg = typename In::Msg;

  static const dds_topic_descriptor_t& out_desc() { return Out::descriptor(); }
  static const dds_topic_descriptor_t& in_desc() { return In::descriptor(); }
  /// Values per received sample for an arm of n joints.
  static std::uint32_t in_width(int n) { return In::width(n); }
  static ValueNames in_names(int n) { return In::names(n); }

  /// Listener thread: every field of m into v (in_width(n) values), with the per-sample checks;
  /// n_joints other than n is wrong_count, with the announced and expected counts in `d`.
  static runtime::SampleFault unpack(const InMsg& m, int n, std::int64_t arrival_rt, const runtime::SampleLimits& limits,
                                     double* v, runtime::FaultDetail& d) {
    const std::uint32_t expected = In::count_for(n);
    if (In::count(m) != expected) {
      d.id = In::count(m);
      d.ref_id = expected;
      return runtime::SampleFault::kCount;
    }
    In::get(m, n, v);
    const std::uint32_t w = In::width(n);
    return runtime::check_sample(w, w, v, m.source_stamp_ns, m.t_exp, arrival_rt, limits);
  }
  /// What the listener lets through (issue 6 §1): every value within the sender's bounds.
  static runtime::StreamBounds in_bounds(const ExperimentConfig& cfg) { return In::bounds(cfg); }
  static void offer(typename Side::Core& core, const runtime::Arrival& a, int n) {
    core.offer(a.t_exp, a.t_arrival - a.t_send, In::sample(a.values, n));
  }
  /// What the core sends after tick k (what the simulator pushes into its channel).
  static void fill(OutMsg& m, std::uint64_t k, double t, std::int64_t stamp, const typename Side::Core& core, int n) {
    m = OutMsg{};
    set_header(m, k, stamp, t, 0);
    Out::pack(core.out(), n, m);
  }
};

}  // namespace teleop::node
