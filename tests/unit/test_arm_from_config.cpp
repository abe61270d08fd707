// arm.model urdf from a config: the keys arm.urdf_path (relative to the config file's folder),
// arm.base_link, arm.tip_link; the model, its true theta and base theta; n and P_b of the arm;
// errors name the key and the file.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "teleop/config/config_loader.hpp"
#include "teleop/config/arm_size.hpp"
#include "expect_config_error.hpp"
#include "teleop/plant/arm_from_config.hpp"
#include "unit_shared.hpp"

namespace teleop {
namespace {

using teleop::test::kConfigDir;

// The two-link arm's non-uniform defaults must be set for a 7-joint arm (one value broadcasts), and
// the limits and q0 inside the Panda's <limit> (models/panda.urdf).
const std::string kPandaLimits =
    "{tau_max: 12, qdot_max: 2, q_min: [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973], "
    "q_max: [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]}";
const std::string kSevenJointValues =
    "human: {period_s: 20}\n"
    "controller: {tdpa: {kp: 100, kd: 10, master_damping: 5}}\n"
    "safety: {master: " + kPandaLimits + ", slave: " + kPandaLimits + ", hold_kp: 5, hold_kd: 1, driver_damping: 1}\n"
    "master: {q0: [0, 0, 0, -0.3, 0, 0.05, 0]}\nslave: {q0: [0, 0, 0, -0.3, 0, 0.05, 0]}\n";

ExperimentConfig panda(const std::vector<std::string>& overrides = {}) {
  // Relative to the source's folder (config/): ../models/panda.urdf.
  return parse_experiment_config("arm:\n  model: urdf\n  urdf_path: ../models/panda.urdf\n  base_link: panda_link0\n"
                                 "  tip_link: panda_link8\n" + kSevenJointValues,
                                 kConfigDir + "/panda_test.yaml", overrides);
}

// The ConfigError of panda(overrides): its key and its message.
std::pair<std::string, std::string> panda_error(const std::vector<std::string>& overrides) {
  try {
    panda(overrides);
  } catch (const ConfigError& e) {
    return {e.key_path(), e.what()};
  }
  return {"", ""};
}

std::string error_of(const std::string& arm_yaml) {
  try {
    parse_experiment_config("arm:\n" + arm_yaml, kConfigDir + "/bad.yaml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(ArmFromConfig, UrdfModelLoadsRelativeToTheConfigFile) {
  const ExperimentConfig c = panda();
  EXPECT_EQ(c.arm.model, ArmModelKind::kChain);
  EXPECT_EQ(c.arm.urdf_path, std::string(TELEOP_SOURCE_DIR) + "/models/panda.urdf");
  const ArmModel m = arm_model(c.arm);
  EXPECT_EQ(m.kind(), ArmModelKind::kChain);
  EXPECT_EQ(m.joints(), 7);
  EXPECT_EQ(arm_theta(c.arm), m.serial_chain()->pi);
  EXPECT_EQ(arm_base_theta(c.arm), m.base().reduce(m.serial_chain()->pi));
  EXPECT_EQ(arm_joint_count(c.arm), 7);
  EXPECT_EQ(arm_param_count(c.arm), 43);
  // The written config reads back to the same arm.
  const ExperimentConfig back = parse_experiment_config(to_yaml(c), c.source_file);
  EXPECT_EQ(back.arm.urdf_path, c.arm.urdf_path);
  EXPECT_EQ(back.arm.tip_link, "panda_link8");
}

TEST(ArmFromConfig, ClosedFormCountsAreUnchanged) {
  const ExperimentConfig c = parse_experiment_config("{}\n", "empty.yaml");
  EXPECT_EQ(arm_joint_count(c.arm), 2);
  EXPECT_EQ(arm_param_count(c.arm), 5);
  EXPECT_EQ(arm_base_theta(c.arm), arm_theta(c.arm));  // theta_b = theta (the base set is all of (4.3))
  const ExperimentConfig lin = parse_experiment_config("arm: {model: linear, J: [1, 2], damping: 1}\ncontroller: {type: wave}\n", "lin.yaml");
  EXPECT_EQ(arm_joint_count(lin.arm), 2);  // the config's lists are 2 long until confign's merge
  EXPECT_EQ(arm_param_count(lin.arm), 4);
}

TEST(ArmFromConfig, ErrorsNameTheKeyAndTheFile) {
  const std::string missing = error_of("  model: urdf\n  urdf_path: nowhere.urdf\n  base_link: a\n  tip_link: b\n");
  EXPECT_NE(missing.find("arm.urdf_path"), std::string::npos) << missing;
  EXPECT_NE(missing.find("nowhere.urdf"), std::string::npos) << missing;
  EXPECT_NE(missing.find("bad.yaml"), std::string::npos) << missing;
  const std::string no_tip = error_of("  model: urdf\n  urdf_path: ../models/panda.urdf\n  base_link: panda_link0\n");
  EXPECT_NE(no_tip.find("arm.tip_link"), std::string::npos) << no_tip;
  const std::string bad_link =
      error_of("  model: urdf\n  urdf_path: ../models/panda.urdf\n  base_link: panda_link0\n  tip_link: panda_hand\n");
  EXPECT_NE(bad_link.find("arm.urdf_path"), std::string::npos) << bad_link;
  EXPECT_NE(bad_link.find("panda_hand"), std::string::npos) << bad_link;
  EXPECT_NE(bad_link.find("panda.urdf"), std::string::npos) << bad_link;
  const std::string no_path = error_of("  model: urdf\n  base_link: a\n  tip_link: b\n");
  EXPECT_NE(no_path.find("arm.urdf_path"), std::string::npos) << no_path;
}

// The config's safety limits and q0 of a urdf arm lie inside the URDF's own <limit> (effort,
// velocity, lower/upper); an error names the key, the joint (1-based) and its name, both values and the file.
TEST(ArmFromConfig, SafetyLimitsAboveTheUrdfsAreRefused) {
  auto [key, msg] = panda_error({"safety.slave.tau_max=1000"});
  EXPECT_EQ(key, "safety.slave.tau_max") << msg;
  for (const char* part : {"tau_max[0]=1000", "effort 87", "joint 1 'panda_joint1'", "models/panda.urdf"})
    EXPECT_NE(msg.find(part), std::string::npos) << part << " in: " << msg;
  std::tie(key, msg) = panda_error({"safety.master.tau_max=[87, 87, 87, 87, 12, 12, 13]"});
  EXPECT_EQ(key, "safety.master.tau_max") << msg;
  EXPECT_NE(msg.find("joint 7 'panda_joint7'"), std::string::npos) << msg;
  std::tie(key, msg) = panda_error({"safety.master.qdot_max=10"});
  EXPECT_EQ(key, "safety.master.qdot_max") << msg;
  EXPECT_NE(msg.find("velocity 2.175"), std::string::npos) << msg;
  std::tie(key, msg) = panda_error({"safety.slave.q_max=[2.8973, 1.7628, 2.8973, 3.0, 2.8973, 3.7525, 2.8973]"});
  EXPECT_EQ(key, "safety.slave.q_max") << msg;
  for (const char* part : {"q_max[3]=3", "upper -0.0698", "joint 4 'panda_joint4'"})
    EXPECT_NE(msg.find(part), std::string::npos) << part << " in: " << msg;
  std::tie(key, msg) = panda_error({"safety.master.q_min=-2.9"});
  EXPECT_EQ(key, "safety.master.q_min") << msg;
  EXPECT_NE(msg.find("lower -2.8973"), std::string::npos) << msg;
}

TEST(ArmFromConfig, StartOutsideTheUrdfsRangeIsRefused) {
  const auto [key, msg] = panda_error({"safety.slave.q_max=[2.8973, 1.7628, 2.8973, 3.0, 2.8973, 3.7525, 2.8973]",
                                       "slave.q0=[0, 0, 0, 1.0, 0, 0.05, 0]"});
  EXPECT_EQ(key, "slave.q0") << msg;
  for (const char* part : {"q0[3]=1", "-3.0718", "-0.0698", "joint 4 'panda_joint4'", "panda.urdf"})
    EXPECT_NE(msg.find(part), std::string::npos) << part << " in: " << msg;
}

// Limits at or inside the URDF's load (the shipped panda_sine.yaml has the datasheet's exactly); a
// continuous joint without <limit> (two_link.urdf) bounds nothing.
TEST(ArmFromConfig, LimitsInsideTheUrdfsLoad) {
  EXPECT_NO_THROW(panda({"safety.slave.tau_max=[87, 87, 87, 87, 12, 12, 12]", "safety.slave.qdot_max=[2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]"}));
  EXPECT_NO_THROW(load_experiment_config(kConfigDir + "/panda_sine.yaml"));
  EXPECT_NO_THROW(parse_experiment_config(
      "arm: {model: urdf, urdf_path: ../models/two_link.urdf, base_link: base, tip_link: link2}\n"
      "safety: {master: {tau_max: 1e6, qdot_max: 1e3, q_min: -100, q_max: 100}}\n",
      kConfigDir + "/two_link_urdf.yaml"));
}

// target.theta of a urdf arm: the 10 n standard parameters of M_d, C_d (the chain's true pi when null),
// M_d positive definite.
TEST(ArmFromConfig, UrdfTargetThetaIsTheStandardParameters) {
  const std::string arm = "arm: {model: urdf, urdf_path: ../models/two_link.urdf, base_link: base, tip_link: link2}\n";
  const std::string name = kConfigDir + "/two_link_urdf.yaml";
  // two_link.urdf's true pi: link 1 m1 = 4 at x = 0.5, link 2 m2 = 0.5 at x = 0.5 (point masses).
  const std::string pi = "[4, 2, 0, 0, 0, 0, 0, 1, 0, 1, 0.5, 0.25, 0, 0, 0, 0, 0, 0.125, 0, 0.125]";
  const ExperimentConfig c = parse_experiment_config(arm + "target: {theta: " + pi + "}\n", name);
  EXPECT_EQ(c.target.theta.size(), 20u);
  for (std::size_t k = 0; k < 20; ++k) EXPECT_DOUBLE_EQ(c.target.theta[k], arm_theta(c.arm)(static_cast<Eigen::Index>(k))) << k;
  // P_b = 6 values, the adapted base parameters, are not what the target takes.
  const ConfigError short_list = expect_config_error(
      [&] { parse_experiment_config(arm + "target: {theta: [2.25, 0, 1.125, 0.25, 0, 0.125]}\n", name); });
  EXPECT_EQ(short_list.key_path(), "target.theta");
  EXPECT_NE(short_list.detail().find("expected a list of 20 numbers"), std::string::npos) << short_list.what();
  // A massless link 2: M_d singular.
  const ConfigError singular = expect_config_error([&] {
    parse_experiment_config(arm + "target: {theta: [4, 2, 0, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}\n", name);
  });
  EXPECT_EQ(singular.key_path(), "target.theta");
  EXPECT_NE(singular.detail().find("positive-definite"), std::string::npos) << singular.what();
  EXPECT_NE(singular.detail().find("joint 2 'joint2'"), std::string::npos) << singular.what();
  // M_d = 0 (the audit's 20 zeros).
  const ConfigError zero = expect_config_error([&] {
    parse_experiment_config(arm + "target: {theta: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}\n", name);
  });
  EXPECT_EQ(zero.key_path(), "target.theta") << zero.what();
}

}  // namespace
}  // namespace teleop
