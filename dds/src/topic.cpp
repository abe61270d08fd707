#include "teleop/dds/topic.hpp"

#include <stdexcept>

#include "teleop/util/topic_name_rule.hpp"

namespace teleop::dds {

bool is_valid_topic_name(const std::string& name) { return is_valid_dds_topic_name(name); }  // the shared rule

std::string topic_name(const std::string& prefix, const std::string& suffix) {
  const std::string name = prefix + "/" + suffix;
  if (!is_valid_topic_name(name))
    throw std::invalid_argument("dds.topic_prefix '" + prefix + "' gives topic name '" + name +
                                "', which Cyclone DDS rejects: use only letters, digits, '_' and '/', "
                                "not starting with a digit");
  return name;
}


}  // namespace teleop::dds
