// SpscRing (bounded, lock-free, FIFO across two threads) and Inbox (arrival-time gate, counters).
#include <array>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "teleop/runtime/inbox.hpp"
#include "teleop/runtime/spsc_ring.hpp"

namespace teleop::runtime {
namespace {

TEST(SpscRing, FifoAndBounded) {
  SpscRing<int> r(5);
  EXPECT_EQ(r.capacity(), 8u);  // rounded up to a power of two
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(r.try_push(i));
  EXPECT_FALSE(r.try_push(99));  // full: nothing overwritten
  EXPECT_EQ(r.size(), 8u);
  int v = -1;
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(r.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(r.try_pop(v));
  EXPECT_EQ(r.front(), nullptr);
  EXPECT_THROW(SpscRing<int>(0), std::invalid_argument);
}

TEST(SpscRing, TwoThreadsKeepOrderAndLoseNothing) {
  constexpr std::uint64_t kN = 300000;
  SpscRing<std::uint64_t> r(64);  // small: the producer often finds it full
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kN; ++i)
      while (!r.try_push(i)) std::this_thread::yield();
  });
  std::uint64_t expected = 0, bad = 0;
  while (expected < kN) {
    if (const std::uint64_t* v = r.front()) {
      if (*v != expected) ++bad;
      r.pop();
      ++expected;
    } else {
      std::this_thread::yield();
    }
  }
  producer.join();
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(r.size(), 0u);
}

/// An arrival of two values {q, -q}, held in `buf` (the listener's buffer).
Arrival arrival(double t_arrival, double t_exp, double q, std::array<double, 2>& buf) {
  buf = {q, -q};
  Arrival a;
  a.t_arrival = t_arrival;
  a.t_exp = t_exp;
  a.t_send = t_exp;
  a.width = 2;
  a.values = buf.data();
  return a;
}

TEST(Inbox, DrainsOnlyWhatArrivedByTheTickTime) {
  Inbox in(16, 2);
  std::array<double, 2> buf;
  in.accept(arrival(0.0005, 0.0, 1.0, buf));
  in.accept(arrival(0.0012, 0.001, 2.0, buf));  // the inbox copied the values: buf may be reused
  in.accept(arrival(0.0031, 0.002, 3.0, buf));
  std::vector<double> seen;
  auto f = [&](const Arrival& a) {
    ASSERT_EQ(a.width, 2u);
    EXPECT_EQ(a.values[1], -a.values[0]);
    seen.push_back(a.values[0]);
  };
  EXPECT_EQ(in.drain_until(0.001, f), 1u);  // tick at t = 1 ms: only the first had arrived
  EXPECT_EQ(in.drain_until(0.002, f), 1u);
  EXPECT_EQ(in.drain_until(0.003, f), 0u);  // arrived at 3.1 ms: waits for the next tick
  EXPECT_EQ(in.pending(), 1u);
  EXPECT_EQ(in.drain_until(0.004, f), 1u);
  EXPECT_EQ(seen, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(in.received(), 3u);
  EXPECT_EQ(in.consumed(), 3u);
}

TEST(Inbox, CountsOverflowAndInvalidByKind) {
  Inbox in(2, 2);
  std::array<double, 2> buf;
  for (int i = 0; i < 5; ++i) in.accept(arrival(0.0, 0.0, i, buf));
  EXPECT_EQ(in.received(), 2u);
  EXPECT_EQ(in.overflow(), 3u);
  in.reject(SampleFault::kCount);
  in.reject(SampleFault::kNonFinite);
  in.reject(SampleFault::kNonFinite);
  EXPECT_EQ(in.invalid(SampleFault::kNonFinite), 2u);
  EXPECT_EQ(in.invalid(SampleFault::kCount), 1u);
  EXPECT_EQ(in.invalid_total(), 3u);
  EXPECT_EQ(in.last_fault(), SampleFault::kNonFinite);
}

TEST(Inbox, SizedAtConstructionRefusesAnotherWidthAndKeepsEachSlotsValues) {
  // 7 values per sample (e.g. q_m of a 7-joint arm); the ring wraps several times.
  Inbox in(4, 7);
  EXPECT_EQ(in.width(), 7u);
  std::array<double, 7> buf{};
  Arrival a;
  a.width = 7;
  a.values = buf.data();
  std::vector<double> seen;
  for (int round = 0; round < 5; ++round) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 7; ++j) buf[static_cast<std::size_t>(j)] = 100.0 * round + 10.0 * i + j;
      ASSERT_TRUE(in.accept(a));
    }
    in.drain_until(1.0, [&](const Arrival& x) {
      ASSERT_EQ(x.width, 7u);
      seen.insert(seen.end(), x.values, x.values + 7);
    });
  }
  ASSERT_EQ(seen.size(), 5u * 3u * 7u);
  for (std::size_t k = 0; k < seen.size(); ++k) {
    const std::size_t round = k / 21, i = (k / 7) % 3, j = k % 7;
    EXPECT_EQ(seen[k], 100.0 * round + 10.0 * i + j) << k;
  }
  // Another width is refused as wrong_count, never truncated or padded into a slot.
  std::array<double, 6> six{};
  Arrival b;
  b.width = 6;
  b.values = six.data();
  EXPECT_FALSE(in.accept(b));
  EXPECT_EQ(in.invalid(SampleFault::kCount), 1u);
  EXPECT_EQ(in.pending(), 0u);
  EXPECT_THROW(Inbox(4, 0), std::invalid_argument);
}

}  // namespace
}  // namespace teleop::runtime
