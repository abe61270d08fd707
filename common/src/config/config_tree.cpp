#include "config_tree.hpp"

#include <yaml-cpp/yaml.h>

namespace teleop::config_detail {
namespace {

int line_of(const YAML::Node& n) {  // 1-based, 0 for a node without a mark
  const YAML::Mark m = n.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

}  // namespace

ConfigNode from_yaml(const YAML::Node& n) {
  ConfigNode out;
  if (!n.IsDefined()) return out;
  out.line = line_of(n);
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      out.kind = ConfigNode::Kind::kScalar;
      out.text = n.Scalar();
      out.quoted = n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str";
      break;
    case YAML::NodeType::Sequence:
      out.kind = ConfigNode::Kind::kSequence;
      out.children.reserve(n.size());
      for (const auto& e : n) out.children.push_back(from_yaml(e));
      break;
    case YAML::NodeType::Map:
      out.kind = ConfigNode::Kind::kMap;
      out.children.reserve(n.size());
      for (const auto& kv : n) {
        ConfigNode v = from_yaml(kv.second);
        v.key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<non-scalar key>");
        v.key_line = line_of(kv.first);
        out.children.push_back(std::move(v));
      }
      break;
    default:
      break;
  }
  return out;
}

}  // namespace teleop::config_detail
