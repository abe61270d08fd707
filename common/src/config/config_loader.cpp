#include "teleop/config/config_loader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include <yaml-cpp/yaml.h>

#include "config_context.hpp"
#include "config_external.hpp"
#include "config_overrides.hpp"
#include "config_plain_yaml.hpp"
#include "config_prescan.hpp"
#include "config_reader.hpp"
#include "config_text.hpp"
#include "teleop/config/config_limits.hpp"

namespace teleop {
namespace {

std::string format_message(const std::string& file, const std::string& key, const std::string& detail,
                           int line) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!key.empty()) s += key + ": ";
  return s + detail;
}

}  // namespace

ConfigError::ConfigError(std::string file, std::string key_path, std::string detail, int line)
    : std::runtime_error(format_message(file, key_path, detail, line)),
      file_(std::move(file)),
      key_path_(std::move(key_path)),
      detail_(std::move(detail)),
      line_(line) {}

namespace {

// The config from a parsed tree: overrides applied, read through the schema, external data
// loaded, validated. plain_values: the subset parser's pass (override values through
// parse_plain_yaml_value too; lines not recorded, since its errors are discarded).
ExperimentConfig read_config(config_detail::ConfigNode root, const std::string& source_name,
                             const std::vector<std::string>& overrides, const ExtraCheck& extra_check,
                             bool plain_values) {
  config_detail::ParseContext ctx(source_name);
  ctx.set_records_lines(!plain_values);  // the subset parser's pass: an error is read again for its message
  config_detail::parse_overrides(overrides, ctx, plain_values);
  config_detail::apply_overrides(root, ctx);
  ExperimentConfig cfg;
  cfg.source_file = source_name;
  config_detail::read_experiment(root, ctx, cfg);
  config_detail::load_external_data(cfg, ctx);
  try {
    validate(cfg);
    if (extra_check) extra_check(cfg);
  } catch (const ConfigError& e) {
    ctx.rethrow_located(e);
  }
  return cfg;
}

}  // namespace

ExperimentConfig parse_experiment_config(const std::string& yaml_text, const std::string& source_name,
                                         const std::vector<std::string>& overrides, const ExtraCheck& extra_check) {
  config_detail::prescan_yaml_text(yaml_text, source_name, "", "", {});
  // The configs' usual YAML without yaml-cpp's scanner; a config it refuses is read again below,
  // through YAML::Load, whose nodes carry the line numbers the message names.
  if (std::optional<config_detail::ConfigNode> root = config_detail::parse_plain_yaml(yaml_text)) {
    try {
      return read_config(std::move(*root), source_name, overrides, extra_check, true);
    } catch (const ConfigError&) {
    }
  }
  config_detail::ConfigNode root;
  try {
    root = config_detail::from_yaml(YAML::Load(yaml_text), config_detail::yaml_node_cap(yaml_text.size()));
  } catch (const config_detail::TooManyYamlNodes& e) {
    throw ConfigError(source_name, "", config_detail::too_many_nodes_message(e.cap, yaml_text.size()), e.line);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source_name, "",
                      "YAML syntax error at column " + std::to_string(e.mark.column + 1) + ": " + e.msg,
                      e.mark.line + 1);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name, "", std::string("cannot parse YAML: ") + e.what());
  }
  return read_config(std::move(root), source_name, overrides, extra_check, false);
}

ExperimentConfig load_experiment_config(const std::string& path, const std::vector<std::string>& overrides,
                                        const ExtraCheck& extra_check) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ConfigError(path, "", "no such file");
  if (!fs::is_regular_file(path, ec)) throw ConfigError(path, "", "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", std::string("cannot open file (") + std::strerror(errno) + ")");
  // Read one byte past the cap, so a larger file is refused without reading all of it; in chunks,
  // so the buffer grows with the file, not to the cap.
  const std::size_t want = config_limits::kMaxConfigBytes + 1;
  std::string text;
  char chunk[1 << 14];
  while (text.size() < want) {
    in.read(chunk, static_cast<std::streamsize>(std::min(sizeof chunk, want - text.size())));
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (!in) break;
  }
  if (in.bad()) throw ConfigError(path, "", "read error");
  if (text.size() > config_limits::kMaxConfigBytes) {
    const auto size = fs::file_size(path, ec);
    throw ConfigError(path, "",
                      "is " + (ec ? std::string("more than ") + std::to_string(config_limits::kMaxConfigBytes)
                                  : std::to_string(size)) +
                          " bytes, more than the " + std::to_string(config_limits::kMaxConfigBytes) +
                          " bytes (1 MiB) a config may have");
  }
  return parse_experiment_config(text, path, overrides, extra_check);
}

void check_rate_at_most(const ExperimentConfig& cfg, double max_rate_hz, const std::string& what) {
  if (cfg.run.rate_hz > max_rate_hz)
    throw ConfigError(cfg.source_file.empty() ? "<config>" : cfg.source_file, "run.rate_hz",
                      "must be <= " + config_detail::format_number(max_rate_hz) + " Hz for " + what + " (got " +
                          config_detail::format_number(cfg.run.rate_hz) + ")");
}

std::vector<std::string> overrides_with_duration(std::vector<std::string> overrides, double duration_s) {
  if (duration_s != 0.0) overrides.push_back("run.duration_s=" + config_detail::format_number(duration_s));
  return overrides;
}

std::string option_conflict(const std::string& option, const std::string& key,
                            const std::vector<std::string>& overrides) {
  for (const std::string& text : overrides) {
    config_detail::ParseContext ctx("<command line>");
    try {
      config_detail::parse_overrides({text}, ctx);
    } catch (const ConfigError&) {
      continue;  // the loader reports it
    }
    if (ctx.override_for(key))
      return option + " and --set " + text + " both set " + key + "; give one of them";
  }
  return "";
}

}  // namespace teleop
