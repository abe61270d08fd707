// arm.model urdf from a config: the keys arm.urdf_path (relative to the config file's folder),
// arm.base_link, arm.tip_link; the model, its true theta and base theta; n and P_b of the arm;
// errors name the key and the file.
#include <gtest/gtest.h>

#include <string>

#include "teleop/config/config_loader.hpp"
#include "teleop/config/arm_size.hpp"
#include "teleop/plant/arm_from_config.hpp"

namespace teleop {
namespace {

const std::string kConfigDir = std::string(TELEOP_SOURCE_DIR) + "/config";

// The two-link arm's non-uniform defaults must be set for a 7-joint arm (one value broadcasts).
const std::string kSevenJointValues =
    "human: {period_s: 20}\n"
    "controller: {tdpa: {kp: 100, kd: 10, master_damping: 5}}\n"
    "safety: {master: {tau_max: 12}, slave: {tau_max: 12}, hold_kp: 5, hold_kd: 1, driver_damping: 1}\n";

ExperimentConfig panda(const std::string& extra = "") {
  // Relative to the source's folder (config/): ../models/panda.urdf.
  return parse_experiment_config("arm:\n  model: urdf\n  urdf_path: ../models/panda.urdf\n  base_link: panda_link0\n"
                                 "  tip_link: panda_link8\n" + kSevenJointValues + extra,
                                 kConfigDir + "/panda_test.yaml");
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

}  // namespace
}  // namespace teleop
