// check_sample: each fault, and the tolerance for clock offsets between hosts.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "teleop/runtime/sample_check.hpp"

namespace teleop::runtime {
namespace {

constexpr std::int64_t kStart = 1'000'000'000'000LL;  // t_exp = 0
constexpr std::int64_t kSec = 1'000'000'000LL;

SampleLimits limits() {
  SampleLimits l;
  l.start_realtime_ns = kStart;
  l.future_tolerance_ns = 20'000'000;
  return l;
}

TEST(SampleCheck, AcceptsAnOrdinarySample) {
  const double q[2] = {0.1, -0.2};
  // Sent at t = 5 s, arrived 0.3 s later.
  EXPECT_EQ(check_sample(2, 2, q, kStart + 5 * kSec, 5.0, kStart + 5 * kSec + 300'000'000, limits()), SampleFault::kNone);
}

TEST(SampleCheck, RejectsWrongCountsAndNonFiniteValues) {
  const double q[3] = {0.1, std::numeric_limits<double>::quiet_NaN(), 0.0};
  const std::int64_t now = kStart + 6 * kSec;
  EXPECT_EQ(check_sample(3, 2, q, kStart + 5 * kSec, 5.0, now, limits()), SampleFault::kCount);
  EXPECT_EQ(check_sample(2, 2, q, kStart + 5 * kSec, 5.0, now, limits()), SampleFault::kNonFinite);
  const double inf[2] = {std::numeric_limits<double>::infinity(), 0.0};
  EXPECT_EQ(check_sample(2, 2, inf, kStart + 5 * kSec, 5.0, now, limits()), SampleFault::kNonFinite);
  const double ok[2] = {0.0, 0.0};
  EXPECT_EQ(check_sample(2, 2, ok, kStart + 5 * kSec, std::nan(""), now, limits()), SampleFault::kBadTime);
}

TEST(SampleCheck, FutureStampsBeyondTheTolerance) {
  const double q[2] = {0.0, 0.0};
  const std::int64_t now = kStart + 5 * kSec;
  EXPECT_EQ(check_sample(2, 2, q, now + 10'000'000, 5.0, now, limits()), SampleFault::kNone);  // 10 ms: clock offset
  EXPECT_EQ(check_sample(2, 2, q, now + 30'000'000, 5.0, now, limits()), SampleFault::kFutureStamp);
  EXPECT_EQ(check_sample(2, 2, q, now, 5.5, now, limits()), SampleFault::kFutureStamp);  // nominal time ahead
}

TEST(SampleCheck, BeforeTheStart) {
  const double q[2] = {0.0, 0.0};
  const std::int64_t before = kStart - kSec;
  EXPECT_EQ(check_sample(2, 2, q, before, 0.0, before, limits()), SampleFault::kFutureStamp);  // t_exp 0 is 1 s ahead
  EXPECT_EQ(check_sample(2, 2, q, kStart + kSec, -1.0, kStart + kSec, limits()), SampleFault::kBadTime);
  SampleLimits arm = limits();
  arm.allow_before_start = true;  // an arm driver's initial state, sent before the start
  EXPECT_EQ(check_sample(2, 2, q, before, 0.0, before, arm), SampleFault::kNone);
  EXPECT_EQ(check_sample(2, 2, q, before, 0.5, before, arm), SampleFault::kFutureStamp);
}

TEST(SampleCheck, FaultNames) {
  EXPECT_STREQ(to_string(SampleFault::kNone), "ok");
  EXPECT_STREQ(to_string(SampleFault::kCount), "wrong_count");
  EXPECT_STREQ(to_string(SampleFault::kFutureStamp), "future_stamp");
}

}  // namespace
}  // namespace teleop::runtime
