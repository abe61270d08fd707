#include "teleop/runtime/sample_check.hpp"

#include <cmath>

namespace teleop::runtime {

const char* to_string(SampleFault f) {
  switch (f) {
    case SampleFault::kNone: return "ok";
    case SampleFault::kCount: return "wrong_count";
    case SampleFault::kNonFinite: return "non_finite";
    case SampleFault::kFutureStamp: return "future_stamp";
    case SampleFault::kBadTime: return "bad_time";
  }
  return "unknown";
}

SampleFault check_sample(std::uint32_t count, std::uint32_t expected, const double* values, std::int64_t stamp_ns,
                         double t_exp, std::int64_t arrival_realtime_ns, const SampleLimits& limits) {
  if (count != expected) return SampleFault::kCount;
  for (std::uint32_t i = 0; i < expected; ++i)
    if (!std::isfinite(values[i])) return SampleFault::kNonFinite;
  if (!std::isfinite(t_exp)) return SampleFault::kBadTime;
  const double tol_s = 1e-9 * static_cast<double>(limits.future_tolerance_ns);
  if (stamp_ns > arrival_realtime_ns + limits.future_tolerance_ns) return SampleFault::kFutureStamp;
  // A sender never runs ahead of its clock: its nominal time cannot exceed the receiver's now
  // (before the start, a state announced for t_exp = 0 is allowed when allow_before_start).
  double now_exp = 1e-9 * static_cast<double>(arrival_realtime_ns - limits.start_realtime_ns);
  if (limits.allow_before_start && now_exp < 0.0) now_exp = 0.0;
  if (t_exp > now_exp + tol_s) return SampleFault::kFutureStamp;
  if (!limits.allow_before_start &&
      (t_exp < -tol_s || stamp_ns < limits.start_realtime_ns - limits.future_tolerance_ns))
    return SampleFault::kBadTime;
  return SampleFault::kNone;
}

}  // namespace teleop::runtime
