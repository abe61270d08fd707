#pragma once
// The channel shaper run: both directions on one participant, until the deadline or a signal.
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "teleop/dds/topic.hpp"
#include "teleop/config/experiment_config.hpp"

namespace teleop::shaper {

/// --release-spin-us at most 1 ms: a longer spin would burn a period of CPU per release at 1 kHz.
constexpr int kMaxReleaseSpinUs = 1000;

struct ShaperOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir;
  std::optional<std::int64_t> start_ns;  ///< CLOCK_REALTIME ns of t = 0; default: now
  std::optional<double> duration_s;      ///< --duration: loaded as run.duration_s (overrides_with_duration)
  std::string dds_config;                ///< XML file; default: CYCLONEDDS_URI as set
  double grace_s = 1.0;                  ///< keep releasing this long after start + duration
  bool join = false;                     ///< --join: the start may lie in the past (a restart mid-run)
  int rt_priority = 0;                   ///< --rt-priority: SCHED_FIFO priority of the release thread (0: normal)
  int raw_keep_last = 0;                 ///< --raw-keep-last: raw readers KEEP_LAST N (0: KEEP_ALL)
  int release_spin_us = 0;               ///< --release-spin-us: spin this long before each due time (0: sleep)
  double future_tolerance_ms = 20.0;     ///< --future-tolerance-ms: how far a sample's t_exp may lead this clock
};

/// `prefix/suffix`, validated (the DDS layer's one definition).
using dds::topic_name;

/// Without --join a start further in the past than this is refused (as the nodes do).
constexpr double kMaxLateStartS = 2.0;

/// Runs until start + cfg.run.duration_s + grace or until `stop_signal` becomes non-zero (its
/// value is reported as the exit reason); `cfg` has --duration applied. Writes OUT/delays.csv and
/// OUT/summary.json. Throws on setup errors.
void run_shaper(const ShaperOptions& opt, const ExperimentConfig& cfg, const std::atomic<int>& stop_signal);

}  // namespace teleop::shaper
