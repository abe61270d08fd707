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
  void optional_list(const char* key, bool is_set, const std::vector<double>& v, config_detail::Shape) {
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

/// The text YamlWriter's emitter gives, built directly, for the configs' usual content: names and
/// numbers that the emitter writes plain, strings of printable ASCII without quotes or
/// backslashes, no empty section. Anything else clears ok() and to_yaml uses the emitter
/// (yaml-cpp's emitter costs ~5 M instructions per config; tests compare the two texts).
class PlainYamlWriter {
 public:
  explicit PlainYamlWriter(const std::string& comment) {
    out_.reserve(4096);
    out_ += "# ";
    text(comment);
  }
  bool ok() const { return ok_; }
  const std::string& str() const { return out_; }

  template <class Body>
  void section(const char* key, Body&& body) {
    key_line(key);
    out_ += ':';
    const std::size_t before = out_.size();
    ++depth_;
    body();
    --depth_;
    if (out_.size() == before) ok_ = false;  // an empty map: the emitter's own form
  }
  void field(const char* key, const std::string& v) {
    key_line(key);
    out_ += ": \"";
    text(v);
    out_ += '"';
  }
  void field(const char* key, double v) { value(key, format_number(v)); }
  void field(const char* key, std::uint64_t v) { value(key, std::to_string(v)); }
  void field(const char* key, int v) { value(key, std::to_string(v)); }
  void field(const char* key, bool v) { value(key, v ? "true" : "false"); }
  template <class List>
  void list(const char* key, const List& v, config_detail::Shape) {
    key_line(key);
    out_ += ": ";
    numbers(v);
  }
  void optional_list(const char* key, bool is_set, const std::vector<double>& v, config_detail::Shape) {
    if (is_set) {
      list(key, v, config_detail::Shape::kList);
    } else {
      key_line(key);
      out_ += ": ~";
    }
  }
  void windows(const char* key, const std::vector<OutageWindow>& w) {
    key_line(key);
    out_ += ": [";
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (i) out_ += ", ";
      numbers(std::array<double, 2>{w[i].start_s, w[i].end_s});
    }
    out_ += ']';
  }
  template <class E, std::size_t N>
  void enumeration(const char* key, E v, const config_detail::EnumName<E> (&names)[N]) {
    value(key, config_detail::enum_name(v, names));
  }

 private:
  void key_line(const char* key) {
    out_ += '\n';
    out_.append(2 * depth_, ' ');
    plain(key);
  }
  void value(const char* key, const std::string& v) {
    key_line(key);
    out_ += ": ";
    plain(v);
  }
  template <class List>
  void numbers(const List& v) {
    out_ += '[';
    bool first = true;
    for (double x : v) {
      if (!first) out_ += ", ";
      first = false;
      plain(format_number(x));
    }
    out_ += ']';
  }
  // A scalar the emitter writes as it is: letters, digits, '_', '.', '+', '-', not starting with
  // '-' or '.' unless a digit follows, and not one of YAML's null words.
  void plain(const std::string& s) {
    bool good = !s.empty() && s != "null" && s != "Null" && s != "NULL";
    for (std::size_t i = 0; good && i < s.size(); ++i) {
      const char c = s[i];
      good = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
             c == '+' || c == '-';
    }
    if (good && (s[0] == '-' || s[0] == '.' || s[0] == '+'))
      good = s.size() > 1 && ((s[1] >= '0' && s[1] <= '9') || (s[1] == '.' && s.size() > 2));
    if (!good) ok_ = false;
    out_ += s;
  }
  // Double-quoted or comment text the emitter writes unescaped: printable ASCII but '"' and '\\'.
  void text(const std::string& s) {
    for (const char c : s)
      if (c < 0x20 || c > 0x7e || c == '"' || c == '\\') ok_ = false;
    out_ += s;
  }

  std::string out_;
  int depth_ = 0;
  bool ok_ = true;
};

std::string comment_of(const ExperimentConfig& cfg) {
  return "Effective experiment configuration (all keys resolved)" +
         (cfg.source_file.empty() ? std::string() : "; loaded from " + cfg.source_file);
}

}  // namespace

std::string to_yaml_emitter(const ExperimentConfig& cfg) {
  YAML::Emitter out;
  out << YAML::Comment(comment_of(cfg));
  out << YAML::BeginMap;
  YamlWriter writer(out);
  config_detail::visit_experiment(writer, cfg);
  out << YAML::EndMap;
  if (!out.good()) throw ConfigError(cfg.source_file, "", "cannot write YAML: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

std::string to_yaml(const ExperimentConfig& cfg) {
  PlainYamlWriter plain(comment_of(cfg));
  config_detail::visit_experiment(plain, cfg);
  return plain.ok() ? plain.str() + "\n" : to_yaml_emitter(cfg);
}

}  // namespace teleop
