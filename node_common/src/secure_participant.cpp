#include "teleop/node/secure_participant.hpp"

namespace teleop::node {
namespace {

std::string file_uri(const std::string& path) { return "file:" + path; }

}  // namespace

dds::Qos security_qos(const SecurityFiles& f) {
  dds::Qos q;
  q.property("dds.sec.auth.library.path", "dds_security_auth")
      .property("dds.sec.auth.library.init", "init_authentication")
      .property("dds.sec.auth.library.finalize", "finalize_authentication")
      .property("dds.sec.auth.identity_ca", file_uri(f.identity_ca))
      .property("dds.sec.auth.identity_certificate", file_uri(f.certificate))
      .property("dds.sec.auth.private_key", file_uri(f.private_key))
      .property("dds.sec.crypto.library.path", "dds_security_crypto")
      .property("dds.sec.crypto.library.init", "init_crypto")
      .property("dds.sec.crypto.library.finalize", "finalize_crypto")
      .property("dds.sec.access.library.path", "dds_security_ac")
      .property("dds.sec.access.library.init", "init_access_control")
      .property("dds.sec.access.library.finalize", "finalize_access_control")
      .property("dds.sec.access.permissions_ca", file_uri(f.permissions_ca))
      .property("dds.sec.access.governance", file_uri(f.governance))
      .property("dds.sec.access.permissions", file_uri(f.permissions));
  return q;
}

dds::Participant open_participant(const ExperimentConfig& cfg, const std::string& identity) {
  if (!cfg.security.enabled) return dds::Participant(cfg.dds.domain);
  check_security_identity(cfg, identity);
  const dds::Qos q = security_qos(security_files(cfg.security.dir, identity));
  return dds::Participant(cfg.dds.domain, &q);
}

}  // namespace teleop::node
