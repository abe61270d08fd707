// to_yaml(): the resolved config in the layout the loader reads (schema in config_schema.hpp).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config_schema.hpp"
#include "config_text.hpp"
#include "teleop/config/config_loader.hpp"

namespace teleop {
namespace {

using config_detail::format_number;

/// Schema visitor emitting each key once; numbers in shortest round-trip form.
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}

  template <class Body>
  void section(const char* key, Body&& body) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    body();
    out_ << YAML::EndMap;
  }
  void field(const char* key, const std::string& v) {
    out_ << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << v;
  }
  void field(const char* key, double v) { out_ << YAML::Key << key << YAML::Value << format_number(v); }
  void field(const char* key, std::uint64_t v) {
    out_ << YAML::Key << key << YAML::Value << std::to_string(v);
  }
  void field(const char* key, int v) { out_ << YAML::Key << key << YAML::Value << std::to_string(v); }
  void field(const char* key, bool v) { out_ << YAML::Key << key << YAML::Value << (v ? "true" : "false"); }
  template <class List>  // std::array or std::vector: every element, the resolved length
  void list(const char* key, const List& v, config_detail::Shape) {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double x : v) out_ << format_number(x);
    out_ << YAML::EndSeq;
  }
  void optional_list(const char* key, bool is_set, const std::vector<double>& v) {
    if (is_set)
      list(key, v, config_detail::Shape::kList);
    else
      out_ << YAML::Key << key << YAML::Value << YAML::Null;
  }
  void windows(const char* key, const std::vector<OutageWindow>& w) {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const OutageWindow& x : w)
      out_ << YAML::Flow << YAML::BeginSeq << format_number(x.start_s) << format_number(x.end_s) << YAML::EndSeq;
    out_ << YAML::EndSeq;
  }
  template <class E, std::size_t N>
  void enumeration(const char* key, E v, const config_detail::EnumName<E> (&names)[N]) {
    out_ << YAML::Key << key << YAML::Value << config_detail::enum_name(v, names);
  }

 private:
  YAML::Emitter& out_;
};

}  // namespace

std::string to_yaml(const ExperimentConfig& cfg) {
  YAML::Emitter out;
  out << YAML::Comment("Effective experiment configuration (all keys resolved)" +
                       (cfg.source_file.empty() ? std::string() : "; loaded from " + cfg.source_file));
  out << YAML::BeginMap;
  YamlWriter writer(out);
  config_detail::visit_experiment(writer, cfg);
  out << YAML::EndMap;
  if (!out.good()) throw ConfigError(cfg.source_file, "", "cannot write YAML: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

}  // namespace teleop
