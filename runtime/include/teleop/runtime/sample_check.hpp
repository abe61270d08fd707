#pragma once
// Validation of a sample that arrived over the network, before it may reach the controller:
// the right number of values, all finite, and stamps that are not in the future (beyond a
// tolerance for clock offsets between hosts) nor before the experiment start.
#include <cstdint>

namespace teleop::runtime {

enum class SampleFault : std::uint8_t { kNone, kCount, kNonFinite, kFutureStamp, kBadTime };
constexpr int kSampleFaultKinds = 5;
/// "ok", "wrong_count", "non_finite", "future_stamp", "bad_time".
const char* to_string(SampleFault f);

struct SampleLimits {
  std::int64_t start_realtime_ns = 0;           ///< CLOCK_REALTIME ns of t_exp = 0
  std::int64_t future_tolerance_ns = 20'000'000;  ///< allowed clock offset between hosts
  bool allow_before_start = false;  ///< accept stamps before t_exp = 0 (an arm's initial state)
};

/// `count` values announced (e.g. n_joints), `expected` required; `values` holds at least
/// `expected` entries. stamp_ns: the sender's CLOCK_REALTIME source stamp; t_exp: its nominal
/// experiment time; arrival_realtime_ns: now at the receiver.
SampleFault check_sample(std::uint32_t count, std::uint32_t expected, const double* values, std::int64_t stamp_ns,
                         double t_exp, std::int64_t arrival_realtime_ns, const SampleLimits& limits);

}  // namespace teleop::runtime
