#include "config_tree.hpp"

#include <yaml-cpp/yaml.h>

namespace teleop::config_detail {
namespace {

int line_of(const YAML::Node& n) {  // 1-based, 0 for a node without a mark
  const YAML::Mark m = n.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

// The tag as written, or "" for none: yaml-cpp gives "?" for an untagged plain node (and "" for a
// null one) and "!" for a quoted scalar (its non-specific tag).
std::string explicit_tag(const YAML::Node& n) {
  const std::string& t = n.Tag();
  if (t.empty() || t == "?" || t == "!") return "";
  return t;
}

class Converter {
 public:
  explicit Converter(std::size_t max_nodes) : left_(max_nodes), cap_(max_nodes) {}

  ConfigNode convert(const YAML::Node& n) {
    ConfigNode out;
    if (!n.IsDefined()) return out;
    out.line = line_of(n);
    if (left_ == 0) throw TooManyYamlNodes{cap_, out.line};
    --left_;
    switch (n.Type()) {
      case YAML::NodeType::Scalar:
        out.kind = ConfigNode::Kind::kScalar;
        out.text = n.Scalar();
        out.quoted = n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str";
        break;
      case YAML::NodeType::Sequence:
        out.kind = ConfigNode::Kind::kSequence;
        out.children.reserve(n.size());
        for (const auto& e : n) out.children.push_back(convert(e));
        break;
      case YAML::NodeType::Map:
        out.kind = ConfigNode::Kind::kMap;
        out.children.reserve(n.size());
        for (const auto& kv : n) {
          ConfigNode v = convert(kv.second);
          v.key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<non-scalar key>");
          v.key_line = line_of(kv.first);
          if (v.tag.empty() && !explicit_tag(kv.first).empty()) v.tag = explicit_tag(kv.first);  // a tagged key
          out.children.push_back(std::move(v));
        }
        break;
      default:
        break;
    }
    // !!str is a string, as quotes are (`quoted`); any other explicit tag is the reader's to refuse.
    const std::string tag = explicit_tag(n);
    if (!tag.empty() && tag != "tag:yaml.org,2002:str") out.tag = tag;
    return out;
  }

 private:
  std::size_t left_;
  const std::size_t cap_;  // the cap, for the error
};

}  // namespace

ConfigNode from_yaml(const YAML::Node& n, std::size_t max_nodes) {
  return Converter(max_nodes).convert(n);
}

}  // namespace teleop::config_detail
