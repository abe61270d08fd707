#pragma once
// Validation of a sample that arrived over the network, before it may reach the controller:
// the right number of values, all finite, and stamps that are not in the future (beyond a
// tolerance for clock offsets between hosts) nor before the experiment start. The stateful
// plausibility checks of a stream (box, jump, sequence, writer) are in stream_check.hpp.
#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

namespace teleop::runtime {

/// Why a received sample was dropped (issue 6 §1); the names are summary.json's invalid_by_kind.
enum class SampleFault : std::uint8_t {
  kNone,
  kCount,          ///< wrong number of values
  kNonFinite,      ///< a NaN or an infinity
  kFutureStamp,    ///< source stamp or t_exp ahead of the receiver's clock
  kBadTime,        ///< t_exp non-finite or before the start
  kOutOfRange,     ///< a value outside its box (joint limits, estimator box, torque limit)
  kJump,           ///< moved further from the last accepted sample than the rate bound allows
  kForeignWriter,  ///< from a writer other than the one locked on this stream
  kDuplicateSeq,   ///< the seq of the newest accepted sample again
  kOldSeq,         ///< newer by stamp than the newest accepted sample, with a lower seq
  kSeqJump,        ///< seq advanced by more periods than t_exp did since the newest accepted sample
  kNonMonotone,    ///< a value that never decreases along t_exp (tdpa's E^in) fell: lower when newer, higher when older
};
constexpr int kSampleFaultKinds = 12;
/// "ok", "wrong_count", "non_finite", "future_stamp", "bad_time", "out_of_range", "jump",
/// "foreign_writer", "duplicate_seq", "old_seq", "seq_jump", "non_monotone".
const char* to_string(SampleFault f);

/// What a dropped sample carried, for the first line of a burst in the log (never on the hot path).
struct FaultDetail {
  int index = -1;  ///< which value (-1: none)
  double value = std::numeric_limits<double>::quiet_NaN();
  double lo = std::numeric_limits<double>::quiet_NaN(), hi = std::numeric_limits<double>::quiet_NaN();
  /// jump: |t_exp - t_exp of the reference|; non_monotone: t_exp - t_exp of the reference (signed)
  double dt = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t id = 0, ref_id = 0;  ///< seq / publication handle / count announced, and the reference (expected) one
};
/// One-line description, e.g. "out_of_range: q_m[0] = 1e+06 outside [-2.9, 2.9]". Allocates.
std::string describe(SampleFault f, const FaultDetail& d, const char* const* value_names);

/// Drops by kind. Single writer (the listener), readable from any thread.
class FaultCounts {
 public:
  void add(SampleFault f) { n_[static_cast<int>(f)].fetch_add(1, std::memory_order_relaxed); }
  std::uint64_t get(SampleFault f) const { return n_[static_cast<int>(f)].load(std::memory_order_relaxed); }
  std::uint64_t total() const {
    std::uint64_t t = 0;
    for (int i = 1; i < kSampleFaultKinds; ++i) t += n_[i].load(std::memory_order_relaxed);
    return t;
  }

 private:
  std::array<std::atomic<std::uint64_t>, kSampleFaultKinds> n_{};
};

/// {"wrong_count": n, ...}: every kind but "ok" (summary.json's invalid_by_kind).
nlohmann::json invalid_by_kind(const FaultCounts& c);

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
