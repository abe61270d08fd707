// Tests of the secure DDS profile's config keys (security.enabled, security.dir) and of the file
// layout make_security.sh writes (teleop/config/security_files.hpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "teleop/config/config_loader.hpp"
#include "teleop/config/security_files.hpp"
#include "scratch_dir.hpp"

namespace teleop {
namespace {

namespace fs = std::filesystem;

/// A fresh directory per test holding cfg/exp.yaml and (optionally) a complete security folder.
class SecurityDir {
 public:
  SecurityDir() : root_("teleop_test_security") { fs::create_directories(sec()); }
  /// Every file of every identity, as make_security.sh leaves them (contents do not matter here).
  void fill() const {
    for (const std::string& n : shared_security_file_names()) touch(n);
    for (const std::string& id : security_identities())
      for (const char* suffix : {"_cert.pem", "_key.pem", "_permissions.p7s"}) touch(id + suffix);
  }
  void touch(const std::string& name) const { std::ofstream(sec() / name) << "x\n"; }
  void remove(const std::string& name) const { fs::remove(sec() / name); }
  fs::path sec() const { return root_.path() / "cfg/sec"; }
  std::string yaml(const std::string& text) const {
    const fs::path p = root_.path() / "cfg/exp.yaml";
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  test::ScratchDir root_;
};

ConfigError load_error(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    load_experiment_config(path, sets);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError";
  return ConfigError("", "", "");
}

TEST(ConfigSecurity, OffByDefaultAndWrittenOut) {
  const ExperimentConfig c = parse_experiment_config("{}", "d.yaml");
  EXPECT_FALSE(c.security.enabled);
  EXPECT_TRUE(c.security.dir.empty());
  EXPECT_NE(to_yaml(c).find("security:\n  enabled: false\n"), std::string::npos) << to_yaml(c);
  EXPECT_NO_THROW(check_security_identity(c, "master"));  // off: nothing to check
}

TEST(ConfigSecurity, EnabledFolderResolvesAgainstTheYamlDirectoryAndRoundTrips) {
  SecurityDir d;
  d.fill();
  const ExperimentConfig c = load_experiment_config(d.yaml("security:\n  enabled: true\n  dir: sec\n"));
  EXPECT_TRUE(c.security.enabled);
  EXPECT_TRUE(fs::path(c.security.dir).is_absolute());
  EXPECT_TRUE(fs::equivalent(c.security.dir, d.sec()));
  for (const std::string& id : security_identities()) EXPECT_NO_THROW(check_security_identity(c, id)) << id;
  const ExperimentConfig back = parse_experiment_config(to_yaml(c), "/elsewhere/x.yaml");
  EXPECT_EQ(back.security.dir, c.security.dir);
  EXPECT_TRUE(back.security.enabled);
}

TEST(ConfigSecurity, EnabledNeedsAFolder) {
  SecurityDir d;
  const ConfigError e = load_error(d.yaml("security:\n  enabled: true\n"));
  EXPECT_EQ(e.key_path(), "security.dir");
  EXPECT_NE(e.detail().find("required"), std::string::npos) << e.what();
  ExperimentConfig code;  // the same rule for a config built in code
  code.security.enabled = true;
  EXPECT_THROW(validate(code), ConfigError);
}

TEST(ConfigSecurity, MissingFolderIsNamed) {
  SecurityDir d;
  const ConfigError e = load_error(d.yaml("dds:\n  domain: 3\n"), {"security.enabled=true", "security.dir=/nonexistent/sec"});
  EXPECT_EQ(e.key_path(), "security.dir");
  EXPECT_NE(e.detail().find("no such folder: /nonexistent/sec"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("from --set security.dir=/nonexistent/sec"), std::string::npos) << e.what();
}

TEST(ConfigSecurity, EachMissingSharedFileIsNamed) {
  for (const std::string& name : shared_security_file_names()) {
    SecurityDir d;
    d.fill();
    d.remove(name);
    const ConfigError e = load_error(d.yaml("security:\n  enabled: true\n  dir: sec\n"));
    EXPECT_EQ(e.key_path(), "security.dir");
    EXPECT_NE(e.detail().find("missing " + (d.sec() / name).string()), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 3) << e.what();
  }
}

TEST(ConfigSecurity, AnIdentitysMissingFileIsNamedWhenThatProcessStarts) {
  SecurityDir d;
  d.fill();
  d.remove("slave_key.pem");
  // The loader needs only the shared files (a host holds just its own identity) ...
  const ExperimentConfig c = load_experiment_config(d.yaml("security:\n  enabled: true\n  dir: sec\n"));
  EXPECT_NO_THROW(check_security_identity(c, "master"));
  // ... the process that is the slave needs its key.
  try {
    check_security_identity(c, "slave");
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "security.dir");
    EXPECT_NE(e.detail().find("missing " + (d.sec() / "slave_key.pem").string()), std::string::npos) << e.what();
    EXPECT_NE(e.detail().find("identity 'slave'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(check_security_identity(c, "mallory"), ConfigError);
}

TEST(ConfigSecurity, DomainsAbove230CannotBeSecured) {
  SecurityDir d;
  d.fill();
  const std::string path = d.yaml("security:\n  enabled: true\n  dir: sec\n");
  EXPECT_NO_THROW(load_experiment_config(path, {"dds.domain=230"}));
  const ConfigError e = load_error(path, {"dds.domain=241"});
  EXPECT_EQ(e.key_path(), "dds.domain");
  EXPECT_NE(e.detail().find("<= 230 with security.enabled"), std::string::npos) << e.what();
  EXPECT_NO_THROW(load_experiment_config(path, {"dds.domain=241", "security.enabled=false"}));
}

TEST(ConfigSecurity, FileLayoutOfOneIdentity) {
  const SecurityFiles f = security_files("/s", "shaper");
  EXPECT_EQ(f.identity_ca, "/s/identity_ca.pem");
  EXPECT_EQ(f.certificate, "/s/shaper_cert.pem");
  EXPECT_EQ(f.private_key, "/s/shaper_key.pem");
  EXPECT_EQ(f.permissions_ca, "/s/permissions_ca.pem");
  EXPECT_EQ(f.governance, "/s/governance.p7s");
  EXPECT_EQ(f.permissions, "/s/shaper_permissions.p7s");
}

TEST(ConfigSecurity, HighDomainIdsNeedTheirPortsFragment) {
  EXPECT_EQ(parse_experiment_config("dds:\n  domain: 241\n", "d.yaml").dds.domain, 241);
  try {
    parse_experiment_config("dds:\n  domain: 253\n", "d.yaml");
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "dds.domain");
    EXPECT_NE(e.detail().find("high_domains.xml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace teleop
