#pragma once
// StreamWatch: what a node knows about its delayed input stream (issue 6 §2), between the DDS
// listener and the control loop.
//  * Listener side (Cyclone threads, serialized by the Reader): the channel writer is the writer
//    the wire checks locked (runtime::WriterLock: the first whose sample reached the stream
//    checks, normally the channel_shaper's writer of the delayed topic). Matching alone, or a
//    sample refused before those checks, makes no writer the channel. The locked writer's loss
//    (unmatched / not alive: the shaper killed, stopped past its lease, or gone) releases the lock
//    and bumps an atomic generation, whatever other writers are matched; while none is locked,
//    the loss of the last matched writer does the same. An END_OF_STREAM marker counts only from
//    the locked writer (or from any writer while none is locked: ending is the safe direction).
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
#include "teleop/runtime/writer_lock.hpp"
#include "teleop/system/input_status.hpp"

namespace teleop::node {

class StreamWatch {
 public:
  static constexpr std::size_t kMaxTransitions = 256;  ///< kept; later ones are only counted

  // ---- listener side ----
  /// A writer of the delayed topic matched (alive) or was lost (not alive); `lock`: the stream
  /// checks' writer lock, released here when its writer is lost.
  void on_writer(const dds::WriterStatus& st, double t, runtime::WriterLock& lock) {
    if (st.alive) {
      writers_matched_.fetch_add(1, std::memory_order_relaxed);
      add_alive(st.publication);
      return;
    }
    const bool was_alive = remove_alive(st.publication);
    const bool channel_lost = lock.release_if(st.publication) ||
                              (was_alive && lock.locked() == runtime::WriterLock::kNone && alive_n_ == 0 && !alive_overflow_);
    if (!channel_lost) return;
    lost_t_.store(t, std::memory_order_relaxed);
    lost_gen_.fetch_add(1, std::memory_order_release);
  }
  /// An END_OF_STREAM marker of writer `h`: true if it ends the stream (h is the locked writer,
  /// or none is locked); false: counted as another writer's marker.
  bool end_from_channel(std::uint64_t h, const runtime::WriterLock& lock) {
    const std::uint64_t cw = lock.locked();
    if (cw == runtime::WriterLock::kNone || cw == h) return true;
    foreign_ends_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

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
  static constexpr std::size_t kAliveKept = 16;  // matched writers tracked (more: the last-writer rule is off)
  void add_alive(std::uint64_t h) {
    for (std::size_t i = 0; i < alive_n_; ++i)
      if (alive_[i] == h) return;
    if (alive_n_ == kAliveKept) {
      alive_overflow_ = true;
      return;
    }
    alive_[alive_n_++] = h;
  }
  bool remove_alive(std::uint64_t h) {
    for (std::size_t i = 0; i < alive_n_; ++i)
      if (alive_[i] == h) {
        alive_[i] = alive_[--alive_n_];
        return true;
      }
    return false;
  }

  std::array<std::uint64_t, kAliveKept> alive_{};  // listener only: the writers matched and alive
  std::size_t alive_n_ = 0;                         // listener only
  bool alive_overflow_ = false;                     // listener only
  std::atomic<std::uint64_t> lost_gen_{0}, writers_matched_{0}, foreign_ends_{0};
  std::atomic<double> lost_t_{0.0};
  std::uint64_t seen_gen_ = 0;                 // loop only
  InputStream state_ = InputStream::kLive;      // loop only
  std::array<std::uint64_t, 3> by_status_{};    // loop only; read after the loop
  std::array<Transition, kMaxTransitions> table_{};
  std::atomic<std::size_t> count_{0};
  std::size_t logged_ = 0;                      // log_new only
};

}  // namespace teleop::node
