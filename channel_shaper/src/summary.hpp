#pragma once
// summary.json of a channel_shaper run.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "direction_stats.hpp"
#include "process_usage.hpp"

namespace teleop::shaper {

struct RunInfo {
  std::string config_file, out_dir, raw_fwd, delayed_fwd, raw_bwd, delayed_bwd;
  int domain = 0;
  std::int64_t start_ns = 0;
  double duration_s = 0.0, grace_s = 0.0, wall_s = 0.0;
  std::string exit_reason;  ///< "deadline" or the signal name
  std::uint64_t csv_records = 0, csv_dropped = 0;
  bool joined = false;      ///< --join: started into a running experiment
  double joined_at_s = 0.0; ///< experiment time when it started
};

nlohmann::ordered_json direction_json(const DirectionStats& s);
/// The "stream" part of a direction: locked writers, ends received / synthesised / released.
nlohmann::ordered_json stream_json(const DirectionStats& s);
/// release: ReleaseThread::to_json() (the release path's counters and timing).
nlohmann::ordered_json summary_json(const RunInfo& run, const DirectionStats& fwd, const DirectionStats& bwd,
                                    const ProcessUsage& usage, const nlohmann::ordered_json& release);
/// Writes `j` (pretty) to `path`; throws std::runtime_error on failure.
void write_json_file(const std::string& path, const nlohmann::ordered_json& j);

}  // namespace teleop::shaper
