#pragma once
// When the simulator's peer learns that a side's stream has ended at its fault. The nodes end a
// faulted node's output stream at the fault tick (END_OF_STREAM in-band, node_run.hpp
// end_stream_at_fault) and channel_shaper releases that marker behind every sample it holds; so
// here the marker arrives at the fault time or at the latest due time of the samples sent before
// it, whichever is later, and the peer takes it before its first tick at or after that.
#include <algorithm>

namespace teleop {

class StreamEndMarker {
 public:
  /// A sample sent at t, due at t + delay (the channel's requested delay).
  void sent(double t, double delay) { latest_due_ = std::max(latest_due_, t + delay); }
  /// The stream ends at t (a fault): nothing is sent from here; idempotent.
  void end(double t) {
    if (ended_) return;
    ended_ = true;
    due_ = std::max(t, latest_due_);
  }
  bool ended() const { return ended_; }
  /// True once: at the peer's first tick at or after the marker's arrival.
  bool arrives(double t) {
    if (!ended_ || given_ || t < due_) return false;
    given_ = true;
    return true;
  }

 private:
  double latest_due_ = 0.0, due_ = 0.0;
  bool ended_ = false, given_ = false;
};

}  // namespace teleop
