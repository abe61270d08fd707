// The stateful wire checks of one stream (issue 6 §1): box bounds just inside/outside, the jump
// bound with late (older t_exp) samples, the sequence rules against the newest accepted sample,
// the monotone rule (tdpa's E^in), the writer lock, and SampleGate / DropLog: counts by reason, a
// burst logged in a few lines.
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <algorithm>

#include "teleop/runtime/experiment_clock.hpp"
#include "teleop/runtime/sample_gate.hpp"
#include "teleop/runtime/stream_check.hpp"
#include "teleop/runtime/writer_lock.hpp"

namespace teleop::runtime {
namespace {

using V = std::array<double, 2>;
constexpr std::uint64_t kW = 7, kOther = 9;  // two publication handles

StreamBounds bounds() {  // box [-1, 2] x [-3, 3], 3 rad/s + 0.05 rad, one sample a ms
  StreamBounds b(2);
  b.seq_rate_hz = 1000.0;
  b.lo = {-1.0, -3.0};
  b.hi = {2.0, 3.0};
  b.jump = true;
  b.rate = {3.0, 3.0};
  b.jump_margin = 0.05;
  return b;
}

StreamBounds box_only() {
  StreamBounds b = bounds();
  b.jump = false;
  return b;
}

/// The listener's buffer, and an Arrival of width 2 pointing at it (what the unpack hands SampleGate).
struct Held {
  V values{};
  Arrival operator()(std::uint64_t seq, double t, V v) {
    values = v;
    Arrival a;
    a.seq = seq;
    a.t_exp = t;
    a.width = 2;
    a.values = values.data();
    return a;
  }
};

/// check() and, when it passes, accepted(): what SampleGate does.
SampleFault offer(StreamCheck& c, std::uint64_t w, std::uint64_t seq, double t, V v) {
  FaultDetail d;
  const SampleFault f = c.check(w, seq, t, v.data(), d);
  if (f == SampleFault::kNone) c.accepted(seq, t, v.data());
  return f;
}

TEST(StreamCheck, BoxJustInsideAndOutside) {
  WriterLock lock;
  StreamCheck c(box_only(), lock);
  EXPECT_EQ(offer(c, kW, 1, 0.1, {-1.0, 3.0}), SampleFault::kNone);  // on the bounds: inside
  EXPECT_EQ(offer(c, kW, 2, 0.2, {2.0, -3.0}), SampleFault::kNone);
  EXPECT_EQ(offer(c, kW, 3, 0.3, {2.0 + 1e-9, 0.0}), SampleFault::kOutOfRange);
  EXPECT_EQ(offer(c, kW, 4, 0.4, {0.0, -3.0 - 1e-9}), SampleFault::kOutOfRange);
  EXPECT_EQ(offer(c, kW, 5, 0.5, {1e6, 0.0}), SampleFault::kOutOfRange);
  FaultDetail d;
  EXPECT_EQ(c.check(kW, 6, 0.6, V{0.0, 1e300}.data(), d), SampleFault::kOutOfRange);
  EXPECT_EQ(d.index, 1);
  EXPECT_EQ(d.value, 1e300);
  EXPECT_EQ(d.hi, 3.0);
}

TEST(StreamCheck, JumpBoundHoldsForLateSamplesToo) {
  WriterLock lock;
  StreamCheck c(bounds(), lock);
  EXPECT_EQ(offer(c, kW, 100, 1.0, {0.0, 0.0}), SampleFault::kNone);  // the first: no reference
  // 0.1 s later: 3 * 0.1 + 0.05 = 0.35 allowed.
  EXPECT_EQ(offer(c, kW, 200, 1.1, {0.34, 0.0}), SampleFault::kNone);
  EXPECT_EQ(offer(c, kW, 201, 1.101, {0.34 + 0.003 + 0.05 + 1e-6, 0.0}), SampleFault::kJump);
  // A late sample (t_exp 0.9, 0.2 s before the newest at 1.1): bound 3 * 0.2 + 0.05 = 0.65 from 0.34.
  EXPECT_EQ(offer(c, kW, 50, 0.9, {0.34 - 0.64, 0.0}), SampleFault::kNone);
  EXPECT_EQ(offer(c, kW, 49, 0.9, {0.34 - 0.66, 0.0}), SampleFault::kJump);
  // The late sample did not become the reference: the next one is measured from t = 1.1.
  EXPECT_EQ(offer(c, kW, 202, 1.11, {0.34 + 0.03 + 0.049, 0.0}), SampleFault::kNone);
  EXPECT_EQ(offer(c, kW, 203, 1.11 + 1e-3, {0.34 + 0.03 + 0.049 + 0.003 + 0.051, 0.0}), SampleFault::kJump);
}

TEST(StreamCheck, AnInfiniteRateMeansNoJumpBoundForThatValue) {
  // A sample of positions and velocities: the jump bound holds for value 0 only.
  StreamBounds b = bounds();
  b.rate[1] = std::numeric_limits<double>::infinity();
  WriterLock lock;
  StreamCheck c(b, lock);
  EXPECT_EQ(offer(c, kW, 1, 1.0, {0.0, -3.0}), SampleFault::kNone);
  EXPECT_EQ(offer(c, kW, 2, 1.001, {0.0, 3.0}), SampleFault::kNone);  // full box in 1 ms: no jump bound
  EXPECT_EQ(offer(c, kW, 3, 1.002, {0.5, 3.0}), SampleFault::kJump);  // value 0 still bounded
  EXPECT_EQ(offer(c, kW, 4, 1.002, {0.0, 3.5}), SampleFault::kOutOfRange);  // and the box still holds
}

TEST(StreamCheck, SequenceRulesAgainstTheNewestByStamp) {
  WriterLock lock;
  StreamCheck c(box_only(), lock);
  EXPECT_EQ(offer(c, kW, 10, 0.010, {0, 0}), SampleFault::kNone);
  EXPECT_EQ(offer(c, kW, 10, 0.011, {0, 0}), SampleFault::kDuplicateSeq);  // same seq, any stamp
  EXPECT_EQ(offer(c, kW, 10, 0.009, {0, 0}), SampleFault::kDuplicateSeq);
  EXPECT_EQ(offer(c, kW, 9, 0.020, {0, 0}), SampleFault::kOldSeq);  // newer stamp, lower seq: a replay
  // Out of order by design (per-sample delays): late samples pass, for the receiver to count stale.
  EXPECT_EQ(offer(c, kW, 14, 0.014, {0, 0}), SampleFault::kNone);
  EXPECT_EQ(offer(c, kW, 12, 0.012, {0, 0}), SampleFault::kNone);
  EXPECT_EQ(offer(c, kW, 11, 0.011, {0, 0}), SampleFault::kNone);
  EXPECT_EQ(offer(c, kW, 14, 0.015, {0, 0}), SampleFault::kDuplicateSeq);  // the newest is still 14
  EXPECT_EQ(offer(c, kW, 13, 0.016, {0, 0}), SampleFault::kOldSeq);
  EXPECT_EQ(offer(c, kW, 16, 0.016, {0, 0}), SampleFault::kNone);
}

// One sample a period (seq = k, t_exp = k / rate): a seq that ran ahead of its t_exp, taken as the
// newest, makes the later samples old_seq until enough of them re-anchor the reference (without
// the bound, shown first). With the bound it is refused as seq_jump, and the stream goes on; a gap
// of missing samples (seq and t_exp advance alike) is not a jump.
TEST(StreamCheck, ASeqAheadOfItsTimeIsRefusedAndTheStreamGoesOn) {
  constexpr std::uint64_t kHuge = std::numeric_limits<std::uint64_t>::max();
  {
    WriterLock lock;
    StreamBounds b = box_only();
    b.seq_rate_hz = 0.0;  // no bound: the failure the bound prevents
    StreamCheck c(b, lock);
    for (std::uint64_t k = 0; k < 100; ++k) ASSERT_EQ(offer(c, kW, k, k * 1e-3, {0, 0}), SampleFault::kNone);
    EXPECT_EQ(offer(c, kW, kHuge, 0.1, {0, 0}), SampleFault::kNone);
    for (std::uint64_t k = 101; k <= 200; ++k)  // 0.1 s of refusals: the first 100 ms
      ASSERT_EQ(offer(c, kW, k, k * 1e-3, {0, 0}), SampleFault::kOldSeq) << k;
    EXPECT_EQ(offer(c, kW, 201, 0.201, {0, 0}), SampleFault::kNone) << "re-anchored after 0.1 s";
    EXPECT_EQ(c.reanchors(), 1u);
  }
  WriterLock lock;
  StreamCheck c(box_only(), lock);
  for (std::uint64_t k = 0; k < 100; ++k) ASSERT_EQ(offer(c, kW, k, k * 1e-3, {0, 0}), SampleFault::kNone);
  FaultDetail d;
  EXPECT_EQ(c.check(kW, kHuge, 0.1, V{0, 0}.data(), d), SampleFault::kSeqJump);
  EXPECT_EQ(d.id, kHuge);
  EXPECT_EQ(d.ref_id, 99u);
  EXPECT_NEAR(d.dt, 0.001, 1e-12);
  EXPECT_EQ(offer(c, kW, 99 + 1000, 0.1, {0, 0}), SampleFault::kSeqJump);  // 1000 periods in one
  for (std::uint64_t k = 100; k < 200; ++k) ASSERT_EQ(offer(c, kW, k, k * 1e-3, {0, 0}), SampleFault::kNone) << k;
  // 50 periods of missing samples: seq and t_exp advance alike, 1 % and 2 of slack beyond.
  EXPECT_EQ(offer(c, kW, 249, 0.249, {0, 0}), SampleFault::kNone);
  EXPECT_EQ(offer(c, kW, 249 + 53, 0.299, {0, 0}), SampleFault::kNone);        // ceil(1.01 x 50) + 2
  EXPECT_EQ(offer(c, kW, 302 + 54, 0.299 + 0.05, {0, 0}), SampleFault::kSeqJump);
  // A t_exp far in the future (refused earlier by check_sample) cannot overflow the bound.
  EXPECT_EQ(offer(c, kW, kHuge - 1, 1e300, {0, 0}), SampleFault::kNone);
}

// The audit's case: the first sample after a new lock is not checked, so a seq far ahead (or far
// behind) of the stream became the reference and refused the rest for good while the node went on
// with that one sample. Refusals that agree among themselves over kReanchorSpanS re-anchor it, in
// any arrival order; a short burst of corrupt seqs (three, as e2e_slave_node_wire_checks sends)
// and refusals that do not agree (scrambled seqs) do not.
TEST(StreamCheck, AnOddFirstSampleCannotRefuseTheStreamForGood) {
  for (const bool shuffled : {false, true}) {
    for (const std::uint64_t odd : {std::uint64_t{1000000000000ULL}, std::uint64_t{0}}) {
      WriterLock lock;
      StreamCheck c(box_only(), lock);
      const std::uint64_t k0 = 5000;  // the stream's own seq = k, t_exp = k ms
      ASSERT_EQ(offer(c, kW, odd, k0 * 1e-3, {0, 0}), SampleFault::kNone);
      std::vector<std::uint64_t> ks;
      for (std::uint64_t k = k0 + 1; k <= k0 + 300; ++k) ks.push_back(k);
      if (shuffled)  // blocks of 8 reversed: arrivals out of order, as random delays give
        for (std::size_t i = 0; i + 8 <= ks.size(); i += 8) std::reverse(ks.begin() + i, ks.begin() + i + 8);
      std::size_t first_pass = ks.size();
      for (std::size_t i = 0; i < ks.size(); ++i)
        if (offer(c, kW, ks[i], ks[i] * 1e-3, {0, 0}) == SampleFault::kNone && first_pass == ks.size()) first_pass = i;
      EXPECT_EQ(c.reanchors(), 1u) << "odd " << odd << (shuffled ? ", shuffled" : "");
      // The first arrival at which the refusals so far span 0.1 s of t_exp (100 periods).
      std::size_t span_reached = 0;
      for (std::uint64_t lo = ks[0], hi = ks[0]; span_reached < ks.size(); ++span_reached) {
        lo = std::min(lo, ks[span_reached]);
        hi = std::max(hi, ks[span_reached]);
        if (hi - lo >= 100) break;
      }
      EXPECT_EQ(first_pass, span_reached) << "re-anchored before (or long after) 0.1 s of agreeing refusals";
    }
  }
  {  // three corrupt seqs 30 ms apart, agreeing among themselves: refused, and the stream goes on
    WriterLock lock;
    StreamCheck c(box_only(), lock);
    for (std::uint64_t k = 0; k < 100; ++k) ASSERT_EQ(offer(c, kW, k, k * 1e-3, {0, 0}), SampleFault::kNone);
    for (std::uint64_t i = 0; i < 3; ++i)
      ASSERT_EQ(offer(c, kW, 1000000000 + i, 0.1 + 0.03 * i, {0, 0}), SampleFault::kSeqJump) << i;
    EXPECT_EQ(offer(c, kW, 160, 0.16, {0, 0}), SampleFault::kNone);
    EXPECT_EQ(c.reanchors(), 0u);
  }
  // Refused samples that do not agree (seq below the reference and not in step with t_exp, or
  // above it by far more than their t_exp allows, 1000 apart each) never re-anchor.
  WriterLock lock;
  StreamCheck c(box_only(), lock);
  ASSERT_EQ(offer(c, kW, 1000, 1.0, {0, 0}), SampleFault::kNone);
  for (int i = 1; i <= 300; ++i) {
    const std::uint64_t seq = i % 2 ? 900 - (i % 97) : 500 + 9 * (i % 50);
    ASSERT_NE(offer(c, kW, seq, 1.0 + i * 1e-3, {0, 0}), SampleFault::kNone) << i;
  }
  for (int i = 1; i <= 300; ++i)
    ASSERT_EQ(offer(c, kW, 1000000 + 1000 * i, 1.4 + i * 1e-3, {0, 0}), SampleFault::kSeqJump) << i;
  EXPECT_EQ(c.reanchors(), 0u);
}

TEST(StreamCheck, SimulatedRandomDelaysGiveNoSequenceDrops) {
  // 1 kHz, seq = k, t_exp = k dt, each delayed uniformly in [0, 2] s (case1_sine): arrivals in
  // delay order are far out of order; none may be dropped as invalid.
  WriterLock lock;
  StreamCheck c(bounds(), lock);
  struct S { double arrival; std::uint64_t k; };
  std::vector<S> s;
  std::uint64_t x = 88172645463325252ULL;  // xorshift: deterministic
  for (std::uint64_t k = 0; k < 20000; ++k) {
    x ^= x << 13; x ^= x >> 7; x ^= x << 17;
    s.push_back({k * 1e-3 + 2.0 * static_cast<double>(x % 1000000) / 1e6, k});
  }
  std::sort(s.begin(), s.end(), [](const S& a, const S& b) { return a.arrival < b.arrival; });
  int invalid = 0, late = 0;
  double newest = -1.0;
  for (const S& e : s) {
    const double t = static_cast<double>(e.k) * 1e-3;
    const V q{0.01 * std::sin(0.1 * M_PI * t), 0.0};
    if (offer(c, kW, e.k, t, q) != SampleFault::kNone) ++invalid;
    if (t < newest) ++late;
    newest = std::max(newest, t);
  }
  EXPECT_EQ(invalid, 0);
  EXPECT_EQ(c.reanchors(), 0u);
  EXPECT_GT(late, 15000);  // most arrive after a newer one: the receiver's dropped_stale
}

TEST(StreamCheck, WriterLockRefusesOthersUntilReleased) {
  WriterLock lock;
  StreamCheck c(box_only(), lock);
  EXPECT_EQ(offer(c, kW, 5, 0.005, {0, 0}), SampleFault::kNone);
  EXPECT_EQ(lock.locked(), kW);
  FaultDetail d;
  EXPECT_EQ(c.check(kOther, 6, 0.006, V{0, 0}.data(), d), SampleFault::kForeignWriter);
  EXPECT_EQ(d.id, kOther);
  EXPECT_EQ(d.ref_id, kW);
  EXPECT_EQ(lock.foreign(), 1u);
  EXPECT_FALSE(lock.release_if(kOther));  // a lost writer that is not the locked one changes nothing
  EXPECT_TRUE(lock.release());
  // The next writer locks, and its sequence starts afresh (seq 1 after 5 is fine).
  EXPECT_EQ(offer(c, kOther, 1, 0.010, {0, 0}), SampleFault::kNone);
  EXPECT_EQ(lock.locked(), kOther);
  EXPECT_EQ(offer(c, kW, 7, 0.011, {0, 0}), SampleFault::kForeignWriter);
  EXPECT_EQ(lock.locks(), 2u);
  EXPECT_EQ(lock.releases(), 1u);
  EXPECT_TRUE(lock.release_if(kOther));
  EXPECT_FALSE(lock.release());  // nothing locked
}

TEST(StreamCheck, ANewLockKeepsTheJumpReference) {
  WriterLock lock;
  StreamCheck c(bounds(), lock);
  EXPECT_EQ(offer(c, kW, 1, 1.0, {0.0, 0.0}), SampleFault::kNone);
  lock.release();
  EXPECT_EQ(offer(c, kOther, 1, 1.001, {1.0, 0.0}), SampleFault::kJump);  // the same arm cannot teleport
  EXPECT_EQ(offer(c, kOther, 2, 1.002, {0.01, 0.0}), SampleFault::kNone);
}

// Value 1 never decreases along t_exp (tdpa's E^in, boxed at +-1000), value 0 is free: box only.
StreamBounds monotone() {
  StreamBounds b = box_only();
  b.lo[1] = -1000.0;
  b.hi[1] = 1000.0;
  b.nondecreasing = {0, 1};
  return b;
}

TEST(StreamCheck, ANondecreasingValueIsRefusedWhenItFallsAlongTExp) {
  WriterLock lock;
  StreamCheck c(monotone(), lock);
  EXPECT_EQ(offer(c, kW, 100, 0.100, {0.0, 1.0}), SampleFault::kNone);  // the first: no reference
  EXPECT_EQ(offer(c, kW, 101, 0.101, {-1.0, 1.0}), SampleFault::kNone);  // equal: it only never falls
  EXPECT_EQ(offer(c, kW, 102, 0.102, {2.0, 1.5}), SampleFault::kNone);
  FaultDetail d;
  EXPECT_EQ(c.check(kW, 103, 0.103, V{0.0, std::nextafter(1.5, 0.0)}.data(), d), SampleFault::kNonMonotone)
      << "newer and lower by one ulp: no margin";
  EXPECT_EQ(d.index, 1);
  EXPECT_EQ(d.lo, 1.5);
  EXPECT_NEAR(d.dt, 0.001, 1e-12);
  EXPECT_EQ(describe(SampleFault::kNonMonotone, d, nullptr).find("non_monotone: value[1] = 1.4999999999999998, below 1.5 "
                                                                 "in the newest accepted sample 0.001 s older"),
            0u)
      << describe(SampleFault::kNonMonotone, d, nullptr);
  d = FaultDetail{};
  EXPECT_EQ(c.check(kW, 90, 0.090, V{0.0, 1.75}.data(), d), SampleFault::kNonMonotone) << "older and higher";
  EXPECT_EQ(d.hi, 1.5);
  EXPECT_NEAR(d.dt, -0.012, 1e-12);
  EXPECT_NE(describe(SampleFault::kNonMonotone, d, nullptr).find("above 1.5 in the newest accepted sample 0.012 s newer"),
            std::string::npos)
      << describe(SampleFault::kNonMonotone, d, nullptr);
  EXPECT_EQ(offer(c, kW, 91, 0.091, {0.0, 1.0}), SampleFault::kNone) << "older and lower: a late sample";
  EXPECT_EQ(offer(c, kW, 102 + 1000, 0.103, {0.0, 0.0}), SampleFault::kSeqJump) << "the rules before it still come first";
  EXPECT_EQ(offer(c, kW, 104, 0.104, {0.0, 1.5}), SampleFault::kNone);
  // The late sample did not become the reference, nor did the refused ones: 1.5 at 0.104 is.
  EXPECT_EQ(offer(c, kW, 105, 0.105, {0.0, 1.4}), SampleFault::kNonMonotone);
  EXPECT_EQ(c.monotone_reanchors(), 0u);
  // Without the mark the same values pass.
  WriterLock lock2;
  StreamCheck free_check(box_only(), lock2);
  EXPECT_EQ(offer(free_check, kW, 1, 0.001, {0.0, 1.5}), SampleFault::kNone);
  EXPECT_EQ(offer(free_check, kW, 2, 0.002, {0.0, 1.0}), SampleFault::kNone);
}

// A restarted sender's energies start from 0: behind a new channel writer (the lock), or behind
// the same one after its stream's end marker (a node restarted behind the same channel_shaper).
TEST(StreamCheck, ANewLockOrTheStreamsEndStartsTheMonotoneReferenceAfresh) {
  WriterLock lock;
  StreamCheck c(monotone(), lock);
  EXPECT_EQ(offer(c, kW, 1000, 1.0, {0.0, 40.0}), SampleFault::kNone);
  EXPECT_EQ(offer(c, kW, 1001, 1.001, {0.0, 0.0}), SampleFault::kNonMonotone);
  lock.release();
  EXPECT_EQ(offer(c, kOther, 1002, 1.002, {0.0, 0.0}), SampleFault::kNone) << "a new lock, a new stream";
  EXPECT_EQ(offer(c, kOther, 1003, 1.003, {0.0, 2.0}), SampleFault::kNone);
  c.stream_ended();
  EXPECT_EQ(offer(c, kOther, 2000, 2.0, {0.0, 0.0}), SampleFault::kNone) << "after the end marker: the same writer, a new stream";
  EXPECT_EQ(offer(c, kOther, 2001, 2.001, {0.0, 0.5}), SampleFault::kNone);
  EXPECT_EQ(offer(c, kOther, 2002, 2.002, {0.0, 0.25}), SampleFault::kNonMonotone) << "and it is checked from there";
  EXPECT_EQ(c.monotone_reanchors(), 0u);
}

// A corrupt value within the box, accepted as the newest (or as a stream's first), must not refuse
// the stream for good: kReanchorRun refusals that agree with one another re-anchor the reference;
// fewer, or refusals that disagree (scrambled values), do not.
TEST(StreamCheck, AnOddMonotoneReferenceCannotRefuseTheStreamForGood) {
  WriterLock lock;
  StreamCheck c(monotone(), lock);
  for (std::uint64_t k = 0; k < 10; ++k) ASSERT_EQ(offer(c, kW, k, k * 1e-3, {0.0, 0.01 * k}), SampleFault::kNone);
  EXPECT_EQ(offer(c, kW, 10, 0.010, {0.0, 900.0}), SampleFault::kNone);  // corrupt, but higher and newer
  for (int i = 1; i < StreamBounds::kReanchorRun; ++i)
    ASSERT_EQ(offer(c, kW, 10 + i, (10 + i) * 1e-3, {0.0, 0.1 + 0.01 * i}), SampleFault::kNonMonotone) << i;
  EXPECT_EQ(offer(c, kW, 20, 0.020, {0.0, 0.2}), SampleFault::kNone) << "the tenth agreeing refusal re-anchors";
  EXPECT_EQ(c.monotone_reanchors(), 1u);
  EXPECT_EQ(offer(c, kW, 21, 0.021, {0.0, 0.21}), SampleFault::kNone) << "and the stream goes on from there";
  EXPECT_EQ(offer(c, kW, 22, 0.022, {0.0, 0.2}), SampleFault::kNonMonotone);
  // A newer sample that passes in between ends the run: nine refusals, one pass, nine more: none.
  WriterLock lock2;
  StreamCheck c2(monotone(), lock2);
  ASSERT_EQ(offer(c2, kW, 1, 0.001, {0.0, 5.0}), SampleFault::kNone);
  std::uint64_t k = 2;
  for (int round = 0; round < 2; ++round) {
    for (int i = 0; i + 1 < StreamBounds::kReanchorRun; ++i, ++k)
      ASSERT_EQ(offer(c2, kW, k, k * 1e-3, {0.0, 1.0}), SampleFault::kNonMonotone);
    ASSERT_EQ(offer(c2, kW, k, k * 1e-3, {0.0, 5.0}), SampleFault::kNone);
    ++k;
  }
  EXPECT_EQ(c2.monotone_reanchors(), 0u);
  // Refusals that disagree with one another (falling along t_exp among themselves) never re-anchor.
  for (int i = 0; i < 100; ++i, ++k)
    ASSERT_EQ(offer(c2, kW, k, k * 1e-3, {0.0, 4.0 - 0.01 * i}), SampleFault::kNonMonotone) << i;
  EXPECT_EQ(c2.monotone_reanchors(), 0u);
}

TEST(StreamCheck, SimulatedRandomDelaysOfAnAccumulatedEnergyGiveNoDrops) {
  // As SimulatedRandomDelaysGiveNoSequenceDrops, with value 1 a sum of nonnegative works (some
  // zero, some below an ulp of the sum): E^in in floating point, far out of order on arrival.
  WriterLock lock;
  StreamCheck c(monotone(), lock);
  struct S { double arrival; std::uint64_t k; double e; };
  std::vector<S> s;
  std::uint64_t x = 88172645463325252ULL;
  double e = 0.0;
  for (std::uint64_t k = 0; k < 20000; ++k) {
    x ^= x << 13; x ^= x >> 7; x ^= x << 17;
    const double w = (x % 3 == 0) ? 0.0 : (x % 3 == 1 ? 1e-20 : static_cast<double>(x % 1000) * 1e-7);
    e += w;
    s.push_back({k * 1e-3 + 2.0 * static_cast<double>((x >> 20) % 1000000) / 1e6, k, e});
  }
  std::sort(s.begin(), s.end(), [](const S& a, const S& b) { return a.arrival < b.arrival; });
  int invalid = 0;
  for (const S& a : s)
    if (offer(c, kW, a.k, static_cast<double>(a.k) * 1e-3, {0.0, a.e}) != SampleFault::kNone) ++invalid;
  EXPECT_EQ(invalid, 0);
  EXPECT_EQ(c.monotone_reanchors(), 0u);
}

TEST(SampleGate, TheStreamsEndStartsTheMonotoneReferenceAfresh) {
  const ExperimentClock clock(realtime_ns());
  Inbox inbox(64, 2);
  SampleGate gate(inbox, monotone(), clock, "s", nullptr, [](const std::string&) {});
  Held arrival;
  EXPECT_EQ(gate.receive(SampleFault::kNone, kW, arrival(1, 0.001, {0, 3.0})), SampleFault::kNone);
  EXPECT_EQ(gate.receive(SampleFault::kNone, kW, arrival(2, 0.002, {0, 1.0})), SampleFault::kNonMonotone);
  EXPECT_EQ(inbox.invalid(SampleFault::kNonMonotone), 1u);
  gate.end_of_stream();
  EXPECT_EQ(gate.receive(SampleFault::kNone, kW, arrival(3, 0.003, {0, 0.0})), SampleFault::kNone);
  EXPECT_EQ(invalid_by_kind(inbox.invalid_counts())["non_monotone"], 1u);
  EXPECT_EQ(gate.monotone_reanchors(), 0u);
}

TEST(SampleGate, CountsByReasonAndLogsABurstInAFewLines) {
  const ExperimentClock clock(realtime_ns());
  Inbox inbox(64, 2);
  std::mutex mu;
  std::vector<std::string> lines;
  {
    SampleGate gate(inbox, box_only(), clock, "test/stream", nullptr, [&](const std::string& l) {
      std::lock_guard<std::mutex> lk(mu);
      lines.push_back(l);
    });
    Held arrival;
    EXPECT_EQ(gate.receive(SampleFault::kNone, kW, arrival(1, 0.001, {0, 0})), SampleFault::kNone);
    for (int i = 0; i < 500; ++i)  // a burst: 500 drops of two kinds within a few ms
      gate.receive(SampleFault::kNone, i % 2 ? kOther : kW, arrival(2 + i, 0.002 + 1e-3 * i, {1e6, 0}));
    EXPECT_EQ(gate.receive(SampleFault::kNonFinite, kW, arrival(900, 0.9, {std::nan(""), 0})), SampleFault::kNonFinite);
    EXPECT_EQ(inbox.received(), 1u);
    EXPECT_EQ(inbox.invalid(SampleFault::kOutOfRange), 250u);
    EXPECT_EQ(inbox.invalid(SampleFault::kForeignWriter), 250u);
    EXPECT_EQ(inbox.invalid(SampleFault::kNonFinite), 1u);
    std::this_thread::sleep_for(std::chrono::milliseconds(1300));  // a quiet second: the burst has stopped
    EXPECT_EQ(gate.log_bursts(), 1u);
  }
  // The first line at once, with the reason and the value; the end after a quiet second, with the
  // totals (a summary line between them only if the wake-up came before the burst's last drop + 1 s).
  ASSERT_GE(lines.size(), 2u);
  ASSERT_LE(lines.size(), 3u) << lines[1];
  EXPECT_NE(lines[0].find("test/stream"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("out_of_range: value[0] = 1e+06 outside [-1, 2]"), std::string::npos) << lines[0];
  const std::string& end = lines.back();
  EXPECT_NE(end.find("drops stopped"), std::string::npos) << end;
  EXPECT_NE(end.find("501 in this burst since t="), std::string::npos) << end;
  EXPECT_NE(end.find("(non_finite 1, out_of_range 250, foreign_writer 250)"), std::string::npos) << end;
}

TEST(SampleGate, AContinuingBurstGivesOneLinePerSecond) {
  const ExperimentClock clock(realtime_ns());
  Inbox inbox(64, 2);
  std::mutex mu;
  std::vector<std::string> lines;
  {
    SampleGate gate(inbox, bounds(), clock, "s", nullptr, [&](const std::string& l) {
      std::lock_guard<std::mutex> lk(mu);
      lines.push_back(l);
    });
    const V v{5.0, 0.0};
    Arrival a;
    a.width = 2;
    a.values = v.data();
    for (int i = 0; i < 250; ++i) {  // 2.5 s of drops, one per 10 ms
      a.seq = static_cast<std::uint64_t>(i);
      a.t_exp = 1e-2 * i;
      gate.receive(SampleFault::kNone, kW, a);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }  // closed during the burst: summed up
  std::lock_guard<std::mutex> lk(mu);
  ASSERT_GE(lines.size(), 3u);
  ASSERT_LE(lines.size(), 5u);  // first, about two per-second lines, the end: not 250
  EXPECT_NE(lines.front().find("first dropped"), std::string::npos);
  EXPECT_NE(lines[1].find("dropped in the last 1.0 s (out_of_range"), std::string::npos) << lines[1];
  EXPECT_NE(lines.back().find("250 in this burst"), std::string::npos) << lines.back();
}

// The audit's case: the driver treats the stream's refusals (non-finite, wrong count) as the
// node's and applies its safe action; another writer's malformed commands must not count as them.
TEST(SampleGate, AnotherWritersMalformedSamplesAreForeignNotTheStreams) {
  const ExperimentClock clock(realtime_ns());
  Inbox inbox(8, 2);
  SampleGate gate(inbox, box_only(), clock, "s", nullptr, [](const std::string&) {});
  const double v[2] = {0.0, 0.0};
  Arrival a;
  a.width = 2;
  a.values = v;
  a.seq = 1;
  EXPECT_EQ(gate.receive(SampleFault::kNonFinite, kOther, a), SampleFault::kNonFinite) << "no writer locked yet";
  EXPECT_EQ(gate.writer_lock().locked(), WriterLock::kNone) << "a refused sample took the lock";
  EXPECT_EQ(gate.receive(SampleFault::kNone, kW, a), SampleFault::kNone);
  a.seq = 2;
  EXPECT_EQ(gate.receive(SampleFault::kNonFinite, kOther, a), SampleFault::kForeignWriter);
  EXPECT_EQ(gate.receive(SampleFault::kCount, kOther, a), SampleFault::kForeignWriter);
  a.width = 3;
  EXPECT_EQ(gate.receive(SampleFault::kNone, kOther, a), SampleFault::kForeignWriter);
  EXPECT_EQ(gate.receive(SampleFault::kNone, kW, a), SampleFault::kCount) << "the locked writer's own";
  a.width = 2;
  EXPECT_EQ(gate.receive(SampleFault::kNonFinite, kW, a), SampleFault::kNonFinite);
  EXPECT_EQ(inbox.invalid(SampleFault::kForeignWriter), 3u);
  EXPECT_EQ(gate.writer_lock().foreign(), 3u);
}

// The sample queued after refused ones carries Arrival::after_refusal (the slave fades its step):
// only that one, whatever refused them but another writer, and still the next one queued when the
// ring was full for the first.
TEST(SampleGate, TheFirstSampleQueuedAfterRefusedOnesIsMarked) {
  const ExperimentClock clock(realtime_ns());
  Inbox inbox(4, 2);
  SampleGate gate(inbox, bounds(), clock, "s", nullptr, [](const std::string&) {});
  Held arrival;
  std::vector<bool> marks;
  auto drain = [&] {
    inbox.drain_until(std::numeric_limits<double>::infinity(), [&](const Arrival& a) { marks.push_back(a.after_refusal); });
  };
  EXPECT_EQ(gate.receive(SampleFault::kNone, kW, arrival(1, 0.001, {0.0, 0.0})), SampleFault::kNone);
  EXPECT_EQ(gate.receive(SampleFault::kNone, kW, arrival(2, 0.002, {1.5, 0.0})), SampleFault::kJump);
  EXPECT_EQ(gate.receive(SampleFault::kNone, kW, arrival(3, 0.003, {0.001, 0.0})), SampleFault::kNone);
  EXPECT_EQ(gate.receive(SampleFault::kNone, kW, arrival(4, 0.004, {0.002, 0.0})), SampleFault::kNone);
  EXPECT_EQ(gate.receive(SampleFault::kNone, kOther, arrival(5, 0.005, {0.5, 0.5})), SampleFault::kForeignWriter);
  EXPECT_EQ(gate.receive(SampleFault::kNone, kW, arrival(5, 0.005, {0.003, 0.0})), SampleFault::kNone);
  drain();
  EXPECT_EQ(marks, (std::vector<bool>{false, true, false, false}));
  marks.clear();
  for (std::uint64_t s = 6; s < 10; ++s)  // fill the ring (4 slots)
    EXPECT_EQ(gate.receive(SampleFault::kNone, kW, arrival(s, 0.001 * static_cast<double>(s), {0.0, 0.0})), SampleFault::kNone);
  EXPECT_EQ(gate.receive(SampleFault::kNonFinite, kW, arrival(10, 0.010, {0.0, 0.0})), SampleFault::kNonFinite);
  EXPECT_EQ(gate.receive(SampleFault::kNone, kW, arrival(11, 0.011, {0.0, 0.0})), SampleFault::kNone);
  EXPECT_EQ(inbox.overflow(), 1u);  // not queued: the mark waits for the next one
  drain();
  EXPECT_EQ(gate.receive(SampleFault::kNone, kW, arrival(12, 0.012, {0.0, 0.0})), SampleFault::kNone);
  drain();
  EXPECT_EQ(marks, (std::vector<bool>{false, false, false, false, true}));
}

TEST(SampleGate, SizedByTheInboxRefusesAnotherWidthAsWrongCount) {
  const ExperimentClock clock(realtime_ns());
  Inbox inbox(8, 2);
  EXPECT_THROW(SampleGate(inbox, StreamBounds(3), clock, "s", nullptr, [](const std::string&) {}), std::invalid_argument);
  std::vector<std::string> lines;
  {
    SampleGate gate(inbox, box_only(), clock, "s", nullptr, [&](const std::string& l) { lines.push_back(l); });
    const double v[3] = {0.0, 0.0, 0.0};
    Arrival a;
    a.seq = 1;
    a.width = 3;  // a 3-value sample on a 2-value stream
    a.values = v;
    EXPECT_EQ(gate.receive(SampleFault::kNone, kW, a), SampleFault::kCount);
    a.width = 2;
    EXPECT_EQ(gate.receive(SampleFault::kNone, kW, a), SampleFault::kNone);
    FaultDetail d;  // the unpack's own verdict, with what arrived and what was expected
    d.id = 7;
    d.ref_id = 2;
    a.seq = 2;
    EXPECT_EQ(gate.receive(SampleFault::kCount, kW, a, d), SampleFault::kCount);
  }
  EXPECT_EQ(inbox.invalid(SampleFault::kCount), 2u);
  EXPECT_EQ(inbox.received(), 1u);
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines[0].find("wrong_count: 3 announced, 2 expected"), std::string::npos) << lines[0];
}

}  // namespace
}  // namespace teleop::runtime
