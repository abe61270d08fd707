#pragma once
// SampleGate: what every receiver does with an arrived sample on its listener thread (issue 6
// §1): the per-sample checks' verdict (sample_check.hpp, from the unpack), then the stream's
// writer / box / sequence / jump checks (stream_check.hpp); a sample of another writer than the
// locked one is foreign_writer whatever it holds (its malformed samples are not the stream's: a
// receiver acting on the stream's refusals, as the driver's safe action does, ignores them); a
// valid sample goes into the Inbox
// for the loop (marked Arrival::after_refusal when samples of the stream were refused since the one
// queued before it), a dropped one is counted by reason (Inbox::invalid_counts) and noted in the
// DropLog (a burst is logged once). Sized by the inbox's width (values per sample, run time);
// no lock, no allocation on this path.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "teleop/runtime/drop_log.hpp"
#include "teleop/runtime/inbox.hpp"
#include "teleop/runtime/stream_check.hpp"
#include "teleop/runtime/writer_lock.hpp"

namespace teleop::runtime {

class SampleGate {
 public:
  /// `inbox` and `clock` must outlive the gate; value_names: inbox.width() names that outlive it
  /// (or nullptr). Throws std::invalid_argument if the bounds' width is not the inbox's.
  SampleGate(Inbox& inbox, const StreamBounds& bounds, const ExperimentClock& clock, std::string stream,
             const char* const* value_names, DropLog::Sink sink)
      : inbox_(inbox), check_(bounds, lock_),
        log_(std::move(stream), inbox.invalid_counts(), clock, value_names, std::move(sink)) {
    if (bounds.width() != inbox.width())
      throw std::invalid_argument("SampleGate: bounds for " + std::to_string(bounds.width()) +
                                  " values, inbox of " + std::to_string(inbox.width()));
  }

  /// `basic`: the per-sample verdict, with `basic_detail` (e.g. the announced and expected counts
  /// of a wrong_count); `writer`: dds_sample_info_t::publication_handle. A sample of another
  /// width than the inbox's is wrong_count. Returns why the sample was dropped, or kNone when it
  /// passed (then queued, or counted as inbox overflow when the ring was full).
  SampleFault receive(SampleFault basic, std::uint64_t writer, const Arrival& a, FaultDetail basic_detail = {}) {
    FaultDetail d = basic_detail;
    SampleFault f = basic;
    if (f == SampleFault::kNone && a.width != inbox_.width()) {
      f = SampleFault::kCount;
      d.id = a.width;
      d.ref_id = inbox_.width();
    }
    if (f == SampleFault::kNone) {
      f = check_.check(writer, a.seq, a.t_exp, a.values, d);
    } else if (lock_.refuses(writer)) {  // another writer's bad sample is not the stream's: foreign
      d = FaultDetail{};
      d.id = writer;
      d.ref_id = lock_.locked();
      f = SampleFault::kForeignWriter;
    } else if (f == SampleFault::kNonFinite) {
      first_non_finite(a, d);
    }
    if (f != SampleFault::kNone) {
      inbox_.reject(f);
      log_.note(f, d);
      if (f != SampleFault::kForeignWriter) refused_ = true;  // another writer's samples are not the stream's
      return f;
    }
    Arrival q = a;
    q.after_refusal = refused_;
    if (inbox_.accept(q)) {  // full: overflow, not a reference
      check_.accepted(a.seq, a.t_exp, a.values);
      refused_ = false;
    }
    return SampleFault::kNone;
  }

  /// The locked writer's in-band end marker arrived: the sender's stream ended, and a restarted
  /// sender behind the same channel writer starts its nondecreasing values afresh (StreamCheck::stream_ended).
  void end_of_stream() { check_.stream_ended(); }

  /// The stream's writer lock: release() it when the locked writer is gone or its stream ended.
  WriterLock& writer_lock() { return lock_; }
  const WriterLock& writer_lock() const { return lock_; }
  std::uint64_t log_bursts() const { return log_.bursts(); }
  /// Times the stream checks re-anchored the sequence reference (StreamCheck::reanchors).
  std::uint64_t seq_reanchors() const { return check_.reanchors(); }
  /// Times the stream checks re-anchored the monotone reference (StreamCheck::monotone_reanchors).
  std::uint64_t monotone_reanchors() const { return check_.monotone_reanchors(); }

 private:
  static void first_non_finite(const Arrival& a, FaultDetail& d) {
    if (a.values == nullptr) return;
    for (std::uint32_t i = 0; i < a.width; ++i)
      if (!std::isfinite(a.values[i])) {
        d.index = static_cast<int>(i);
        d.value = a.values[i];
        return;
      }
  }

  Inbox& inbox_;
  WriterLock lock_;
  StreamCheck check_;
  bool refused_ = false;  // a sample of the stream was refused since the last one queued
  DropLog log_;  // last: its thread reads the counters above
};

}  // namespace teleop::runtime
