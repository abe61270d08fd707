// SamplePool (sim/sample_pool.hpp): the samples behind the simulator's delay lines.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>

#include "teleop/sim/sample_pool.hpp"
#include "teleop/system/link_sample.hpp"

namespace {
using teleop::BackwardSample;
using teleop::ForwardSample;
using teleop::SamplePool;

ForwardSample sample(double q1) {
  ForwardSample s(2);
  s.q << q1, -q1;
  return s;
}

TEST(SamplePool, HoldsEverySampleUntilReleasedAndReusesFreedSlots) {
  SamplePool<ForwardSample> pool(3, 2);
  const auto a = pool.put(sample(1.0)), b = pool.put(sample(2.0)), c = pool.put(sample(3.0));
  EXPECT_EQ(std::set<std::uint32_t>({a, b, c}).size(), 3u);  // distinct slots
  EXPECT_EQ(pool.in_use(), 3u);
  EXPECT_THROW(pool.put(sample(4.0)), std::length_error);  // capacity is a bound, not a hint
  pool.release(b);
  const auto d = pool.put(sample(5.0));
  EXPECT_EQ(d, b);  // the freed slot, nothing grown
  ForwardSample out;
  pool.get(a, out);
  EXPECT_EQ(out.q(0), 1.0);
  pool.get(c, out);
  EXPECT_EQ(out.q(1), -3.0);
  pool.get(d, out);
  EXPECT_EQ(out.q(0), 5.0);
  EXPECT_EQ(out.q.size(), 2);
}

// Packed and unpacked, every field of both directions comes back bit for bit (NaN, -0, n = 7).
TEST(SamplePool, UnpacksEveryFieldOfBothDirectionsBitForBit) {
  const int n = 7;
  ForwardSample f(n);
  BackwardSample b(n);
  double x = 0.5;
  for (teleop::JointVec* v : {&f.q, &f.qdot, &f.w, &f.energy, &b.q, &b.qdot, &b.w, &b.effort, &b.energy})
    for (int i = 0; i < n; ++i) (*v)(i) = (x += 1.25);
  f.energy(3) = std::numeric_limits<double>::quiet_NaN();
  b.effort(6) = -0.0;
  b.theta_ext << 4.5, 100.0, -0.2;
  SamplePool<ForwardSample> fp(2, n);
  SamplePool<BackwardSample> bp(2, n);
  ForwardSample f2;
  BackwardSample b2;
  fp.get(fp.put(f), f2);
  bp.get(bp.put(b), b2);
  auto same_bits = [](const teleop::JointVec& a, const teleop::JointVec& c) {
    return a.size() == c.size() && std::memcmp(a.data(), c.data(), sizeof(double) * a.size()) == 0;
  };
  EXPECT_TRUE(same_bits(f.q, f2.q) && same_bits(f.qdot, f2.qdot) && same_bits(f.w, f2.w) &&
              same_bits(f.energy, f2.energy));
  EXPECT_TRUE(same_bits(b.q, b2.q) && same_bits(b.qdot, b2.qdot) && same_bits(b.w, b2.w) &&
              same_bits(b.effort, b2.effort) && same_bits(b.energy, b2.energy));
  EXPECT_TRUE(std::signbit(b2.effort(6)));
  EXPECT_EQ(b2.theta_ext, b.theta_ext);
}

TEST(SamplePool, RefusesAZeroCapacityAndASampleOfOtherJoints) {
  EXPECT_THROW(SamplePool<ForwardSample>(0, 2), std::invalid_argument);
  EXPECT_THROW(SamplePool<ForwardSample>(4, 0), std::invalid_argument);
  SamplePool<ForwardSample> pool(4, 3);
  EXPECT_THROW(pool.put(sample(1.0)), std::invalid_argument);  // 2 joints into a 3-joint pool
  EXPECT_EQ(pool.in_use(), 0u);
}

}  // namespace
