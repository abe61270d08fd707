#pragma once
// RawWriterLock: which raw writer a shaper direction relays (issue 6 §1, §2). The first writer
// whose sample arrives is locked; samples of any other writer are dropped (counted as
// "foreign_writer"). The lock is released when the locked writer's stream ends: its
// END_OF_STREAM message arrived, or it was lost without one (unmatched / not alive: a killed or
// stopped node, lease expiry), so a restarted node's new writer is locked next. Also keeps the
// stream's events (locks, ends) for summary.json. Not thread-safe: the caller serializes.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

namespace teleop::shaper {

struct StreamEvent {
  double t = 0.0;              ///< experiment time (s) at the shaper
  const char* what = "";       ///< "locked", "end_received", "end_synthesised"
  std::uint64_t writer = 0;    ///< publication handle of the raw writer
};

class RawWriterLock {
 public:
  static constexpr std::size_t kMaxEvents = 256;  ///< kept for the summary (later ones only counted)

  RawWriterLock() { events_.reserve(kMaxEvents); }

  /// A sample of writer `h` arrived at t: true if it is (now) the locked writer's.
  bool admit(std::uint64_t h, double t) {
    if (locked_ == 0) {
      locked_ = h;
      ++locks_;
      add(t, "locked", h);
    }
    if (h == locked_) return true;
    ++foreign_;
    return false;
  }
  /// The locked writer's stream ended at t (its marker, or `synthesised` after its loss).
  void end(double t, bool synthesised) {
    add(t, synthesised ? "end_synthesised" : "end_received", locked_);
    ++(synthesised ? ends_synthesised_ : ends_received_);
    locked_ = 0;
  }

  std::uint64_t locked() const { return locked_; }
  std::uint64_t foreign() const { return foreign_; }
  std::uint64_t ends() const { return ends_received_ + ends_synthesised_; }
  nlohmann::ordered_json to_json() const;

 private:
  void add(double t, const char* what, std::uint64_t h) {
    if (events_.size() < kMaxEvents) events_.push_back(StreamEvent{t, what, h});
  }
  std::uint64_t locked_ = 0, locks_ = 0, foreign_ = 0, ends_received_ = 0, ends_synthesised_ = 0;
  std::vector<StreamEvent> events_;
};

inline nlohmann::ordered_json RawWriterLock::to_json() const {
  nlohmann::ordered_json ev = nlohmann::ordered_json::array();
  for (const StreamEvent& e : events_) ev.push_back({{"t", e.t}, {"what", e.what}, {"writer", e.writer}});
  return {{"writers_locked", locks_},
          {"restarts", locks_ > 0 ? locks_ - 1 : 0},
          {"ends_received", ends_received_},
          {"ends_synthesised", ends_synthesised_},
          {"events", ev}};
}

}  // namespace teleop::shaper
