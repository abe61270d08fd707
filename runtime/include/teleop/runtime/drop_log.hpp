#pragma once
// DropLog: the log of the dropped samples of one received stream (issue 6 §1): a burst of drops
// gives a few lines, never one per sample. The listener calls note() after counting a drop in
// the FaultCounts; a reporter thread writes through `sink`:
//   - the first drop of a burst at once, with its reason, value and time;
//   - while drops continue, one line per window (1 s) with the count by reason;
//   - a line when a whole window passed without a drop (the burst has stopped), with its totals.
// note() is lock-free and allocates nothing: the first drop's details are handed over through
// an armed flag (release/acquire) and a sem_post wakes the reporter.
#include <semaphore.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "teleop/runtime/experiment_clock.hpp"
#include "teleop/runtime/sample_check.hpp"

namespace teleop::runtime {

class DropLog {
 public:
  using Sink = std::function<void(const std::string& line)>;
  /// stream: the topic, named in every line; value_names: one per value, static storage (or nullptr).
  DropLog(std::string stream, const FaultCounts& counts, const ExperimentClock& clock, const char* const* value_names,
          Sink sink, double window_s = 1.0);
  ~DropLog();  // ends the thread; a burst still going is summed up
  DropLog(const DropLog&) = delete;
  DropLog& operator=(const DropLog&) = delete;

  /// Listener thread, after counts.add(f). Lock-free, no allocation.
  void note(SampleFault f, const FaultDetail& d);
  std::uint64_t bursts() const { return bursts_.load(std::memory_order_relaxed); }

 private:
  using Snapshot = std::array<std::uint64_t, kSampleFaultKinds>;
  void run(Snapshot before);
  Snapshot snapshot() const;
  std::string by_reason(const Snapshot& from, const Snapshot& to) const;
  bool sleep_until(std::int64_t mono_ns);  ///< false when stopped

  const std::string stream_;
  const FaultCounts& counts_;
  const ExperimentClock& clock_;
  const char* const* names_;
  const Sink sink_;
  const double window_s_;
  // Handed over from note() to the reporter: written only while armed_, read only after.
  std::atomic<bool> armed_{true};
  SampleFault first_ = SampleFault::kNone;
  FaultDetail first_detail_;
  double first_t_ = 0.0;
  std::atomic<std::int64_t> last_drop_ns_{0};  ///< CLOCK_MONOTONIC of the newest drop
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> bursts_{0};
  sem_t wake_;
  std::thread thread_;
};

}  // namespace teleop::runtime
