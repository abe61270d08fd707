#include "teleop/dds/participant.hpp"

#include "teleop/dds/error.hpp"

namespace teleop::dds {
namespace {

// What a failed dds_create_participant may mean beyond Cyclone's own message on stderr: its
// default port mapping (7400 + 250 d + ...) passes 65535 above domain 232, and it says only that
// "port numbers ... are out of range".
std::string participant_hint(dds_domainid_t domain) {
  if (domain <= 232 || domain == DDS_DOMAIN_DEFAULT) return {};
  return "domain " + std::to_string(domain) +
         " is above 232, the last one the default port mapping holds: domains 233..252 need "
         "config/cyclonedds/high_domains.xml appended to CYCLONEDDS_URI (or their own Discovery/Ports/Base)";
}

}  // namespace

Participant::Participant(dds_domainid_t domain, const Qos* qos)
    : e_(check(dds_create_participant(domain, qos ? qos->get() : nullptr, nullptr),
               "dds_create_participant(domain " + std::to_string(domain) +
                   ") (a bad CYCLONEDDS_URI config is reported on stderr)",
               participant_hint(domain))),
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
