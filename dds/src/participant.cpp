#include "teleop/dds/participant.hpp"

#include "teleop/dds/error.hpp"

namespace teleop::dds {

Participant::Participant(dds_domainid_t domain, const Qos* qos)
    : e_(check(dds_create_participant(domain, qos ? qos->get() : nullptr, nullptr),
               "dds_create_participant(domain " + std::to_string(domain) +
                   ") (a bad CYCLONEDDS_URI config is reported on stderr)")),
      domain_(domain) {}

Domain::Domain(dds_domainid_t id, const std::string& xml_config)
    : e_(check(dds_create_domain(id, xml_config.c_str()),
               "dds_create_domain(" + std::to_string(id) + ")")) {}

std::string hermetic_config_xml() {
  return "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>none</ParticipantIndex></Discovery>";
}

}  // namespace teleop::dds
