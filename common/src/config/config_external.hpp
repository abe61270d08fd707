#pragma once
// Private: the files a config refers to (human.csv_path, channel.*.trace_path, security.dir).
#include "config_context.hpp"
#include "teleop/config/experiment_config.hpp"

namespace teleop::config_detail {

/// Makes every non-empty CSV path absolute (relative to the source file's directory, or to
/// the current directory when an override set it) and reads the files the config uses
/// (human.kind = csv, process = trace) into csv_t/csv_tau and trace_t/trace_delay.
/// security.dir is made absolute the same way and, when security.enabled, must be a folder
/// holding the shared files of the secure profile (security_files.hpp).
/// Throws ConfigError naming the key; its message contains the CSV file, line and column.
void load_external_data(ExperimentConfig& cfg, const ParseContext& ctx);

/// arm.model urdf: makes arm.urdf_path absolute (as the CSV paths) and loads the chain
/// base_link -> tip_link once, so its errors name arm.urdf_path / base_link / tip_link.
void check_urdf_arm(ArmConfig& a, const ParseContext& ctx);

}  // namespace teleop::config_detail
