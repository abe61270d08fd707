#pragma once
// Topic<T>: a typed topic. T is the idlc-generated C struct and `desc` its descriptor
// (e.g. Topic<teleop_msgs_MasterState>(p, "teleop/master_state", teleop_msgs_MasterState_desc)).
#include <dds/dds.h>

#include <stdexcept>
#include <string>

#include "teleop/dds/entity.hpp"
#include "teleop/dds/error.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/qos.hpp"

namespace teleop::dds {

/// Cyclone 0.10.2 accepts topic names made of letters, digits, '_' and '/', not starting with
/// a digit (checked here: '-', '.', ':', ' ', '*', '?' are rejected with BAD_PARAMETER); the rule is
/// teleop/util/topic_name_rule.hpp's, which the config's dds.topic_prefix check uses too.
bool is_valid_topic_name(const std::string& name);
/// `prefix/suffix`, checked with is_valid_topic_name; throws std::invalid_argument naming the
/// prefix (dds.topic_prefix) when Cyclone would reject the result.
std::string topic_name(const std::string& prefix, const std::string& suffix);

template <typename T>
class Topic {
 public:
  Topic(const Participant& participant, const std::string& name, const dds_topic_descriptor_t& desc,
        const Qos* qos = nullptr)
      : e_(create(participant, name, desc, qos)), name_(name), desc_(&desc) {}

  dds_entity_t handle() const { return e_.handle(); }
  const std::string& name() const { return name_; }
  const dds_topic_descriptor_t& descriptor() const { return *desc_; }
  /// True when T has no sequences/strings: taking into a T allocates nothing.
  bool fixed_size() const { return (desc_->m_flagset & DDS_TOPIC_FIXED_SIZE) != 0; }

 private:
  static dds_entity_t create(const Participant& participant, const std::string& name,
                             const dds_topic_descriptor_t& desc, const Qos* qos) {
    if (desc.m_size != sizeof(T))
      throw std::invalid_argument("Topic '" + name + "': descriptor " + desc.m_typename + " has size " +
                                  std::to_string(desc.m_size) + ", but sizeof(T) is " +
                                  std::to_string(sizeof(T)));
    const dds_entity_t t =
        dds_create_topic(participant.handle(), &desc, name.c_str(), qos ? qos->get() : nullptr, nullptr);
    if (t < 0) {
      std::string what = "dds_create_topic('" + name + "', " + desc.m_typename + ")";
      if (!is_valid_topic_name(name))
        what += " [topic names may contain only letters, digits, '_' and '/', not starting with a digit]";
      throw DdsError(t, what);
    }
    return t;
  }

  Entity e_;
  std::string name_;
  const dds_topic_descriptor_t* desc_;
};

}  // namespace teleop::dds
