#pragma once
// What the secure-profile test programs (dds_intruder, dds_probe_reader) share: the security
// options (a make_security.sh folder + identity, or single files overriding it, or none), the
// participant they give, and a GUID as hex text.
#include <dds/dds.h>

#include <cstdio>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include "teleop/config/security_files.hpp"
#include "teleop/dds/error.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/exit_codes.hpp"
#include "teleop/node/node_options.hpp"
#include "teleop/node/secure_participant.hpp"
#include "teleop/util/cli.hpp"

namespace teleop::probe {


struct SecurityOptions {
  std::string dir, identity;  // make_security.sh folder and identity; empty dir: no security
  SecurityFiles files;        // single files; non-empty ones override dir/identity's
};

inline void add_security_options(CLI::App& app, SecurityOptions& s) {
  app.add_option("--security-dir", s.dir, "make_security.sh folder (default: no DDS security)");
  app.add_option("--identity", s.identity, "identity in --security-dir (master, slave, shaper, ...)");
  app.add_option("--identity-ca", s.files.identity_ca, "identity CA certificate (overrides)");
  app.add_option("--cert", s.files.certificate, "identity certificate (overrides)");
  app.add_option("--key", s.files.private_key, "private key (overrides)");
  app.add_option("--permissions-ca", s.files.permissions_ca, "permissions CA certificate (overrides)");
  app.add_option("--governance", s.files.governance, "signed governance (overrides)");
  app.add_option("--permissions", s.files.permissions, "signed permissions (overrides)");
}

/// The files to use: dir/identity's, each replaced by its single-file option when given.
inline std::optional<SecurityFiles> resolve_security(const SecurityOptions& s) {
  if (s.dir.empty()) return std::nullopt;
  SecurityFiles f = security_files(s.dir, s.identity);
  auto pick = [](std::string& out, const std::string& given) {
    if (!given.empty()) out = given;
  };
  pick(f.identity_ca, s.files.identity_ca);
  pick(f.certificate, s.files.certificate);
  pick(f.private_key, s.files.private_key);
  pick(f.permissions_ca, s.files.permissions_ca);
  pick(f.governance, s.files.governance);
  pick(f.permissions, s.files.permissions);
  return f;
}

inline dds::Participant open_probe_participant(dds_domainid_t domain, const SecurityOptions& s) {
  const std::optional<SecurityFiles> f = resolve_security(s);
  if (!f) return dds::Participant(domain);
  const dds::Qos q = node::security_qos(*f);
  return dds::Participant(domain, &q);
}

/// --domain, --topic and the security options, which both programs take.
inline void add_common_options(CLI::App& app, int& domain, std::string& topic, SecurityOptions& s) {
  app.add_option("--domain", domain, "DDS domain id")->required()->check(CLI::Range(0, 252));
  app.add_option("--topic", topic, "topic, e.g. teleop/master_state_delayed")->required();
  add_security_options(app, s);
}

/// The project's parse (teleop/util/cli.hpp); -1 to go on, else the exit status.
inline int parse_or_exit(CLI::App& app, int argc, char** argv) { return cli::parse(app, app.get_name(), argc, argv); }

/// Runs `body` (which fills `out`), prints `out` as one JSON line; a refused participant, topic,
/// reader or writer sets created=false and error, and gives kExitPeer.
inline int run_and_report(nlohmann::json& out, const std::function<void()>& body) {
  int rc = kExitOk;
  try {
    body();
  } catch (const dds::DdsError& e) {
    out["created"] = false;
    out["error"] = e.what();
    rc = kExitPeer;
  }
  std::printf("%s\n", out.dump().c_str());
  return rc;
}

inline std::string guid_hex(const dds_guid_t& g) {
  std::string s;
  char b[3];
  for (unsigned char c : g.v) {
    std::snprintf(b, sizeof b, "%02x", c);
    s += b;
  }
  return s;
}

}  // namespace teleop::probe
