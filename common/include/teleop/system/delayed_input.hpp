#pragma once
// The delayed control input of one side: q_m(t - T1) at the slave, theta_ext_hat(t - T2) at the
// master. Arrivals go through the receiver policy (newest by source stamp by default); the
// per-sample delay (arrival - send) of every sample taken into use is kept for the summary.
#include <nlohmann/json.hpp>

#include "teleop/delay/receiver.hpp"
#include "teleop/report/side_report.hpp"
#include "teleop/report/telemetry.hpp"
#include "teleop/util/running_stats.hpp"

namespace teleop {

template <typename Payload>
class DelayedInput {
 public:
  explicit DelayedInput(ReceiverPolicy policy) : rx_(policy) {}

  /// A sample sent at t_send (its nominal experiment time) arrived sample_delay = arrival - send
  /// later. Returns true if it became the one in use.
  bool offer(double t_send, double sample_delay, const Payload& value) {
    return offer_with(t_send, sample_delay, [&](Payload& v) { v = value; });
  }
  /// The same; fill(Payload&) writes the sample only if it is taken into use (LatestSampleReceiver::offer_with).
  template <class Fill>
  bool offer_with(double t_send, double sample_delay, Fill&& fill) {
    if (!rx_.offer_with(t_send, fill)) return false;
    last_sample_delay_ = sample_delay;
    sample_delay_.add(sample_delay);
    return true;
  }

  /// n arrivals known stale without being offered (LatestSampleReceiver::count_stale).
  void count_stale(std::uint64_t n) { rx_.count_stale(n); }

  /// The sample in use, or nullptr before the first arrival.
  const Payload* current() const { return rx_.has_value() ? &rx_.value() : nullptr; }
  /// Effective delay at t: the age of the sample in use (NaN before the first).
  double age(double t) const { return rx_.age(t); }
  double last_sample_delay() const { return last_sample_delay_; }
  const LatestSampleReceiver<Payload>& receiver() const { return rx_; }
  const RunningStats& sample_delay() const { return sample_delay_; }

  /// Adds the receiver's part to a DelayReport's JSON: stale drops, per-sample delays, counts.
  /// `lost` is only known to the channel, so it is left null here.
  void annotate(nlohmann::json& d) const {
    d["dropped_stale"] = rx_.dropped_stale() + rx_.dropped_duplicate();
    d["sample_mean_s"] = json_number(sample_delay_.mean());
    d["sample_max_s"] = json_number(sample_delay_.max());
    d["accepted"] = rx_.accepted();
    d["dropped_duplicate"] = rx_.dropped_duplicate();
    d["lost"] = nullptr;
  }

 private:
  LatestSampleReceiver<Payload> rx_;
  double last_sample_delay_ = TelemetryRecord::kNaN;
  RunningStats sample_delay_;
};

}  // namespace teleop
