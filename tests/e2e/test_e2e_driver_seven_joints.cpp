// fake_arm_driver for a 7-joint arm (issue 8): the Panda of config/panda_sine.yaml, against this
// test in the slave node's place (private domain 218). The "node" sends one constant 7-joint
// torque every 1 ms tick (the command of t = 0 just before the start), then at t = 0.9 s two
// malformed commands: n_joints = 2 and a 17-joint claim. Checks: every state has n_joints = 7 and
// zeros past joint 7; the state at t = 0.8 s is what the config's own plant
// (SimulatedArm::make_slave, the same model) reaches under that torque, to 1e-9, and far from
// where the zero torque takes it (so the torque of every joint, joint 7 included, was applied);
// both malformed commands are refused as wrong_count (counted, logged with the announced and the
// expected count), never truncated or padded.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "teleop/config/config_loader.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/topic.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/node/arm_messages.hpp"
#include "teleop/node/node_qos.hpp"
#include "teleop/node/topics.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/runtime/experiment_clock.hpp"
#include "e2e_process.hpp"
#include "teleop_msgs.h"

namespace {

namespace fs = std::filesystem;
using teleop::e2e::sleep_to;
using teleop::e2e::spawn;
using teleop::e2e::wait_exit;
using teleop::runtime::stamp_ns;

constexpr int kDomain = 218;
constexpr const char* kPrefix = "e2e_driver_seven";
constexpr double kDt = 1e-3;
constexpr int kPandaJoints = 7;
constexpr std::uint64_t kCompareTick = 800, kMalformedTick = 900, kTicks = 1000;

/// The slave plant of `cfg` after `steps` periods of constant torque tau (what the driver runs).
teleop::ArmState plant_after(const teleop::ExperimentConfig& cfg, const teleop::JointVec& tau, std::uint64_t steps) {
  auto arm = teleop::SimulatedArm::make_slave(cfg);
  for (std::uint64_t k = 0; k < steps; ++k) {
    arm->write(tau);
    arm->advance(kDt);
  }
  return arm->read();
}

TEST(FakeArmDriver, SevenJointPandaStatesAndCommands) {
  const fs::path out = fs::path(TEST_WORK_DIR) / "runs" / "driver_seven_joints";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string config = std::string(TELEOP_SOURCE_DIR) + "/config/panda_sine.yaml";
  // No deadline safe action under a stall of this test's sender: the comparison needs every tick's torque.
  const std::vector<std::string> sets = {"dds.domain=" + std::to_string(kDomain), std::string("dds.topic_prefix=") + kPrefix,
                                         "run.window_s=0.5", "safety.driver_deadline_periods=2000"};
  const teleop::ExperimentConfig cfg = teleop::load_experiment_config(config, sets);
  ASSERT_EQ(teleop::node::wire_joints(cfg), kPandaJoints);
  const std::int64_t start = stamp_ns() + 2'500'000'000LL;
  const teleop::runtime::ExperimentClock clock(start);

  teleop::dds::Participant p(kDomain);
  const teleop::dds::Topic<teleop_msgs_ArmStateMsg> state_topic(
      p, teleop::node::arm_topic_name(kPrefix, "slave", teleop::node::kArmState), teleop_msgs_ArmStateMsg_desc);
  const teleop::dds::Topic<teleop_msgs_ArmCommand> command_topic(
      p, teleop::node::arm_topic_name(kPrefix, "slave", teleop::node::kArmCommand), teleop_msgs_ArmCommand_desc);
  std::mutex mu;
  std::map<std::uint64_t, teleop_msgs_ArmStateMsg> states;  // by seq (= tick + 1; 0: the initial state)
  teleop::dds::Reader<teleop_msgs_ArmStateMsg> reader(
      p, state_topic, teleop::node::arm_state_reader_qos(),
      [&](const teleop_msgs_ArmStateMsg& m, const dds_sample_info_t&) {
        std::lock_guard<std::mutex> lk(mu);
        states[m.seq] = m;
      });
  teleop::dds::Writer<teleop_msgs_ArmCommand> node(p, command_topic, teleop::node::arm_command_writer_qos());

  std::vector<std::string> args = {FAKE_ARM_DRIVER_EXE, "--config", config, "--side", "slave", "--duration",
                                   std::to_string(kTicks * kDt), "--out", out.string(), "--start-at-ns",
                                   std::to_string(start)};
  for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
  const pid_t pid = spawn(args, (out / "stderr.txt").string());
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(node.wait_for_match(1, std::chrono::seconds(10))) << "the driver's command reader did not match";
  ASSERT_TRUE(reader.wait_for_match(1, std::chrono::seconds(10)));

  // A torque of its own on every joint, within safety.slave.tau_max, joint 7 the largest relative to its limit.
  teleop::JointVec tau(kPandaJoints);
  for (int j = 0; j < kPandaJoints; ++j) tau(j) = 0.02 * (j + 1) * cfg.safety.slave.tau_max[static_cast<std::size_t>(j)];
  auto command = [&](std::uint64_t k, const teleop::JointVec& t, std::uint32_t n_joints) {
    teleop_msgs_ArmCommand m;
    teleop::node::fill_arm_command(m, k, stamp_ns(), static_cast<double>(k) * kDt, t);
    m.n_joints = n_joints;
    ASSERT_EQ(node.write(m, m.source_stamp_ns), DDS_RETCODE_OK);
  };
  sleep_to(clock, -0.005);  // the command of t = 0 is there when tick 0 starts
  command(0, tau, kPandaJoints);
  for (std::uint64_t k = 1; k < kTicks; ++k) {
    sleep_to(clock, static_cast<double>(k) * kDt);
    command(k, tau, kPandaJoints);
    if (k == kMalformedTick) {
      command(k, tau, 2);   // the 2-link's count: refused, not read as 2 of the 7 joints
      command(k, tau, 17);  // more joints than the arrays carry
    }
  }
  ASSERT_EQ(wait_exit(pid, std::chrono::seconds(20)), 0) << teleop::e2e::read_text((out / "stderr.txt").string());

  std::lock_guard<std::mutex> lk(mu);
  ASSERT_EQ(states.count(0), 1u) << "the initial state";
  ASSERT_EQ(states.count(kCompareTick), 1u) << "the state of t = " << kCompareTick * kDt;
  for (const auto& [seq, m] : states) {
    ASSERT_EQ(m.n_joints, static_cast<std::uint32_t>(kPandaJoints)) << "state " << seq;
    for (int j = kPandaJoints; j < teleop_msgs_MAX_JOINTS; ++j)
      ASSERT_TRUE(m.q[j] == 0.0 && m.qdot[j] == 0.0 && m.tau_ext[j] == 0.0) << "state " << seq << " entry " << j;
  }
  const teleop_msgs_ArmStateMsg& at = states[kCompareTick];
  EXPECT_NEAR(at.t_exp, kCompareTick * kDt, 1e-12);
  const teleop::ArmState want = plant_after(cfg, tau, kCompareTick);
  const teleop::ArmState free = plant_after(cfg, teleop::JointVec::Zero(kPandaJoints), kCompareTick);
  for (int j = 0; j < kPandaJoints; ++j) {
    EXPECT_NEAR(at.q[j], want.q(j), 1e-9) << "q[" << j << "]";
    EXPECT_NEAR(at.qdot[j], want.qdot(j), 1e-9) << "qdot[" << j << "]";
    EXPECT_NEAR(at.tau_ext[j], want.tau_interaction(j), 1e-9) << "tau_ext[" << j << "]";
  }
  // Not vacuous: the torque moved every joint away from where none would have taken it.
  for (int j = 0; j < kPandaJoints; ++j)
    EXPECT_GT(std::abs(want.q(j) - free.q(j)), 1e-6) << "joint " << j << ": the torque made no difference";

  std::ifstream f(out / "summary.json");
  ASSERT_TRUE(f) << "no driver summary";
  const nlohmann::json s = nlohmann::json::parse(f);
  EXPECT_EQ(s["commands"]["invalid_by_kind"]["wrong_count"], 2) << s["commands"].dump();
  EXPECT_EQ(s["commands"]["invalid"], 2);
  EXPECT_GE(s["commands"]["received"].get<int>(), static_cast<int>(kTicks) - 1);
  const std::string err = teleop::e2e::read_text((out / "stderr.txt").string());
  EXPECT_NE(err.find("wrong_count: 2 announced, 7 expected"), std::string::npos) << err;
}

}  // namespace
