#pragma once
// Counters and distributions of one shaper direction, reported in summary.json.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "held_sample_memory.hpp"
#include "teleop/delay/loss_model.hpp"
#include "teleop/runtime/us_histogram.hpp"
#include "teleop/util/running_stats.hpp"

namespace teleop::shaper {

struct DirectionStats {
  std::uint64_t received = 0;           ///< valid samples taken from the raw topic
  std::string raw_history = "keep_all"; ///< the raw reader's history QoS ("keep_last N": shared memory)
  std::uint64_t raw_missing = 0;        ///< seq numbers skipped in the locked stream (never received)
  std::uint64_t raw_gaps = 0;           ///< jumps in seq (each one or more missing samples)
  std::uint64_t raw_seq_repeats = 0;    ///< seq not above the previous one (a repeat or reorder)
  std::uint64_t raw_seq_jumps = 0;      ///< seq ahead of the previous one by more than its t_exp allows
  std::uint64_t released = 0;           ///< popped at their due time and written (write_errors included)
  std::uint64_t lost = 0;               ///< dropped by the channel's loss model (outages included)
  std::uint64_t lost_in_outage = 0;     ///< of those, sent inside an outage window
  LossModelKind loss_model = LossModelKind::kBernoulli;
  double bad_state_fraction = 0.0;      ///< gilbert_elliott: samples drawn in the bad state / received
  std::uint64_t overflow = 0;           ///< dropped because capacity samples were already in flight
  std::uint64_t in_flight_at_end = 0;   ///< still held when the shaper stopped
  double reader_closed_t_s = 0.0;       ///< experiment time its raw reader stopped (nothing received after)
  std::uint64_t malformed = 0;          ///< more values than the pool width (dropped, not logged)
  std::uint64_t stamp_regressions = 0;  ///< source stamp older than the previous one (keyed at the previous)
  std::uint64_t stamp_mismatch = 0;     ///< msg.source_stamp_ns != sample info source_timestamp
  std::uint64_t process_errors = 0;     ///< delay process threw (sample dropped, not logged)
  std::uint64_t write_errors = 0;       ///< dds_write_ts on the delayed topic did not return OK
  std::uint64_t foreign_writer = 0;     ///< samples of a raw writer other than the locked one (dropped)
  std::uint64_t bad_time = 0;           ///< t_exp not finite or ahead of this clock beyond the tolerance (dropped)
  std::uint64_t writers_matched = 0;    ///< raw writers that matched
  std::uint64_t writers_lost = 0;       ///< raw writers unmatched or not alive
  std::uint64_t ends_released = 0;      ///< end-of-stream markers written on the delayed topic
  std::uint64_t ends_in_flight_at_end = 0;
  std::uint64_t marker_overflow = 0;    ///< markers not queued: kMarkerSlots already held
  std::vector<double> end_release_t;    ///< when each marker was written (s), the first 256
  nlohmann::ordered_json stream;        ///< RawWriterLock::to_json(): locks, ends, events
  std::size_t capacity = 0;             ///< samples that may be in flight at once
  HeldSampleMemory memory;              ///< bytes per held sample, reserved at start
  double max_delay_s = 0.0;             ///< the delay process's bound
  RunningStats requested;               ///< T(t_send) of every received sample (s)
  double period_s = 1e-3;               ///< 1 / run.rate_hz: a release later than this is late
  runtime::UsHistogram release_error;   ///< release - due (the one histogram kit, runtime/)
  std::uint64_t release_late = 0;       ///< releases more than one period after their due time
};

}  // namespace teleop::shaper
