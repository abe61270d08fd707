#include "teleop/dds/topic.hpp"

#include <stdexcept>

namespace teleop::dds {

bool is_valid_topic_name(const std::string& name) {
  if (name.empty() || (name[0] >= '0' && name[0] <= '9')) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '/';
    if (!ok) return false;
  }
  return true;
}

std::string topic_name(const std::string& prefix, const std::string& suffix) {
  const std::string name = prefix + "/" + suffix;
  if (!is_valid_topic_name(name))
    throw std::invalid_argument("dds.topic_prefix '" + prefix + "' gives topic name '" + name +
                                "', which Cyclone DDS rejects: use only letters, digits, '_' and '/', "
                                "not starting with a digit");
  return name;
}


}  // namespace teleop::dds
