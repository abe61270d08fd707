#pragma once
// SampleGate<N>: what every receiver does with an arrived sample on its listener thread (issue 6
// §1): the per-sample checks' verdict (sample_check.hpp, from the unpack), then the stream's
// writer / box / sequence / jump checks (stream_check.hpp); a valid sample goes into the Inbox
// for the loop, a dropped one is counted by reason (Inbox::invalid_counts) and noted in the
// DropLog (a burst is logged once). No lock, no allocation on this path.
#include <cmath>
#include <cstdint>
#include <string>

#include "teleop/runtime/drop_log.hpp"
#include "teleop/runtime/inbox.hpp"
#include "teleop/runtime/stream_check.hpp"
#include "teleop/runtime/writer_lock.hpp"

namespace teleop::runtime {

template <int N>
class SampleGate {
 public:
  /// `inbox` and `clock` must outlive the gate; value_names: N names in static storage.
  SampleGate(Inbox<N>& inbox, const StreamBounds<N>& bounds, const ExperimentClock& clock, std::string stream,
             const char* const* value_names, DropLog::Sink sink)
      : inbox_(inbox), check_(bounds, lock_),
        log_(std::move(stream), inbox.invalid_counts(), clock, value_names, std::move(sink)) {}

  /// `basic`: the per-sample verdict; `writer`: dds_sample_info_t::publication_handle.
  /// Returns why the sample was dropped, or kNone when it passed (then queued, or counted as
  /// inbox overflow when the ring was full).
  SampleFault receive(SampleFault basic, std::uint64_t writer, const Arrival<N>& a) {
    FaultDetail d;
    SampleFault f = basic;
    if (f == SampleFault::kNone) f = check_.check(writer, a.seq, a.t_exp, a.values, d);
    else if (f == SampleFault::kNonFinite) first_non_finite(a, d);
    if (f != SampleFault::kNone) {
      inbox_.reject(f);
      log_.note(f, d);
      return f;
    }
    if (inbox_.accept(a)) check_.accepted(a.seq, a.t_exp, a.values);  // full: overflow, not a reference
    return SampleFault::kNone;
  }

  /// The stream's writer lock: release() it when the locked writer is gone or its stream ended.
  WriterLock& writer_lock() { return lock_; }
  const WriterLock& writer_lock() const { return lock_; }
  std::uint64_t log_bursts() const { return log_.bursts(); }

 private:
  static void first_non_finite(const Arrival<N>& a, FaultDetail& d) {
    for (int i = 0; i < N; ++i)
      if (!std::isfinite(a.values[static_cast<std::size_t>(i)])) {
        d.index = i;
        d.value = a.values[static_cast<std::size_t>(i)];
        return;
      }
  }

  Inbox<N>& inbox_;
  WriterLock lock_;
  StreamCheck<N> check_;
  DropLog log_;  // last: its thread reads the counters above
};

}  // namespace teleop::runtime
