#pragma once
// When the received stream begins a new incarnation of the two-port (control/energy_epoch.hpp),
// as a loop core sees it:
// - the other side's end marker was delivered: every sample accepted after it comes from a new
//   sender (channel_shaper forwards the marker behind every sample of the old stream);
// - this side joined a running experiment at t_join: a sample sent before t_join may have been used
//   by this side's predecessor, one sent at or after it cannot have been.
// begins() is true once, at the first tick whose sample in use satisfies the pending condition.
#include <cstdint>
#include <limits>

#include "teleop/delay/receiver.hpp"

namespace teleop {

/// Why an incarnation begins: the other side was restarted, or this side was.
enum class EpochCause { kPeerRestarted, kJoined };

class PeerEpoch {
 public:
  /// The other side's stream ended; `accepted` is the receiver's accepted() at its end marker.
  void peer_ended(std::uint64_t accepted) {
    pending_ = true;
    cause_ = EpochCause::kPeerRestarted;
    after_accepted_ = accepted;
    from_t_ = -std::numeric_limits<double>::infinity();
  }
  /// This side joined at t_join (its first tick); `accepted` as above.
  void joined(double t_join, std::uint64_t accepted) {
    pending_ = true;
    cause_ = EpochCause::kJoined;
    after_accepted_ = accepted;
    from_t_ = t_join;
  }
  template <class Payload>
  bool begins(const LatestSampleReceiver<Payload>& rx) {
    if (!pending_ || !rx.has_value() || rx.accepted() <= after_accepted_ || !(rx.stamp() >= from_t_)) return false;
    pending_ = false;
    return true;
  }
  /// The cause of the incarnation pending or last begun.
  EpochCause cause() const { return cause_; }

 private:
  bool pending_ = false;
  EpochCause cause_ = EpochCause::kJoined;
  std::uint64_t after_accepted_ = 0;
  double from_t_ = 0.0;
};

}  // namespace teleop
