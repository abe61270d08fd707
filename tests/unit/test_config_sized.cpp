// The config sized by the arm (issue 8): per-joint lists of length n = arm_joint_count, parameter
// lists of length P = arm_param_count; scalars broadcast, two-link defaults refused for n != 2.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "teleop/config/arm_size.hpp"
#include "teleop/config/config_loader.hpp"
#include "expect_config_error.hpp"

namespace teleop {
namespace {

using List = std::vector<double>;

/// A 3-joint linear arm under tdpa, every two-link (non-uniform) default given.
const std::string kLinear3 =
    "arm: {model: linear, J: [4, 3, 2], damping: 2}\n"
    "human: {period_s: [20, 10, 5]}\n"
    "controller:\n"
    "  type: tdpa\n"
    "  tdpa: {kp: [200, 100, 50], kd: 10, master_damping: [20, 5, 2]}\n"
    "safety:\n"
    "  master: {tau_max: [100, 50, 25]}\n"
    "  slave: {tau_max: 60}\n"
    "  hold_kp: [20, 5, 2]\n"
    "  hold_kd: 1\n"
    "  driver_damping: [5, 1, 1]\n";


TEST(ArmSize, CountsJointsAndParameters) {
  ArmConfig a;
  EXPECT_EQ(arm_joint_count(a), 2);  // two_link (4.3)
  EXPECT_EQ(arm_param_count(a), 5);
  a.model = ArmModelKind::kLinear;
  a.J = {1, 2, 3, 4};
  EXPECT_EQ(arm_joint_count(a), 4);
  EXPECT_EQ(arm_param_count(a), 8);  // [J, damping]
}

TEST(ConfigSized, ThreeJointLinearBroadcastsScalarsAndKeepsLists) {
  const ExperimentConfig c = parse_experiment_config(kLinear3, "l3.yaml");
  EXPECT_EQ(c.arm.J, (List{4, 3, 2}));
  EXPECT_EQ(c.arm.damping, (List{2, 2, 2}));                     // scalar: all three joints
  EXPECT_EQ(c.human.period_s, (List{20, 10, 5}));                // list kept
  EXPECT_EQ(c.controller.tdpa.kd, (List{10, 10, 10}));
  EXPECT_EQ(c.safety.slave.tau_max, (List{60, 60, 60}));
  EXPECT_EQ(c.master.K1, (List{1, 1, 1}));                       // uniform default broadcast
  EXPECT_EQ(c.safety.master.q_min, (List{-2.9, -2.9, -2.9}));
  EXPECT_EQ(c.safety.master.tau_rate_max, (List{1000, 1000, 1000}));  // libfranka's kMaxTorqueRate, every joint
  EXPECT_EQ(c.disturbance.amplitude, (List{3, 3, 3}));
}

TEST(ConfigSized, WrongLengthIsRefusedWithKeyLineLengthAndN) {
  const ConfigError e = expect_config_error(
      [] { parse_experiment_config(kLinear3 + "master:\n  q0: [0.1, 0.2]\n", "l3.yaml"); });
  EXPECT_EQ(e.key_path(), "master.q0");
  EXPECT_EQ(e.line(), 13);
  const std::string m = e.what();
  EXPECT_NE(m.find("l3.yaml:13"), std::string::npos) << m;
  EXPECT_NE(m.find("a list of 2"), std::string::npos) << m;
  EXPECT_NE(m.find("n = 3"), std::string::npos) << m;
}

TEST(ConfigSized, DampingMustMatchTheLinearArmsJ) {
  const ConfigError e = expect_config_error(
      [] { parse_experiment_config("arm: {model: linear, J: [1, 2, 3], damping: [1, 2]}\n", "d.yaml"); });
  EXPECT_EQ(e.key_path(), "arm.damping");
  EXPECT_NE(std::string(e.what()).find("n = 3"), std::string::npos) << e.what();
}

TEST(ConfigSized, TwoLinkParameterListsHaveFiveValues) {
  const ConfigError e = expect_config_error(
      [] { parse_experiment_config("master: {gamma: [1, 2, 3]}\n", "g.yaml"); });
  EXPECT_EQ(e.key_path(), "master.gamma");
  EXPECT_NE(std::string(e.what()).find("P = 5"), std::string::npos) << e.what();
  const ExperimentConfig c = parse_experiment_config("slave: {gamma: 7}\n", "g.yaml");
  EXPECT_EQ(c.slave.gamma, (List{7, 7, 7, 7, 7}));
}

TEST(ConfigSized, TwoLinkDefaultIsRefusedForThreeJoints) {
  // Drop safety.master.tau_max from the 3-joint config: its default [100, 50] is the two-link arm's.
  std::string text = kLinear3;
  const std::string line = "  master: {tau_max: [100, 50, 25]}\n";
  text.erase(text.find(line), line.size());
  const ConfigError e = expect_config_error([&] { parse_experiment_config(text, "l3.yaml"); });
  EXPECT_EQ(e.key_path(), "safety.master.tau_max");
  const std::string m = e.what();
  EXPECT_NE(m.find("the default [100, 50] is the two-link arm's; set 3 values (or one)"), std::string::npos) << m;
}

TEST(ConfigSized, OverridesTakeListsAndScalars) {
  const ExperimentConfig c =
      parse_experiment_config(kLinear3, "l3.yaml", {"master.K1=[1, 2, 3]", "slave.Kd=0.5", "arm.J=[5, 6, 7]"});
  EXPECT_EQ(c.master.K1, (List{1, 2, 3}));
  EXPECT_EQ(c.slave.Kd, (List{0.5, 0.5, 0.5}));
  EXPECT_EQ(c.arm.J, (List{5, 6, 7}));
  const ConfigError e =
      expect_config_error([] { parse_experiment_config(kLinear3, "l3.yaml", {"master.K1=[1, 2]"}); });
  EXPECT_EQ(e.key_path(), "master.K1");
  EXPECT_NE(std::string(e.what()).find("master.K1=[1, 2]"), std::string::npos) << e.what();
  // Four joints from an override: the 3-value lists of the file are now refused.
  const ConfigError four =
      expect_config_error([] { parse_experiment_config(kLinear3, "l3.yaml", {"arm.J=[1, 2, 3, 4]"}); });
  EXPECT_NE(std::string(four.what()).find("n = 4"), std::string::npos) << four.what();
}

TEST(ConfigSized, WrittenConfigRoundTrips) {
  const ExperimentConfig c = parse_experiment_config(kLinear3, "l3.yaml");
  const std::string text = to_yaml(c);
  EXPECT_NE(text.find("tau_max: [60, 60, 60]"), std::string::npos) << text;  // resolved length-n lists
  const ExperimentConfig back = parse_experiment_config(text, "l3.yaml");
  EXPECT_EQ(to_yaml(back), text);
  EXPECT_EQ(back.arm.J, c.arm.J);
  EXPECT_EQ(back.human.period_s, c.human.period_s);
  EXPECT_EQ(back.safety.hold_kp, c.safety.hold_kp);
  EXPECT_EQ(back.controller.tdpa.kp, c.controller.tdpa.kp);
}

TEST(ConfigSized, ValidateRefusesAListOfTheWrongLengthBuiltInCode) {
  ExperimentConfig c;
  c.master.K2 = {1, 1, 1};
  const ConfigError e = expect_config_error([&] { validate(c); });
  EXPECT_EQ(e.key_path(), "master.K2");
  EXPECT_NE(std::string(e.what()).find("has 3 values, expected 2"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace teleop
