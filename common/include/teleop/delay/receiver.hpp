#pragma once
// Receiver policy for a control input arriving over a delayed channel (digest section 9).
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace teleop {

enum class ReceiverPolicy {
  kNewestByStamp,  ///< keep the sample with the newest source stamp; older/equal arrivals dropped
  kLatestArrival,  ///< keep whatever arrived last (to study reordering)
};

const char* to_string(ReceiverPolicy p);

/// Holds the sample a controller currently uses. Pure: stamps are passed in.
template <typename Payload>
class LatestSampleReceiver {
 public:
  explicit LatestSampleReceiver(ReceiverPolicy policy = ReceiverPolicy::kNewestByStamp)
      : policy_(policy) {}

  /// Offer an arrived sample with source stamp `t_send`. Returns true if it became current.
  bool offer(double t_send, const Payload& p) {
    return offer_with(t_send, [&](Payload& v) { v = p; });
  }
  /// The same decision; fill(Payload&) writes the sample in place only when it becomes current
  /// (the simulator unpacks its held samples so, and a dropped one costs no copy).
  template <class Fill>
  bool offer_with(double t_send, Fill&& fill) {
    if (has_ && policy_ == ReceiverPolicy::kNewestByStamp) {
      if (t_send == stamp_) {
        ++dropped_duplicate_;
        return false;
      }
      if (t_send < stamp_) {
        ++dropped_stale_;
        return false;
      }
    }
    fill(value_);
    stamp_ = t_send;
    has_ = true;
    ++accepted_;
    return true;
  }

  /// n arrivals older than the sample in use, counted stale as offer() would count them without
  /// being offered (NewestDelayLine drops them at push). std::logic_error before a first sample
  /// or under kLatestArrival, where they would not be stale.
  void count_stale(std::uint64_t n) {
    if (n == 0) return;
    if (!has_ || policy_ != ReceiverPolicy::kNewestByStamp)
      throw std::logic_error("LatestSampleReceiver: stale arrivals counted without a newer sample in use");
    dropped_stale_ += n;
  }

  bool has_value() const { return has_; }
  const Payload& value() const { return value_; }
  double stamp() const { return stamp_; }
  /// Age of the sample in use at t_now: the effective delay. NaN before the first sample.
  double age(double t_now) const {
    return has_ ? t_now - stamp_ : std::numeric_limits<double>::quiet_NaN();
  }
  ReceiverPolicy policy() const { return policy_; }
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t dropped_stale() const { return dropped_stale_; }
  std::uint64_t dropped_duplicate() const { return dropped_duplicate_; }

 private:
  ReceiverPolicy policy_;
  Payload value_{};
  double stamp_ = -std::numeric_limits<double>::infinity();
  bool has_ = false;
  std::uint64_t accepted_ = 0, dropped_stale_ = 0, dropped_duplicate_ = 0;
};

}  // namespace teleop
