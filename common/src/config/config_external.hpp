#pragma once
// Private: the CSV files a config refers to (human.csv_path, channel.*.trace_path).
#include "config_context.hpp"
#include "teleop/config/experiment_config.hpp"

namespace teleop::config_detail {

/// Makes every non-empty CSV path absolute (relative to the source file's directory, or to
/// the current directory when an override set it) and reads the files the config uses
/// (human.kind = csv, process = trace) into csv_t/csv_tau and trace_t/trace_delay.
/// Throws ConfigError naming the key; its message contains the CSV file, line and column.
void load_external_data(ExperimentConfig& cfg, const ParseContext& ctx);

}  // namespace teleop::config_detail
