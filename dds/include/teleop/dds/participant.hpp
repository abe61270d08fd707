#pragma once
// Participant: a domain participant (the root of all other entities of this layer), and
// Domain: an explicitly configured domain (dds_create_domain), e.g. for hermetic tests.
#include <dds/dds.h>

#include <string>

#include "teleop/dds/entity.hpp"
#include "teleop/dds/qos.hpp"

namespace teleop::dds {

class Participant {
 public:
  /// Joins `domain` with the configuration of CYCLONEDDS_URI (or a Domain created before).
  explicit Participant(dds_domainid_t domain, const Qos* qos = nullptr);
  dds_entity_t handle() const { return e_.handle(); }
  dds_domainid_t domain_id() const { return domain_; }
  dds_instance_handle_t instance_handle() const { return e_.instance_handle(); }

 private:
  Entity e_;
  dds_domainid_t domain_;
};

/// Creates domain `id` from an XML configuration string (the <Domain> content or a full
/// <CycloneDDS> document), overriding CYCLONEDDS_URI for that id in this process. Participants
/// of that id must be created while the Domain exists; deleting it deletes them.
class Domain {
 public:
  Domain(dds_domainid_t id, const std::string& xml_config);
  dds_entity_t handle() const { return e_.handle(); }

 private:
  Entity e_;
};

/// A lo-only, no-multicast, ParticipantIndex=none config: processes using it cannot discover
/// each other, so tests in different processes stay apart (notes section 1, "hermetic tests").
std::string hermetic_config_xml();

}  // namespace teleop::dds
