// Pure parts of channel_shaper: slot pool, streamed CSV log, seeds, names.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "delay_log.hpp"
#include "release_thread.hpp"
#include "scratch_dir.hpp"
#include "direction_channel.hpp"
#include "teleop/util/seed.hpp"
#include "shaper.hpp"
#include "slot_pool.hpp"

using namespace teleop::shaper;
using teleop::derive_seed;
using teleop::SeedStream;
using teleop::delay_line_capacity;

TEST(SlotPool, HandsOutEachSlotOnceUntilReleased) {
  SlotPool p(100, 3);
  std::set<std::uint32_t> got;
  for (int i = 0; i < 100; ++i) {
    const auto s = p.acquire();
    ASSERT_NE(s, SlotPool::kNoSlot);
    EXPECT_TRUE(got.insert(s).second);
    p.values(s)[2] = s;  // rows do not overlap
  }
  EXPECT_EQ(p.acquire(), SlotPool::kNoSlot);
  EXPECT_EQ(p.in_use(), 100u);
  for (auto s : got) EXPECT_EQ(p.values(s)[2], s);
  p.release(42);
  EXPECT_EQ(p.acquire(), 42u);
  EXPECT_THROW(SlotPool(0, 2), std::invalid_argument);
  EXPECT_THROW(SlotPool(10, 0), std::invalid_argument);
}

TEST(InFlightCapacity, CoversRateTimesMaxDelay) {
  EXPECT_GE(delay_line_capacity(1000.0, 200.0), 200000u);
  EXPECT_GE(delay_line_capacity(1000.0, 0.0), 1u);
  EXPECT_THROW(delay_line_capacity(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(delay_line_capacity(1000.0, std::nan("")), std::invalid_argument);
}

TEST(DelayLog, StreamsOneLinePerRecordFromSeveralThreads) {
  const teleop::test::ScratchDir dir("delay_log");
  const std::string path = dir.file("delays.csv");
  constexpr int kPerThread = 3000;
  {
    // 2 x ~10 records/ms into a 4096-record ring: the writer thread (20 ms polls, woken early at
    // half full) must keep up; ~200 ms of margin for scheduling stalls.
    DelayLog log(path, 4096);
    auto produce = [&](Direction d) {
      for (int i = 0; i < kPerThread; ++i) {
        DelayRecord r{d, i % 10 != 0, static_cast<std::uint64_t>(i), 0.001 * i, 0.001 * i, 0.2 + 0.001 * i,
                      0.2001 + 0.001 * i, 0.2};
        log.add(r);
        if (i % 10 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    };
    std::thread a(produce, Direction::kForward), b(produce, Direction::kBackward);
    a.join();
    b.join();
    log.close();
    EXPECT_EQ(log.written() + log.dropped(), 2u * kPerThread);
    EXPECT_EQ(log.dropped(), 0u);
  }
  std::ifstream f(path);
  std::string line;
  ASSERT_TRUE(std::getline(f, line));
  EXPECT_EQ(line, "direction,seq,send_stamp,arrival,due,release,requested_delay,t_exp");
  int fwd = 0, bwd = 0, empty_release = 0;
  while (std::getline(f, line)) {
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), 7) << line;
    if (line.rfind("fwd,", 0) == 0) ++fwd;
    if (line.rfind("bwd,", 0) == 0) ++bwd;
    if (line.find(",,") != std::string::npos) ++empty_release;
  }
  EXPECT_EQ(fwd, kPerThread);
  EXPECT_EQ(bwd, kPerThread);
  EXPECT_EQ(empty_release, 2 * kPerThread / 10);
}

TEST(DelayLog, UnwritablePathThrows) {
  EXPECT_THROW(DelayLog("/nonexistent_dir_for_test/delays.csv"), std::runtime_error);
}

TEST(Seeds, StreamsDifferAndAreReproducible) {
  std::set<std::uint64_t> s;
  for (std::uint64_t seed : {0ull, 1ull, 2ull})
    for (auto st : {SeedStream::kForwardDelay, SeedStream::kForwardLoss, SeedStream::kBackwardDelay,
                    SeedStream::kBackwardLoss})
      s.insert(derive_seed(seed, st));
  EXPECT_EQ(s.size(), 12u);
  EXPECT_EQ(derive_seed(7, SeedStream::kForwardDelay), derive_seed(7, SeedStream::kForwardDelay));
}

TEST(TopicName, PrefixIsCheckedAgainstCycloneRules) {
  EXPECT_EQ(topic_name("teleop", "master_state"), "teleop/master_state");
  EXPECT_EQ(topic_name("lab/run_3", "env_estimate"), "lab/run_3/env_estimate");
  EXPECT_THROW(topic_name("tele-op", "master_state"), std::invalid_argument);
  EXPECT_THROW(topic_name("3d", "master_state"), std::invalid_argument);
}

// The release thread's contract (the channel's exactness): every held sample is released once, never
// before its due time, whether the thread sleeps to the due time or wakes early and spins (spin_ns).
// Due times are 300 random instants in 0.3 s after the start; the callback records release - due.
namespace {
struct FakeLine {
  std::mutex mu;
  std::vector<double> due;  // sorted, not yet released
  std::vector<double> early_by, late_by;
  std::optional<double> next() {
    std::lock_guard<std::mutex> lk(mu);
    if (due.empty()) return std::nullopt;
    return due.front();
  }
  std::size_t release(double now, std::int64_t start_ns) {
    std::lock_guard<std::mutex> lk(mu);
    const double t = exp_time(stamp_ns(), start_ns);  // the clock after `now`, as publish() reads it
    std::size_t n = 0;
    while (!due.empty() && due.front() <= now) {
      (t < due.front() ? early_by : late_by).push_back(std::abs(t - due.front()));
      due.erase(due.begin());
      ++n;
    }
    return n;
  }
};

void run_release_thread(std::int64_t spin_ns, FakeLine& line) {
  const std::int64_t start_ns = stamp_ns() + 20'000'000;  // 20 ms ahead
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> at(0.0, 0.3);
  for (int i = 0; i < 300; ++i) line.due.push_back(at(rng));
  std::sort(line.due.begin(), line.due.end());
  ReleaseThread rt(start_ns);
  rt.set_spin_ns(spin_ns);
  rt.add({[&] { return line.next(); }, [&](double now) { return line.release(now, start_ns); }});
  rt.start(0);
  for (int i = 0; i < 400 && line.next(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  rt.stop();
}
}  // namespace

TEST(ReleaseThread, ReleasesEverySampleOnceNeverEarlySleeping) {
  FakeLine line;
  run_release_thread(0, line);
  EXPECT_TRUE(line.due.empty());
  EXPECT_EQ(line.late_by.size(), 300u);
  EXPECT_TRUE(line.early_by.empty()) << "released " << line.early_by.size() << " samples early";
}

TEST(ReleaseThread, ReleasesEverySampleOnceNeverEarlySpinning) {
  FakeLine line;
  run_release_thread(200'000, line);  // wake 200 us early, spin to the due time
  EXPECT_TRUE(line.due.empty());
  EXPECT_EQ(line.late_by.size(), 300u);
  EXPECT_TRUE(line.early_by.empty()) << "released " << line.early_by.size() << " samples early";
}
