#pragma once
// Merging one distributed run's summaries into the layout of teleop_sim's summary.json:
//   master keys + slave keys + duration_s, rate_hz, seed, window_s, diverged, wall_s,
//   realtime_factor, theta_ext_true, delay_fwd / delay_bwd (requested_*, lost, in_flight_at_end
//   from the shaper; effective_*, sample_*, dropped_stale from the receiving node),
// plus sections master / slave / shaper (timing and message counts of each process),
// start_skew_us (how far apart the nodes' first ticks were), counts_check (below: messages per
// direction and each node's steps against its plan), hosts (several
// hosts: roles and measured clock offsets) and missing (the optional inputs not given).
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "release_log.hpp"

namespace teleop::merge {

/// Message accounting of one direction (fwd: master -> shaper -> slave; bwd: the reverse):
///   sent (sender) = received by the shaper + not_received_by_shaper
///   received by the shaper = released + lost + overflow + in_flight_at_end + malformed + process_errors
///                            + dropped.bad_time
///   released = delivered (arrived at the receiver) + released_after_receiver_closed
/// ok when the shaper got every sample sent, its own balance holds, delivered <= released and,
/// with the shaper's delays.csv, every sample released more than `margin_s` before the receiver
/// closed its reader did arrive.
nlohmann::json check_counts(const std::string& dir, const nlohmann::json& sender, const nlohmann::json& receiver,
                            const nlohmann::json& shaper, const ReleaseLog* releases, double margin_s = 0.1);

/// Steps of one node (master or slave): ok when it ran every planned step, or stopped early by a
/// divergence (reported as such: diverged, exit 3) or, with `interrupted` (the launcher was
/// stopped by Ctrl-C/SIGTERM), by that signal. A summary without steps_planned is not checked.
nlohmann::json check_steps(const std::string& side, const nlohmann::json& node, bool interrupted);

/// The inputs are not of one run (their common start differs, or differs from the launcher's);
/// merge_summaries exits 1 (a bad command line: nothing merged).
struct MismatchedInputs : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MergeInputs {
  nlohmann::json master, slave, shaper;
  const ReleaseLog* releases = nullptr;     ///< shaper/delays.csv, optional
  std::map<std::string, int> exit_codes;    ///< per process, optional
  double launch_wall_s = -1.0;              ///< whole launch (run.sh), optional
  nlohmann::json hosts;                     ///< run_hosts.sh's hosts and clock offsets, optional
  std::int64_t start_at_ns = 0;             ///< the launcher's common start (> 0: every summary must have it)
  bool interrupted = false;                 ///< the launcher was interrupted: see check_steps
};

/// Throws std::runtime_error naming the missing key if an input lacks what the merge needs, and
/// MismatchedInputs when the summaries' common starts (the nodes' start.start_at_ns, the shaper's
/// start_ns) differ from each other or from in.start_at_ns.
nlohmann::json merge_summaries(const MergeInputs& in);

/// Extra lines after the result table: start skew, per-process timing, release error, counts.
std::string format_runtime_lines(const nlohmann::json& merged);

}  // namespace teleop::merge
