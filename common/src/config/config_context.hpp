#pragma once
// Private: what the loader knows while turning one YAML text (+ overrides) into a config:
// the source name for messages, the overrides (to blame them in errors), and the line each
// key was read from (so range errors found later can still point at the file line).
#include <map>
#include <string>
#include <vector>

#include "config_tree.hpp"
#include "teleop/config/config_loader.hpp"

namespace teleop::config_detail {

/// One `key.path=value` override, parsed.
struct Override {
  std::string key_path;  ///< "master.K1"
  std::string text;      ///< the original "master.K1=[2,2]"
  ConfigNode value;      ///< the value, parsed as YAML
};

class ParseContext {
 public:
  explicit ParseContext(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }
  std::vector<Override>& overrides() { return overrides_; }
  const std::vector<Override>& overrides() const { return overrides_; }

  /// The (last) override whose key is `key`, below it, or a parent of it whose value sets it (a
  /// map value that holds it, or any other value); nullptr if none.
  const Override* override_for(const std::string& key) const;
  /// Remember that `key` was read from 1-based `line` of the file.
  void record_line(const std::string& key, int line) { lines_[key] = line; }
  /// false: a pass whose errors are discarded (the subset parser's: the loader reads the text again
  /// through YAML::Load for the message), so the reader need not record lines.
  bool records_lines() const { return records_lines_; }
  void set_records_lines(bool on) { records_lines_ = on; }

  /// Throws ConfigError for `key`, blaming the override that set it if any, else the line.
  [[noreturn]] void fail(const std::string& key, const std::string& detail, int line = 0) const;
  /// Rethrows `e` (e.g. from validate()) with the override or the recorded line of its key.
  [[noreturn]] void rethrow_located(const ConfigError& e) const;

 private:
  std::string source_;
  std::vector<Override> overrides_;
  std::map<std::string, int> lines_;
  bool records_lines_ = true;
};

}  // namespace teleop::config_detail
