// DelayLine: release order by due time, order kept under a smooth process, loss statistics and
// independence of T from loss, bookkeeping identity, capacity overflow, no allocation in steady use.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "teleop/delay/delay_line.hpp"
#include "delay_config_util.hpp"
#include "teleop/delay/delay_process.hpp"
#include "unit_shared.hpp"

// ---- allocation counter for this test executable (counts only while g_count_allocs is set) ----
namespace {
std::atomic<bool> g_count_allocs{false};
std::atomic<long> g_allocs{0};

// Out-of-line malloc/free so the compiler does not pair a new-expression with free() and warn.
__attribute__((noinline)) void* raw_alloc(std::size_t n) { return std::malloc(n ? n : 1); }
__attribute__((noinline)) void raw_free(void* p) { std::free(p); }
}  // namespace

void* operator new(std::size_t n) {
  if (g_count_allocs.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
  if (void* p = raw_alloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
void operator delete(void* p) noexcept { raw_free(p); }
void operator delete[](void* p) noexcept { raw_free(p); }
void operator delete(void* p, std::size_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::size_t) noexcept { raw_free(p); }

namespace teleop {
namespace {

using Kind = DelayProcessConfig::Kind;
using teleop::test::kDt;

struct Sample {
  double q[2] = {0.0, 0.0};
};
using Line = DelayLine<Sample>;

DelayProcessConfig cfg_of(Kind kind, double lo, double hi) {
  DelayProcessConfig c = test::delay_config(kind, lo, hi, 0.5);
  if (kind == Kind::kTrace) {
    c.trace_t = {0.0, 5.0, 10.0, 20.0};
    c.trace_delay = {lo, hi, lo, hi};
  }
  return c;
}

std::size_t capacity_for(double max_delay) { return static_cast<std::size_t>(max_delay / kDt) + 64; }

Line make_line(const DelayProcessConfig& c, std::uint64_t seed, double loss = 0.0,
               std::size_t capacity = 0) {
  auto p = make_delay_process(c, seed);
  const std::size_t cap = capacity ? capacity : capacity_for(p->max_delay());
  return Line(std::move(p), loss, seed + 1000, cap);
}

double t_of(std::size_t i) { return static_cast<double>(i) * kDt; }

TEST(delay_line, ReleasesInDueOrderAndNeverBeforeDue) {
  Line line = make_line(cfg_of(Kind::kUniform, 0.0, 0.5), 3);
  double last_due = -1.0;
  std::size_t released = 0, reordered = 0;
  std::uint64_t last_seq = 0;
  for (std::size_t i = 0; i < 20'000; ++i) {
    const double t = t_of(i);
    ASSERT_EQ(line.push(t, t, i, Sample{}), Line::PushResult::kQueued);
    line.release_due(t, [&](const Line::Entry& e) {
      EXPECT_LE(e.due, t) << "released before due";
      EXPECT_GE(e.due, last_due) << "release order not by due time";
      EXPECT_DOUBLE_EQ(e.due, e.t_send + e.requested);
      if (released > 0 && e.seq < last_seq) ++reordered;
      last_due = e.due;
      last_seq = e.seq;
      ++released;
    });
    if (auto nd = line.next_due()) {
      ASSERT_GT(*nd, t) << "something due was left in the line";
    }
  }
  EXPECT_GT(released, 15'000u);
  EXPECT_GT(reordered, 0u) << "independent delays should reorder samples (test sanity)";
}

TEST(delay_line, EqualDueTimesReleaseInPushOrderAndArrivalClampsDue) {
  Line line = make_line(cfg_of(Kind::kConstant, 0.0, 0.2), 1);
  for (std::uint64_t s = 0; s < 3; ++s) line.push(1.0, 1.0, s, Sample{});
  line.push(1.0, 1.5, 3, Sample{});  // arrived after t_send + T: due is the arrival time
  std::vector<std::uint64_t> order;
  std::vector<double> due;
  line.release_due(1.2, [&](const Line::Entry& e) { order.push_back(e.seq); due.push_back(e.due); });
  EXPECT_EQ(order, (std::vector<std::uint64_t>{0, 1, 2}));
  EXPECT_EQ(line.in_flight(), 1u);
  line.release_due(1.49, [&](const Line::Entry&) { ADD_FAILURE() << "released before arrival"; });
  line.release_due(1.5, [&](const Line::Entry& e) {
    EXPECT_EQ(e.seq, 3u);
    EXPECT_EQ(e.due, 1.5);
    EXPECT_DOUBLE_EQ(e.requested, 0.2);
  });
  EXPECT_EQ(line.in_flight(), 0u);
}

// Against a reference queue (every held entry, the earliest (due, push order) first): a piecewise
// process and arrival clamps make many equal dues, releases between pushes reuse slab slots, and
// every released entry carries its own fields. Also across a drained line (the order restarts).
TEST(delay_line, ReleaseSequenceIsTheReferenceOrderWithTiesAndReusedSlots) {
  Line line = make_line(cfg_of(Kind::kPiecewise, 0.0, 0.05), 5, 0.2);
  struct Ref {
    double due;
    std::uint64_t push;
    std::uint64_t seq;
    double t_send, t_arrival, requested;
  };
  std::vector<Ref> ref;
  std::uint64_t pushes = 0;
  std::size_t released = 0;
  for (std::size_t i = 0; i < 6000; ++i) {
    const double t = t_of(i / 3);  // three pushes per stamp: ties of t_send and of due
    const double arrival = (i % 7 == 0) ? t + 0.03 : t;  // some arrive late: due clamped, more ties
    double requested = 0.0;
    const Sample smp{{static_cast<double>(i), -static_cast<double>(i)}};
    if (line.push(t, arrival, i, smp, &requested) == Line::PushResult::kQueued)
      ref.push_back({std::max(t + requested, arrival), pushes++, i, t, arrival, requested});
    if (i % 5 == 0 || i == 2999) {  // i == 2999: drain the line (the order restarts from 0)
      const double now = i == 2999 ? 1e9 : t;
      std::stable_sort(ref.begin(), ref.end(), [](const Ref& a, const Ref& b) {
        return a.due < b.due || (a.due == b.due && a.push < b.push);
      });
      std::size_t k = 0;
      line.release_due(now, [&](const Line::Entry& e) {
        ASSERT_LT(k, ref.size());
        const Ref& r = ref[k++];
        EXPECT_EQ(e.seq, r.seq);
        EXPECT_EQ(e.due, r.due);
        EXPECT_EQ(e.t_send, r.t_send);
        EXPECT_EQ(e.t_arrival, r.t_arrival);
        EXPECT_EQ(e.requested, r.requested);
        EXPECT_EQ(e.payload.q[0], static_cast<double>(r.seq));
        EXPECT_LE(e.due, now);
      });
      for (std::size_t j = 0; j < k; ++j) EXPECT_LE(ref[j].due, now);
      if (k < ref.size()) {
        EXPECT_GT(ref[k].due, now);  // nothing due was kept
      }
      released += k;
      ref.erase(ref.begin(), ref.begin() + static_cast<std::ptrdiff_t>(k));
      EXPECT_EQ(line.in_flight(), ref.size());
    }
  }
  EXPECT_GT(released, 3000u);
  EXPECT_EQ(line.released(), released);
}

// A held sample costs a 16-byte heap key and a slot without its due: no more than a heap of whole
// entries with their push order did (the shaper's stated bytes per held sample).
TEST(delay_line, BytesPerHeldSampleAreAKeyAndASlot) {
  using Indexed = DelayLine<std::uint32_t>;
  EXPECT_LE(Indexed::bytes_per_held(), sizeof(Indexed::Entry) + sizeof(std::uint64_t));
  EXPECT_EQ(Indexed::bytes_per_held(), 56u);
}

// The end marker leaves after every sample held when it was pushed (reordering delays, 30 % loss
// that must not touch it, a full line), at the latest due among them, and does not shift the
// delay draws of the samples pushed after it.
TEST(delay_line, MarkerLeavesAfterEverySampleHeldAndIsNeverLost) {
  Line line = make_line(cfg_of(Kind::kUniform, 0.0, 0.5), 5, 0.3, 300);
  Line twin = make_line(cfg_of(Kind::kUniform, 0.0, 0.5), 5, 0.3, 300);  // the same without a marker
  double latest_due = 0.0;
  std::size_t i = 0;
  for (; i < 500; ++i) {  // 350 kept of 500: more than the capacity, so some overflow; the marker is pushed anyway
    double req = 0.0;
    if (line.push(t_of(i), t_of(i), i, Sample{}, &req) == Line::PushResult::kQueued)
      latest_due = std::max(latest_due, t_of(i) + req);
    (void)twin.push(t_of(i), t_of(i), i, Sample{});
  }
  ASSERT_GT(line.overflow(), 0u);
  const std::size_t held = line.in_flight();
  const double t_end = t_of(i);
  const double due = line.push_marker(t_end, t_end, 999'999, Sample{});
  EXPECT_EQ(due, std::max(latest_due, t_end));
  EXPECT_EQ(line.in_flight(), held + 1);
  for (std::size_t j = 0; j < 50; ++j) {  // a new stream after the end: same delays as without the marker
    double a = 0.0, b = 0.0;
    (void)line.push(t_of(i + j), t_of(i + j), i + j, Sample{}, &a);
    (void)twin.push(t_of(i + j), t_of(i + j), i + j, Sample{}, &b);
    EXPECT_EQ(a, b);
  }
  std::size_t before = 0;
  bool seen = false;
  line.release_due(1e9, [&](const Line::Entry& e) {
    if (e.seq == 999'999) seen = true;
    else if (!seen && e.seq < 500) ++before;
  });
  EXPECT_TRUE(seen);
  EXPECT_EQ(before, held);
}

// An empty line releases the marker at once.
TEST(delay_line, MarkerOnAnEmptyLineIsDueNow) {
  Line line = make_line(cfg_of(Kind::kConstant, 0.0, 1.0), 2);
  EXPECT_EQ(line.push_marker(3.0, 3.25, 7, Sample{}), 3.25);
  std::size_t n = line.release_due(3.25, [](const Line::Entry& e) { EXPECT_EQ(e.seq, 7u); });
  EXPECT_EQ(n, 1u);
}

TEST(delay_line, SmoothProcessKeepsSendOrder) {
  Line line = make_line(cfg_of(Kind::kSmooth, 0.0, 2.0), 8);
  std::vector<std::uint64_t> seqs;
  seqs.reserve(200'000);
  const std::size_t n = 200'000;
  for (std::size_t i = 0; i < n; ++i) {
    line.push(t_of(i), t_of(i), i, Sample{});
    line.release_due(t_of(i), [&](const Line::Entry& e) { seqs.push_back(e.seq); });
  }
  line.release_due(1e9, [&](const Line::Entry& e) { seqs.push_back(e.seq); });
  ASSERT_EQ(seqs.size(), n);
  for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(seqs[k], k) << "order broken at release " << k;
}

TEST(delay_line, LossFractionIsBinomialAndDoesNotChangeTheDelaySequence) {
  const double p = 0.2;
  const std::size_t n = 200'000;
  const auto cfg = cfg_of(Kind::kUniform, 0.0, 0.3);
  Line lossy = make_line(cfg, 21, p), clean = make_line(cfg, 21, 0.0);
  std::vector<double> T_lossy(n), T_clean(n);
  std::vector<char> queued(n, 0), released(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = lossy.push(t_of(i), t_of(i), i, Sample{}, &T_lossy[i]);
    ASSERT_NE(r, Line::PushResult::kOverflow);
    queued[i] = r == Line::PushResult::kQueued;
    clean.push(t_of(i), t_of(i), i, Sample{}, &T_clean[i]);
    lossy.release_due(t_of(i), [&](const Line::Entry& e) { released[e.seq] = 1; });
    clean.release_due(t_of(i), [](const Line::Entry&) {});
  }
  lossy.release_due(1e9, [&](const Line::Entry& e) { released[e.seq] = 1; });
  EXPECT_EQ(T_lossy, T_clean) << "loss must not consume the delay process's draws";
  EXPECT_NEAR(static_cast<double>(lossy.lost()), n * p, 5.0 * std::sqrt(n * p * (1.0 - p)));
  EXPECT_EQ(clean.lost(), 0u);
  EXPECT_EQ(queued, released) << "exactly the queued samples come out, lost ones never";
}

TEST(delay_line, CountsAddUpAtEveryStepIncludingOverflow) {
  // Capacity 100 against ~250 samples in flight: overflow happens regularly.
  Line line = make_line(cfg_of(Kind::kUniform, 0.0, 0.5), 4, 0.1, 100);
  std::uint64_t n_overflow = 0, n_lost = 0, n_released = 0;
  for (std::size_t i = 0; i < 50'000; ++i) {
    const std::size_t before = line.in_flight();
    const auto r = line.push(t_of(i), t_of(i), i, Sample{});
    if (r == Line::PushResult::kOverflow) {
      ++n_overflow;
      ASSERT_EQ(line.in_flight(), before) << "an overflowed sample must not be queued";
    }
    n_lost += r == Line::PushResult::kLost;
    n_released += line.release_due(t_of(i), [](const Line::Entry&) {});
    ASSERT_LE(line.in_flight(), line.capacity());
    ASSERT_EQ(line.pushed(), line.released() + line.lost() + line.in_flight() + line.overflow());
  }
  EXPECT_GT(n_overflow, 0u);
  EXPECT_EQ(line.overflow(), n_overflow);
  EXPECT_EQ(line.lost(), n_lost);
  EXPECT_EQ(line.released(), n_released);
}

TEST(delay_line, OverflowIsReportedWhenCapacityIsExceeded) {
  Line line = make_line(cfg_of(Kind::kConstant, 0.0, 1.0), 1, 0.0, 3);
  std::vector<Line::PushResult> r;
  for (std::uint64_t s = 0; s < 5; ++s) r.push_back(line.push(0.001 * s, 0.001 * s, s, Sample{}));
  EXPECT_EQ(r, (std::vector<Line::PushResult>{Line::PushResult::kQueued, Line::PushResult::kQueued,
                                                Line::PushResult::kQueued, Line::PushResult::kOverflow,
                                                Line::PushResult::kOverflow}));
  EXPECT_EQ(line.in_flight(), 3u);
  EXPECT_EQ(line.overflow(), 2u);
  line.release_due(2.0, [](const Line::Entry&) {});
  EXPECT_EQ(line.push(2.0, 2.0, 5, Sample{}), Line::PushResult::kQueued) << "room again after release";
}

TEST(delay_line, AllocationCounterSeesAllocations) {  // sanity: the counter can fail the next test
  g_allocs = 0;
  g_count_allocs = true;
  void* p = ::operator new(64);
  g_count_allocs = false;
  ::operator delete(p);
  EXPECT_EQ(g_allocs.load(), 1);
}

TEST(delay_line, NoAllocationAfterConstructionForAnyProcess) {
  for (Kind kind : {Kind::kConstant, Kind::kUniform, Kind::kPiecewise, Kind::kSmooth, Kind::kTrace}) {
    SCOPED_TRACE(to_string(kind));
    Line line = make_line(cfg_of(kind, 0.1, 2.0), 6, 0.05);
    std::uint64_t overflowed = 0;
    std::size_t released = 0;
    g_allocs = 0;
    g_count_allocs = true;
    for (std::size_t i = 0; i < 30'000; ++i) {
      Sample s;
      s.q[0] = static_cast<double>(i);
      overflowed += line.push(t_of(i), t_of(i), i, s) == Line::PushResult::kOverflow;
      released += line.release_due(t_of(i), [](const Line::Entry&) {});
      (void)line.next_due();
    }
    g_count_allocs = false;
    EXPECT_EQ(g_allocs.load(), 0) << "push/release allocated";
    EXPECT_EQ(overflowed, 0u);
    EXPECT_GT(released, 20'000u);
  }
}

TEST(delay_line, ConstructorRejectsBadArguments) {
  auto proc = [] { return make_delay_process(cfg_of(Kind::kConstant, 0.0, 0.1), 0); };
  EXPECT_THROW(Line(nullptr, 0.0, 0, 10), std::invalid_argument);
  EXPECT_THROW(Line(proc(), 1.0, 0, 10), std::invalid_argument);
  EXPECT_THROW(Line(proc(), -0.1, 0, 10), std::invalid_argument);
  EXPECT_THROW(Line(proc(), 0.0, 0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace teleop
