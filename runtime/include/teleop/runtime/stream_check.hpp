#pragma once
// StreamCheck: the stateful plausibility checks of one received stream (issue 6 §1), after the
// per-sample checks of sample_check.hpp and before a sample is queued for the loop:
//  1. writer: only the writer locked by WriterLock ("foreign_writer");
//  2. box: lo <= v <= hi for every value ("out_of_range");
//  3. sequence, relative to the newest accepted sample by t_exp (the receiver's newest-by-stamp
//     order): the same seq again is "duplicate_seq"; a sample newer by t_exp with a lower seq is
//     "old_seq"; one whose seq advanced by more than the periods its t_exp advanced (one sample a
//     period, rate_hz) is "seq_jump": taken as the reference, a seq far ahead would make every later
//     sample "old_seq", and the stream would be refused for good. The reference can still be the
//     odd one out (the first sample after a new lock is not checked: a seq far ahead or behind
//     becomes it). Refusals by these sequence rules that agree with one another (each against the
//     first of them: seq and t_exp on the same side, the seq difference within the same bound;
//     in any arrival order, as random delays deliver them), at least kReanchorRun of them over at
//     least kReanchorSpanS of t_exp, with no newer sample passing meanwhile, re-anchor it: the last
//     of them is checked on as the first of a stream (counted: reanchors()). A short burst of
//     corrupt seqs (a few samples) stays refused. A sample older by t_exp is late,
//     not invalid: it goes on and the receiver counts it as dropped_stale (with per-sample random
//     delays the channel releases samples out of order by design; the shaper keeps the original seq
//     and t_exp, so seq order = t_exp order);
//  4. jump (if enabled): |v - v_ref| <= rate * |t_exp - t_ref| + margin against the newest
//     accepted sample; |t_exp - t_ref| makes the bound hold for late (older) samples too. A value
//     whose rate is +infinity has no jump bound (a velocity next to the positions of a sample).
//  5. monotone: a value marked nondecreasing (tdpa's E^in: a sum of nonnegative works, monotone
//     in floating point too, so no margin) is "non_monotone" when it is lower than the newest
//     accepted sample's in a sample newer by t_exp, or higher in an older one. Its reference is
//     the sender's stream's, since a restarted sender counts from 0 again: cleared by a new writer
//     lock (a restarted channel) and by stream_ended() (the in-band end marker: a node restarted
//     behind the same channel_shaper keeps the channel's writer, and so the lock); a stream's first
//     sample has none. A restarted sender's samples that overtake the old stream's end marker
//     (per-sample random delays) are refused until it arrives, or until kReanchorRun of them
//     re-anchor the reference (below).
//     A reference that is itself the odd one out (a corrupt value within the box, accepted as the
//     newest, or first) would refuse every later sample for good, and the receiver would go on with
//     it: kReanchorRun refusals that agree with one another (each against the first of them: not
//     lower when newer, not higher when older), with no newer sample passing meanwhile, re-anchor
//     it (the last of them is checked on as the first of a stream; counted: monotone_reanchors()).
//     Unlike the sequence rules no span of t_exp is asked for: a corrupt reference stays in use
//     while its refusals last (kReanchorRun samples, not 0.1 s), and a corrupt burst that
//     re-anchors can only have been lower when newer, which the stream's next newer sample, higher,
//     replaces (or higher when older: a late sample, which the newest-by-stamp receiver drops).
// The writer of the first sample that reaches check() is locked (before its values are checked:
// the lock is about who sends, not what). A new writer lock starts the sequence and the monotone
// reference afresh; the jump reference is kept (the same arm can move only so fast whoever
// reports it). The first sample of a stream has no jump reference.
// Sized at construction by the bounds' width (values per sample); listener thread only (not
// thread-safe); no allocation after construction.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "teleop/runtime/sample_check.hpp"
#include "teleop/runtime/writer_lock.hpp"

namespace teleop::runtime {

/// The most a seq may advance over a t_exp advance dt > 0 in a stream of one sample a period at
/// rate_hz: ceil(1.01 rate_hz dt) + slack (1 % and `slack` periods for a sender's clock and
/// rounding); saturates instead of converting a huge dt out of range.
inline std::uint64_t max_seq_advance(double rate_hz, double dt, std::uint64_t slack) {
  const double periods = std::ceil(1.01 * rate_hz * dt);
  if (!(periods < 1e18)) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(periods) + slack;
}

/// The box and jump bounds of one stream, one entry per value (width() of them).
struct StreamBounds {
  std::vector<double> lo, hi;   ///< box, inclusive
  bool jump = false;            ///< apply the jump bound
  std::vector<double> rate;     ///< |dv/dt| bound of each value (units/s); +inf: none
  double jump_margin = 0.0;     ///< added to rate * |dt|
  std::vector<std::uint8_t> nondecreasing;  ///< 1: the value never decreases along t_exp (rule 5)
  /// Samples per second of t_exp (one a period: run.rate_hz); > 0: a seq may run ahead of the newest
  /// accepted one by at most ceil(1.01 rate_hz dt) + kSeqSlack over a t_exp advance dt. 0: no bound.
  double seq_rate_hz = 0.0;
  static constexpr std::uint64_t kSeqSlack = 2;
  /// Agreeing sequence refusals, and the t_exp they span (s), that re-anchor the sequence reference.
  static constexpr int kReanchorRun = 10;
  static constexpr double kReanchorSpanS = 0.1;

  /// `width` values, each unbounded (box [-inf, inf], rate 0 and no jump check until set, not monotone).
  explicit StreamBounds(std::size_t width = 0)
      : lo(width, -std::numeric_limits<double>::infinity()),
        hi(width, std::numeric_limits<double>::infinity()),
        rate(width, 0.0),
        nondecreasing(width, 0) {}
  std::size_t width() const { return lo.size(); }
};

class StreamCheck {
 public:
  /// Copies `b` (throws std::invalid_argument if its lo, hi, rate and nondecreasing differ in length).
  StreamCheck(const StreamBounds& b, WriterLock& lock)
      : b_(b), lock_(lock), ref_(b.width(), 0.0), mono_ref_(b.width(), 0.0), mrun_v_(b.width(), 0.0) {
    if (b.hi.size() != b.width() || b.rate.size() != b.width() || b.nondecreasing.size() != b.width())
      throw std::invalid_argument("StreamBounds: lo, hi, rate and nondecreasing must have one entry per value");
    monotone_ = std::any_of(b.nondecreasing.begin(), b.nondecreasing.end(), [](std::uint8_t m) { return m != 0; });
  }
  std::size_t width() const { return b_.width(); }

  /// kNone if the sample may be queued; else the reason, with `d` filled for the log.
  /// `v`: width() values.
  SampleFault check(std::uint64_t writer, std::uint64_t seq, double t_exp, const double* v, FaultDetail& d) {
    switch (lock_.accept(writer)) {
      case WriterLock::Result::kForeign:
        d.id = writer;
        d.ref_id = lock_.locked();
        return SampleFault::kForeignWriter;
      case WriterLock::Result::kNewLock:
        has_seq_ = false;
        run_ = 0;
        stream_ended();  // a new sender's energies count from 0
        break;
      case WriterLock::Result::kLocked: break;
    }
    const int n = static_cast<int>(b_.width());
    for (int i = 0; i < n; ++i) {
      const double x = v[static_cast<std::size_t>(i)];
      if (!(x >= b_.lo[static_cast<std::size_t>(i)] && x <= b_.hi[static_cast<std::size_t>(i)])) {
        d.index = i;
        d.value = x;
        d.lo = b_.lo[static_cast<std::size_t>(i)];
        d.hi = b_.hi[static_cast<std::size_t>(i)];
        return SampleFault::kOutOfRange;
      }
    }
    if (has_seq_) {
      d.id = seq;
      d.ref_id = seq_;
      if (seq == seq_) return SampleFault::kDuplicateSeq;
      SampleFault f = SampleFault::kNone;
      if (t_exp > seq_t_ && seq < seq_) f = SampleFault::kOldSeq;
      else if (b_.seq_rate_hz > 0.0 && t_exp > seq_t_ && seq > seq_ && !within_seq_advance(seq - seq_, t_exp - seq_t_)) {
        d.dt = t_exp - seq_t_;
        f = SampleFault::kSeqJump;
      }
      if (f == SampleFault::kNone) {
        if (t_exp > seq_t_) run_ = 0;  // a newer sample agrees with the reference (a late one says nothing)
      } else {
        if (!refused_run(seq, t_exp)) return f;
        has_seq_ = false;  // re-anchored: this sample is checked on as the first of a stream
        run_ = 0;
        ++reanchors_;
      }
    }
    if (b_.jump && has_ref_) {
      const double dt = std::abs(t_exp - ref_t_);
      for (int i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (b_.rate[k] == std::numeric_limits<double>::infinity()) continue;
        const double bound = b_.rate[k] * dt + b_.jump_margin;  // the rate bound over |dt|
        const double moved = std::abs(v[k] - ref_[k]);
        if (!(moved <= bound)) {
          d.index = i;
          d.value = moved;
          d.hi = bound;
          d.dt = dt;
          return SampleFault::kJump;
        }
      }
    }
    if (monotone_ && has_mono_) {
      if (!monotone_fault(t_exp, v, d)) {
        if (t_exp > mono_t_) mrun_ = 0;  // a newer sample agrees with the reference
      } else {
        if (!monotone_refused_run(t_exp, v)) return SampleFault::kNonMonotone;
        has_mono_ = false;  // re-anchored: this sample is checked on as the first of a stream
        mrun_ = 0;
        ++monotone_reanchors_;
      }
    }
    return SampleFault::kNone;
  }

  /// The sender's stream ended (its in-band end marker): the next sample starts the monotone
  /// reference afresh (a restarted sender's E^in counts from 0 behind the same channel writer).
  void stream_ended() {
    has_mono_ = false;
    mrun_ = 0;
  }

  /// Times the sequence reference was re-anchored (agreeing refusals: kReanchorRun, kReanchorSpanS).
  std::uint64_t reanchors() const { return reanchors_; }
  /// Times the monotone reference was re-anchored (rule 5: kReanchorRun agreeing refusals).
  std::uint64_t monotone_reanchors() const { return monotone_reanchors_; }

  /// The sample passed and was queued: it becomes the reference if it is the newest by t_exp.
  void accepted(std::uint64_t seq, double t_exp, const double* v) {
    if (!has_seq_ || t_exp > seq_t_) {
      seq_ = seq;
      seq_t_ = t_exp;
      has_seq_ = true;
    }
    if (!has_ref_ || t_exp > ref_t_) {
      std::copy(v, v + ref_.size(), ref_.begin());
      ref_t_ = t_exp;
      has_ref_ = true;
    }
    if (monotone_ && (!has_mono_ || t_exp > mono_t_)) {
      std::copy(v, v + mono_ref_.size(), mono_ref_.begin());
      mono_t_ = t_exp;
      has_mono_ = true;
    }
  }

 private:
  // v against `ref` taken at t_ref: a nondecreasing value lower when newer, or higher when older.
  // Returns the index of the first such value, or -1.
  int first_out_of_order(double t_exp, const double* v, double t_ref, const std::vector<double>& ref) const {
    if (t_exp == t_ref) return -1;  // neither newer nor older
    for (std::size_t k = 0; k < ref.size(); ++k)
      if (b_.nondecreasing[k] && (t_exp > t_ref ? v[k] < ref[k] : v[k] > ref[k])) return static_cast<int>(k);
    return -1;
  }
  // Rule 5 against the newest accepted sample; fills `d` when it refuses.
  bool monotone_fault(double t_exp, const double* v, FaultDetail& d) const {
    const int i = first_out_of_order(t_exp, v, mono_t_, mono_ref_);
    if (i < 0) return false;
    const auto k = static_cast<std::size_t>(i);
    d.index = i;
    d.value = v[k];
    (t_exp > mono_t_ ? d.lo : d.hi) = mono_ref_[k];  // newer: at least the reference; older: at most
    d.dt = t_exp - mono_t_;
    return true;
  }
  // A sample rule 5 refused: true once kReanchorRun agree with the first of the run (another t_exp,
  // in order with it on every nondecreasing value); one that disagrees starts a new run.
  bool monotone_refused_run(double t_exp, const double* v) {
    if (mrun_ > 0 && t_exp != mrun_t_ && first_out_of_order(t_exp, v, mrun_t_, mrun_v_) < 0) {
      ++mrun_;
    } else {
      mrun_ = 1;
      std::copy(v, v + mrun_v_.size(), mrun_v_.begin());
      mrun_t_ = t_exp;
    }
    return mrun_ >= StreamBounds::kReanchorRun;
  }

  bool within_seq_advance(std::uint64_t advance, double dt) const {
    return advance <= max_seq_advance(b_.seq_rate_hz, dt, StreamBounds::kSeqSlack);
  }
  // seq and t_exp of two samples of one stream agree: on the same side of each other, the seq
  // difference within the bound of the t_exp difference.
  bool agree(std::uint64_t seq_a, double t_a, std::uint64_t seq_b, double t_b) const {
    if (seq_a == seq_b || t_a == t_b || (seq_a > seq_b) != (t_a > t_b)) return false;
    return b_.seq_rate_hz <= 0.0 || within_seq_advance(seq_a > seq_b ? seq_a - seq_b : seq_b - seq_a, std::abs(t_a - t_b));
  }
  // A sample the sequence rules refused: true once kReanchorRun agreeing with the first of the run
  // span kReanchorSpanS of t_exp; one that disagrees starts a new run.
  bool refused_run(std::uint64_t seq, double t_exp) {
    if (run_ > 0 && agree(seq, t_exp, run_seq_, run_t_)) {
      ++run_;
      run_t_min_ = std::min(run_t_min_, t_exp);
      run_t_max_ = std::max(run_t_max_, t_exp);
    } else {
      run_ = 1;
      run_seq_ = seq;
      run_t_ = run_t_min_ = run_t_max_ = t_exp;
    }
    // (1 - 1e-9: t_exp = k / rate_hz misses a whole 0.1 s span by a few ulps)
    return run_ >= StreamBounds::kReanchorRun && run_t_max_ - run_t_min_ >= StreamBounds::kReanchorSpanS * (1.0 - 1e-9);
  }

  const StreamBounds b_;
  WriterLock& lock_;
  bool has_seq_ = false, has_ref_ = false;
  std::uint64_t seq_ = 0;
  double seq_t_ = 0.0, ref_t_ = 0.0;
  int run_ = 0;  // refused_run: refusals that agree with the run's first (run_seq_, run_t_)
  std::uint64_t run_seq_ = 0, reanchors_ = 0;
  double run_t_ = 0.0, run_t_min_ = 0.0, run_t_max_ = 0.0;
  std::vector<double> ref_;  // width() values, allocated at construction
  // Rule 5: the newest accepted sample's values (mono_ref_ at mono_t_) and the run of its refusals
  // (mrun_ of them, agreeing with the first, mrun_v_ at mrun_t_); allocated at construction.
  bool monotone_ = false, has_mono_ = false;
  double mono_t_ = 0.0;
  std::vector<double> mono_ref_;
  int mrun_ = 0;
  std::uint64_t monotone_reanchors_ = 0;
  double mrun_t_ = 0.0;
  std::vector<double> mrun_v_;
};

}  // namespace teleop::runtime
