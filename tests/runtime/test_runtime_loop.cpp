// FixedRateLoop: absolute deadlines, the two missed-tick policies and their counters, stop;
// ExperimentClock and the stamp clock: one realtime-to-monotonic mapping per process.
// Only lower bounds on timing (a stall we cause ourselves), never tight upper bounds: the VM
// has host stalls of tens of ms, which can only add to the counts checked here.
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "teleop/runtime/experiment_clock.hpp"
#include "teleop/runtime/fixed_rate_loop.hpp"

namespace teleop::runtime {
namespace {

constexpr double kRate = 1000.0;
constexpr std::int64_t kPeriod = 1'000'000;

void stall_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

TEST(FixedRateLoop, DeadlinesAreAbsoluteAndNeverEarly) {
  const std::int64_t start = monotonic_ns() + 5 * kPeriod;
  FixedRateLoop loop(start, kRate, MissedTickPolicy::kRunBackToBack);
  LoopTick tk;
  for (std::uint64_t k = 0; k < 200; ++k) {
    ASSERT_TRUE(loop.wait_next(tk));
    EXPECT_EQ(tk.k, k);
    EXPECT_EQ(tk.deadline_ns, start + static_cast<std::int64_t>(k) * kPeriod);  // no drift with work time
    EXPECT_GE(tk.wake_ns, tk.deadline_ns);  // TIMER_ABSTIME never wakes early
    loop.end_tick();
  }
  EXPECT_EQ(loop.ticks(), 200u);
  EXPECT_EQ(loop.skipped(), 0u);
  EXPECT_EQ(loop.stats().lateness().count(), 200u);
  EXPECT_EQ(loop.stats().period().count(), 199u);
}

// A loop joining a running experiment (a node restarted with --join) starts at first_k on the
// experiment's own deadlines: the ticks before it are neither run, nor late, nor skipped.
TEST(FixedRateLoop, FirstTickOfAJoiningLoopKeepsTheCommonDeadlines) {
  const std::int64_t start = monotonic_ns() - 495 * kPeriod;  // tick 500 is due 5 ms from now
  FixedRateLoop loop(start, kRate, MissedTickPolicy::kRunBackToBack, nullptr, 500);
  LoopTick tk;
  for (std::uint64_t k = 500; k < 520; ++k) {
    ASSERT_TRUE(loop.wait_next(tk));
    EXPECT_EQ(tk.k, k);
    EXPECT_EQ(tk.deadline_ns, start + static_cast<std::int64_t>(k) * kPeriod);
    EXPECT_GE(tk.wake_ns, tk.deadline_ns);
    loop.end_tick();
  }
  EXPECT_EQ(loop.ticks(), 20u);
  EXPECT_EQ(loop.skipped(), 0u);
}

TEST(FixedRateLoop, BackToBackRunsEveryMissedTickAndCountsIt) {
  FixedRateLoop loop(monotonic_ns() + 2 * kPeriod, kRate, MissedTickPolicy::kRunBackToBack);
  LoopTick tk;
  std::uint64_t expected_k = 0;
  for (int i = 0; i < 60; ++i) {
    ASSERT_TRUE(loop.wait_next(tk));
    EXPECT_EQ(tk.k, expected_k++);  // no tick is skipped
    if (i == 5) stall_ms(30);  // by iteration: a host stall may already have skipped index 5    // work of tick 5 ends >= 29 periods after tick 6's deadline
    loop.end_tick();
  }
  EXPECT_EQ(loop.skipped(), 0u);
  EXPECT_GE(loop.overruns(), 1u);        // tick 5 at least (and the late ones behind it)
  EXPECT_GE(loop.late_wakeups(), 25u);   // ticks 6.. ran > 1 period after their deadline
  EXPECT_GE(loop.max_burst(), 25u);
  EXPECT_GE(loop.stats().stalls(), 1u);  // the 30 ms between wake-ups 5 and 6
  EXPECT_GE(loop.stats().period().max_us(), 29000.0);
  EXPECT_GE(loop.stats().work().max_us(), 29000.0);
}

TEST(FixedRateLoop, SkipPolicyDropsMissedTicksAndCountsThem) {
  FixedRateLoop loop(monotonic_ns() + 2 * kPeriod, kRate, MissedTickPolicy::kSkip);
  LoopTick tk;
  std::uint64_t last_k = 0;
  bool jumped = false;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(loop.wait_next(tk));
    if (i > 0) {
      EXPECT_GT(tk.k, last_k);
      if (tk.k > last_k + 1) jumped = true;
    }
    last_k = tk.k;
    if (i == 5) stall_ms(30);  // by iteration: a host stall may already have skipped index 5
    loop.end_tick();
  }
  EXPECT_TRUE(jumped);
  EXPECT_GE(loop.skipped(), 25u);
  EXPECT_EQ(loop.ticks(), 20u);
  EXPECT_EQ(last_k + 1, loop.ticks() + loop.skipped());  // every index either ran or was counted
}

TEST(FixedRateLoop, StopFlagEndsAFarSleep) {
  std::atomic<bool> stop{false};
  FixedRateLoop loop(monotonic_ns() + 10'000'000'000LL, kRate, MissedTickPolicy::kRunBackToBack, &stop);
  std::thread t([&] {
    stall_ms(100);
    stop.store(true);
  });
  const auto t0 = std::chrono::steady_clock::now();
  LoopTick tk;
  EXPECT_FALSE(loop.wait_next(tk));
  t.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));  // not the 10 s deadline
  EXPECT_EQ(loop.ticks(), 0u);
}

TEST(FixedRateLoop, RejectsBadRates) {
  EXPECT_THROW(FixedRateLoop(0, 0.0, MissedTickPolicy::kSkip), std::invalid_argument);
  EXPECT_THROW(FixedRateLoop(0, -5.0, MissedTickPolicy::kSkip), std::invalid_argument);
  EXPECT_THROW(FixedRateLoop(0, 1e9, MissedTickPolicy::kSkip), std::invalid_argument);
}

TEST(FixedRateLoop, NonIntegerPeriodsKeepExactNominalTimes) {
  FixedRateLoop loop(1000, 300.0, MissedTickPolicy::kRunBackToBack);
  EXPECT_EQ(loop.deadline_of(0), 1000);
  EXPECT_EQ(loop.deadline_of(300), 1000 + 1'000'000'000LL);  // k / rate exactly, no accumulated rounding
  EXPECT_EQ(loop.deadline_of(3000), 1000 + 10'000'000'000LL);
}

TEST(ExperimentClock, MapsTheCommonStartOntoTheMonotonicClock) {
  const std::int64_t start_rt = realtime_ns() + 1'000'000'000LL;
  const ExperimentClock clock(start_rt);
  EXPECT_DOUBLE_EQ(clock.t_of_realtime(start_rt), 0.0);
  EXPECT_NEAR(clock.now(), -1.0, 0.5);
  EXPECT_NEAR(clock.t_of_realtime(realtime_ns()), clock.now(), 0.05);  // both views agree
  EXPECT_EQ(clock.monotonic_of(0.0), clock.start_monotonic_ns());
  EXPECT_EQ(clock.monotonic_of(2.5), clock.start_monotonic_ns() + 2'500'000'000LL);
  EXPECT_EQ(clock.start_monotonic_ns() + clock.offset_ns(), start_rt);
}

// One realtime-to-monotonic mapping per process: every ExperimentClock, every stamp and every
// deadline derived from a stamp use the same offset, so two clocks built at different instants (or
// across a realtime step between them) agree to the nanosecond, and a stamp's experiment time is
// the loop's experiment time at that monotonic instant.
TEST(StampClock, OneMappingForEveryClockStampAndDeadline) {
  const std::int64_t start_rt = realtime_ns();
  const ExperimentClock a(start_rt);
  stall_ms(20);
  const ExperimentClock b(start_rt);
  EXPECT_EQ(a.offset_ns(), stamp_offset_ns());
  EXPECT_EQ(b.offset_ns(), stamp_offset_ns());
  EXPECT_EQ(a.start_monotonic_ns(), b.start_monotonic_ns());
  const std::int64_t m = monotonic_ns();
  EXPECT_EQ(a.t_of_realtime(m + stamp_offset_ns()), a.t_of_monotonic(m));  // exactly: the same instant
  EXPECT_EQ(monotonic_of_stamp(m + stamp_offset_ns()), m);
  // The mapping was measured when this test binary loaded: it matches CLOCK_REALTIME now to within
  // what a slewing or stepped host clock can have moved since (generous: this VM's clock has been
  // seen running 0.5 % fast while it was being corrected).
  EXPECT_NEAR(1e-9 * static_cast<double>(stamp_ns() - realtime_ns()), 0.0, 0.5);
}

// A source stamp from the wire may be any int64: its experiment time is finite, has the right sign
// and magnitude (against the exact difference in 128-bit integers), is antisymmetric, and is
// exactly 1e-9 * (a - b) for every difference int64 holds. A wrapped int64 subtraction (the old
// 1e-9 * (stamp - start)) gives INT64_MIN a positive time of +7.4e9 s.
TEST(StampClock, TimeOfAnyWireStampIsFiniteSignedAndExact) {
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  const std::int64_t start_rt = 1'797'000'000'000'000'000LL;  // a CLOCK_REALTIME start in 2026
  const ExperimentClock clock(start_rt);
  const auto exact = [](std::int64_t a, std::int64_t b) {
    __extension__ typedef __int128 I128;
    return 1e-9 * static_cast<double>(static_cast<I128>(a) - static_cast<I128>(b));
  };
  for (const std::int64_t stamp : {kMin, kMin + 1, std::int64_t{-1}, std::int64_t{0}, start_rt, kMax - 1, kMax}) {
    const double t = clock.t_of_realtime(stamp);
    ASSERT_TRUE(std::isfinite(t)) << stamp;
    EXPECT_NEAR(t, exact(stamp, start_rt), 1e-15 * std::abs(exact(stamp, start_rt)) + 1e-12) << stamp;
  }
  EXPECT_LT(clock.t_of_realtime(kMin), -1.0e10);  // -9.22e9 - 1.797e9 s
  EXPECT_GT(clock.t_of_realtime(kMax), 7.0e9);
  EXPECT_EQ(clock.t_of_realtime(start_rt), 0.0);
  std::mt19937_64 rng(7);
  for (int i = 0; i < 100000; ++i) {
    const auto a = static_cast<std::int64_t>(rng()), b = static_cast<std::int64_t>(rng());
    const double s = seconds_between(a, b);
    ASSERT_NEAR(s, exact(a, b), 1e-15 * std::abs(exact(a, b))) << a << " " << b;
    ASSERT_EQ(s, -seconds_between(b, a)) << a << " " << b;
    std::int64_t d = 0;
    if (!__builtin_sub_overflow(a, b, &d)) {
      ASSERT_EQ(s, 1e-9 * static_cast<double>(d)) << a << " " << b;
    }
  }
}

// The stamp clock never runs backwards (CLOCK_REALTIME may, when it is stepped).
TEST(StampClock, NeverRunsBackwards) {
  std::int64_t last = stamp_ns();
  for (int i = 0; i < 200000; ++i) {
    const std::int64_t s = stamp_ns();
    ASSERT_GE(s, last) << "read " << i;
    last = s;
  }
}

// --start-at-ns more than 24 h ahead is refused at once (the nodes, the shaper and fake_arm_driver
// waited for it: INT64_MAX was "start in 7425951504 s"); up to 24 h, and any past start, pass here.
TEST(StampClock, StartMoreThanADayAheadIsRefused) {
  const std::int64_t now = 1'700'000'000'000'000'000;
  const std::int64_t day = 86'400'000'000'000;
  EXPECT_NO_THROW(check_start_ahead(now, now));
  EXPECT_NO_THROW(check_start_ahead(now + day, now));
  EXPECT_NO_THROW(check_start_ahead(1, now));  // the past is each program's own rule (--join)
  EXPECT_THROW(check_start_ahead(now + day + 1'000'000'000, now), std::invalid_argument);
  try {
    check_start_ahead(std::numeric_limits<std::int64_t>::max(), now);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--start-at-ns lies 7523372036 s in the future, more than 24 h (86400 s)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(check_start_ahead(stamp_ns() + day / 2));  // against the stamp clock by default
}

}  // namespace
}  // namespace teleop::runtime
