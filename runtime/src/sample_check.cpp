#include "teleop/runtime/sample_check.hpp"

#include <cmath>
#include <cstdio>

namespace teleop::runtime {

const char* to_string(SampleFault f) {
  switch (f) {
    case SampleFault::kNone: return "ok";
    case SampleFault::kCount: return "wrong_count";
    case SampleFault::kNonFinite: return "non_finite";
    case SampleFault::kFutureStamp: return "future_stamp";
    case SampleFault::kBadTime: return "bad_time";
    case SampleFault::kOutOfRange: return "out_of_range";
    case SampleFault::kJump: return "jump";
    case SampleFault::kForeignWriter: return "foreign_writer";
    case SampleFault::kDuplicateSeq: return "duplicate_seq";
    case SampleFault::kOldSeq: return "old_seq";
    case SampleFault::kSeqJump: return "seq_jump";
    case SampleFault::kNonMonotone: return "non_monotone";
  }
  return "unknown";
}

std::string describe(SampleFault f, const FaultDetail& d, const char* const* value_names) {
  char name[64] = "value";
  if (d.index >= 0) {
    if (value_names) std::snprintf(name, sizeof name, "%s", value_names[d.index]);
    else std::snprintf(name, sizeof name, "value[%d]", d.index);
  }
  const auto ull = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
  char b[256];
  switch (f) {
    case SampleFault::kOutOfRange:
      std::snprintf(b, sizeof b, "%s: %s = %.6g outside [%.6g, %.6g]", to_string(f), name, d.value, d.lo, d.hi);
      break;
    case SampleFault::kJump:
      std::snprintf(b, sizeof b, "%s: %s moved %.6g from the last accepted sample (%.6g s apart), bound %.6g",
                    to_string(f), name, d.value, d.dt, d.hi);
      break;
    case SampleFault::kNonFinite:
      std::snprintf(b, sizeof b, "%s: %s = %g", to_string(f), name, d.value);
      break;
    case SampleFault::kForeignWriter:
      std::snprintf(b, sizeof b, "%s: publication handle %llx, the stream is locked to %llx", to_string(f),
                    ull(d.id), ull(d.ref_id));
      break;
    case SampleFault::kCount:
      std::snprintf(b, sizeof b, "%s: %llu announced, %llu expected", to_string(f), ull(d.id), ull(d.ref_id));
      break;
    case SampleFault::kDuplicateSeq:
      std::snprintf(b, sizeof b, "%s: seq %llu again", to_string(f), ull(d.id));
      break;
    case SampleFault::kOldSeq:
      std::snprintf(b, sizeof b, "%s: seq %llu with a newer stamp than the last accepted seq %llu", to_string(f),
                    ull(d.id), ull(d.ref_id));
      break;
    case SampleFault::kSeqJump:
      std::snprintf(b, sizeof b, "%s: seq %llu after the last accepted seq %llu, %g s of t_exp later", to_string(f),
                    ull(d.id), ull(d.ref_id), d.dt);
      break;
    case SampleFault::kNonMonotone:  // lo: the reference of a newer sample, hi: of an older one
      if (d.dt > 0.0)
        std::snprintf(b, sizeof b, "%s: %s = %.17g, below %.17g in the newest accepted sample %.6g s older "
                      "(it never decreases)", to_string(f), name, d.value, d.lo, d.dt);
      else
        std::snprintf(b, sizeof b, "%s: %s = %.17g, above %.17g in the newest accepted sample %.6g s newer "
                      "(it never decreases)", to_string(f), name, d.value, d.hi, -d.dt);
      break;
    default:
      std::snprintf(b, sizeof b, "%s", to_string(f));
  }
  return b;
}

nlohmann::json invalid_by_kind(const FaultCounts& c) {
  nlohmann::json j = nlohmann::json::object();
  for (int f = 1; f < kSampleFaultKinds; ++f) j[to_string(static_cast<SampleFault>(f))] = c.get(static_cast<SampleFault>(f));
  return j;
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
