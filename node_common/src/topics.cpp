#include "teleop/node/topics.hpp"

#include <stdexcept>

#include "teleop/dds/topic.hpp"

namespace teleop::node {

std::string topic_name(const std::string& prefix, const std::string& suffix) {
  const std::string name = prefix + "/" + suffix;
  if (!dds::is_valid_topic_name(name))
    throw std::invalid_argument("dds.topic_prefix '" + prefix + "' gives topic name '" + name +
                                "', which Cyclone DDS rejects: use only letters, digits, '_' and '/', "
                                "not starting with a digit");
  return name;
}

std::string arm_topic_name(const std::string& prefix, const std::string& side, const std::string& suffix) {
  return topic_name(prefix, side + "/" + suffix);
}

}  // namespace teleop::node
