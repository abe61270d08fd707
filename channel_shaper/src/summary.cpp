#include "summary.hpp"

#include <fstream>
#include <stdexcept>

namespace teleop::shaper {

nlohmann::ordered_json stream_json(const DirectionStats& s) {
  nlohmann::ordered_json j = s.stream.is_object() ? s.stream : nlohmann::ordered_json::object();
  j["ends_released"] = s.ends_released;
  j["ends_in_flight_at_end"] = s.ends_in_flight_at_end;
  j["marker_overflow"] = s.marker_overflow;
  j["end_release_t"] = s.end_release_t;
  return j;
}

nlohmann::ordered_json direction_json(const DirectionStats& s) {
  const runtime::UsHistogram& h = s.release_error;
  nlohmann::ordered_json j = {
      {"received", s.received},
      {"raw_reader", {{"history", s.raw_history},
                      {"missing", s.raw_missing},  // seq gaps: samples that never reached the shaper
                      {"gaps", s.raw_gaps},
                      {"seq_repeats", s.raw_seq_repeats},
                      {"seq_jumps", s.raw_seq_jumps}}},
      {"released", s.released},
      {"lost", s.lost},
      {"loss_model", to_string(s.loss_model)},
      {"lost_in_outage", s.lost_in_outage},
      {"overflow", s.overflow},
      {"in_flight_at_end", s.in_flight_at_end},
      {"reader_closed_t_s", s.reader_closed_t_s},
      {"malformed", s.malformed},
      {"stamp_regressions", s.stamp_regressions},
      {"stamp_mismatch", s.stamp_mismatch},
      {"process_errors", s.process_errors},
      {"write_errors", s.write_errors},
      {"dropped", {{"foreign_writer", s.foreign_writer}, {"bad_time", s.bad_time}}},
      {"writers", {{"matched", s.writers_matched}, {"lost", s.writers_lost}}},
      {"stream", stream_json(s)},
      {"capacity", s.capacity},
      {"memory", s.memory.to_json()},
      {"max_delay_s", s.max_delay_s},
      {"requested_delay_s", {{"mean", s.requested.count() ? s.requested.mean() : 0.0},
                             {"max", s.requested.count() ? s.requested.max() : 0.0}}},
      {"release_error_us",
       {{"count", h.count()},
        {"median", h.quantile_us(0.5)},
        {"p99", h.quantile_us(0.99)},
        {"max", h.max_us()},
        {"mean", h.mean_us()},
        {"negative", h.negatives()},
        {"late", s.release_late},  // more than one period (1 / run.rate_hz) after due
        {"late_threshold_us", 1e6 * s.period_s},
        {"histogram", h.log_bins_json()}}},
  };
  if (s.loss_model == LossModelKind::kGilbertElliott) j["bad_state_fraction"] = s.bad_state_fraction;
  return j;
}

nlohmann::ordered_json summary_json(const RunInfo& run, const DirectionStats& fwd, const DirectionStats& bwd,
                                    const ProcessUsage& usage, const nlohmann::ordered_json& release) {
  return {
      {"config_file", run.config_file},
      {"out_dir", run.out_dir},
      {"domain", run.domain},
      {"topics",
       {{"fwd", {{"raw", run.raw_fwd}, {"delayed", run.delayed_fwd}}},
        {"bwd", {{"raw", run.raw_bwd}, {"delayed", run.delayed_bwd}}}}},
      {"start_ns", run.start_ns},
      {"duration_s", run.duration_s},
      {"grace_s", run.grace_s},
      {"exit_reason", run.exit_reason},
      {"joined_at_s", run.joined ? nlohmann::ordered_json(run.joined_at_s) : nlohmann::ordered_json(nullptr)},
      {"csv", {{"records", run.csv_records}, {"dropped", run.csv_dropped}}},
      {"fwd", direction_json(fwd)},
      {"bwd", direction_json(bwd)},
      {"release_thread", release},
      {"process",
       {{"vm_hwm_kb", usage.vm_hwm_kb},
        {"vm_rss_kb", usage.vm_rss_kb},
        {"cpu_user_s", usage.cpu_user_s},
        {"cpu_system_s", usage.cpu_system_s},
        {"wall_s", run.wall_s}}},
  };
}

void write_json_file(const std::string& path, const nlohmann::ordered_json& j) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot open '" + path + "' for writing");
  f << j.dump(2) << '\n';
  if (!f) throw std::runtime_error("error writing '" + path + "'");
}

}  // namespace teleop::shaper
