#include "teleop/node/topics.hpp"

#include <stdexcept>

#include "teleop/dds/topic.hpp"

namespace teleop::node {


std::string arm_topic_name(const std::string& prefix, const std::string& side, const std::string& suffix) {
  return topic_name(prefix, side + "/" + suffix);
}

}  // namespace teleop::node
