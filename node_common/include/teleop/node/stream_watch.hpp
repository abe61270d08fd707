#pragma once
// StreamWatch: what a node knows about its delayed input stream (issue 6 §2), between the DDS
// listener and the control loop.
//  * Listener side (Cyclone threads, serialized by the Reader): the channel writer is the
//    channel_shaper's writer of the delayed topic, the first one to match (or to deliver a
//    sample); its loss (unmatched / not alive: the shaper killed, stopped past its lease, or
//    gone) bumps an atomic generation, and the next writer to match becomes the channel writer.
//    An END_OF_STREAM marker counts only from the channel writer.
//  * Loop side (no lock, no allocation, no DDS call): take_lost() sees a new loss; transition()
//    records each change of the stream status (time, status, reason) in a preallocated table.
//  * Any thread: the table is logged by the telemetry thread (log_new) and reported in summary.json.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include <nlohmann/json.hpp>
#include <spdlog/logger.h>

#include "teleop/dds/reader.hpp"
#include "teleop/system/input_status.hpp"

namespace teleop::node {

class StreamWatch {
 public:
  static constexpr std::size_t kMaxTransitions = 256;  ///< kept; later ones are only counted

  // ---- listener side ----
  void on_writer(const dds::WriterStatus& st, double t) {
    const std::uint64_t cw = channel_.load(std::memory_order_relaxed);
    if (st.alive) {
      writers_matched_.fetch_add(1, std::memory_order_relaxed);
      if (cw == 0) channel_.store(st.publication, std::memory_order_relaxed);
    } else if (st.publication == cw) {
      channel_.store(0, std::memory_order_relaxed);
      lost_t_.store(t, std::memory_order_relaxed);
      lost_gen_.fetch_add(1, std::memory_order_release);
    }
  }
  /// A sample (or marker) of writer `h`: true if `h` is the channel writer (taken if none yet).
  bool from_channel(std::uint64_t h) {
    std::uint64_t cw = channel_.load(std::memory_order_relaxed);
    if (cw == 0) channel_.compare_exchange_strong(cw, h, std::memory_order_relaxed);
    return channel_.load(std::memory_order_relaxed) == h;
  }
  void foreign_end() { foreign_ends_.fetch_add(1, std::memory_order_relaxed); }

  // ---- loop side ----
  /// True once per loss of the channel writer (the listener's time of it is in the summary).
  bool take_lost() {
    const std::uint64_t g = lost_gen_.load(std::memory_order_acquire);
    if (g == seen_gen_) return false;
    seen_gen_ = g;
    return true;
  }
  InputStream state() const { return state_; }
  /// Records a change of the stream status at tick time t; false if `s` is the current status.
  bool transition(double t, InputStream s, const char* reason) {
    if (s == state_) return false;
    state_ = s;
    const std::size_t n = count_.load(std::memory_order_relaxed);
    if (n < kMaxTransitions) table_[n] = Transition{t, s, reason};
    count_.store(n + 1, std::memory_order_release);
    ++by_status_[static_cast<std::size_t>(s)];
    return true;
  }

  // ---- any thread ----
  /// Logs the transitions recorded since the last call (telemetry thread, then once at the end).
  void log_new(spdlog::logger& log);
  /// The summary's "stream" section.
  nlohmann::json to_json() const;

 private:
  struct Transition {
    double t = 0.0;
    InputStream to = InputStream::kLive;
    const char* reason = "";
  };
  std::atomic<std::uint64_t> channel_{0}, lost_gen_{0}, writers_matched_{0}, foreign_ends_{0};
  std::atomic<double> lost_t_{0.0};
  std::uint64_t seen_gen_ = 0;                 // loop only
  InputStream state_ = InputStream::kLive;      // loop only
  std::array<std::uint64_t, 3> by_status_{};    // loop only; read after the loop
  std::array<Transition, kMaxTransitions> table_{};
  std::atomic<std::size_t> count_{0};
  std::size_t logged_ = 0;                      // log_new only
};

}  // namespace teleop::node
