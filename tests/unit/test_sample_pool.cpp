// SamplePool (sim/sample_pool.hpp): the samples behind the simulator's delay lines.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "teleop/sim/sample_pool.hpp"
#include "teleop/system/link_sample.hpp"

namespace {
using teleop::ForwardSample;
using teleop::SamplePool;

ForwardSample sample(double q1) {
  ForwardSample s(2);
  s.q << q1, -q1;
  return s;
}

TEST(SamplePool, HoldsEverySampleUntilReleasedAndReusesFreedSlots) {
  SamplePool<ForwardSample> pool(3);
  const auto a = pool.put(sample(1.0)), b = pool.put(sample(2.0)), c = pool.put(sample(3.0));
  EXPECT_EQ(std::set<std::uint32_t>({a, b, c}).size(), 3u);  // distinct slots
  EXPECT_EQ(pool.in_use(), 3u);
  EXPECT_THROW(pool.put(sample(4.0)), std::length_error);  // capacity is a bound, not a hint
  pool.release(b);
  const auto d = pool.put(sample(5.0));
  EXPECT_EQ(d, b);  // the freed slot, nothing grown
  EXPECT_EQ(pool.at(a).q(0), 1.0);
  EXPECT_EQ(pool.at(c).q(1), -3.0);
  EXPECT_EQ(pool.at(d).q(0), 5.0);
  EXPECT_EQ(pool.at(d).q.size(), 2);
}

TEST(SamplePool, RefusesAZeroCapacity) { EXPECT_THROW(SamplePool<ForwardSample>(0), std::invalid_argument); }

}  // namespace
