// fake_arm_driver's deadline (issue 6 §1), against this test in the slave node's place (private
// domain 222). The "node" commands every 1 ms tick until t = 0.5 s and then goes away (its writer
// is deleted, as when the node exits); a second "node" commands from t = 0.8 s, with one command
// beyond safety.slave.tau_max at t = 1.2 s, and goes away at t = 1.5 s right after a last command
// that is refused; a third "node" commands from t = 1.8 s. Checks: the driver enters its safe action
// 20 periods after the last command (experiment time), on the clock within 20 ms + a 30 ms scheduling
// margin (2 shared vCPUs), says so on stderr, lets the second node's writer lock once the first is
// gone, resumes, refuses the out-of-range command (counted, safe action, not clipped) and resumes
// again; and after the second node left refused, it lets the third one lock and resumes (it used to
// release the lock only after a deadline, so a node gone after a refusal locked the arm out for good).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/topic.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/node/arm_messages.hpp"
#include "teleop/node/node_qos.hpp"
#include "teleop/node/topics.hpp"
#include "teleop/runtime/experiment_clock.hpp"
#include "e2e_process.hpp"
#include "teleop_msgs.h"

namespace {

namespace fs = std::filesystem;
using teleop::e2e::sleep_to;
using teleop::e2e::spawn;
using teleop::e2e::wait_exit;
using teleop::runtime::stamp_ns;

constexpr int kDomain = 222;
constexpr const char* kPrefix = "e2e_driver_deadline";
constexpr double kDt = 1e-3;
constexpr double kSchedulingMarginS = 0.030;

TEST(FakeArmDriver, SafeActionWithinTheDeadlineAndRefusesOutOfRangeCommands) {
  const fs::path out = fs::path(TEST_WORK_DIR) / "runs" / "driver_deadline";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::int64_t start = stamp_ns() + 2'000'000'000LL;
  const teleop::runtime::ExperimentClock clock(start);

  teleop::dds::Participant p(kDomain);
  const teleop::dds::Topic<teleop_msgs_ArmStateMsg> state_topic(
      p, teleop::node::arm_topic_name(kPrefix, "slave", teleop::node::kArmState), teleop_msgs_ArmStateMsg_desc);
  const teleop::dds::Topic<teleop_msgs_ArmCommand> command_topic(
      p, teleop::node::arm_topic_name(kPrefix, "slave", teleop::node::kArmCommand), teleop_msgs_ArmCommand_desc);
  teleop::dds::Reader<teleop_msgs_ArmStateMsg> states(p, state_topic, teleop::node::arm_state_reader_qos());
  std::optional<teleop::dds::Writer<teleop_msgs_ArmCommand>> node;
  node.emplace(p, command_topic, teleop::node::arm_command_writer_qos());

  const pid_t pid = spawn({FAKE_ARM_DRIVER_EXE, "--config", std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml",
                           "--set", "dds.domain=" + std::to_string(kDomain), "--set",
                           std::string("dds.topic_prefix=") + kPrefix, "--side", "slave", "--duration", "2.2", "--set", "run.window_s=1",
                           "--out", out.string(), "--start-at-ns", std::to_string(start)},
                          (out / "stderr.txt").string());
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(node->wait_for_match(1, std::chrono::seconds(10))) << "the driver's command reader did not match";
  ASSERT_TRUE(states.wait_for_match(1, std::chrono::seconds(10)));

  auto command = [&](std::uint64_t k, double tau0) {
    teleop_msgs_ArmCommand m;
    teleop::node::fill_arm_command(m, k, stamp_ns(), static_cast<double>(k) * kDt, teleop::Vec<2>(tau0, 0.0));
    ASSERT_EQ(node->write(m, m.source_stamp_ns), DDS_RETCODE_OK);
  };
  std::uint64_t k = 0;
  for (; k <= 500; ++k) {  // the first node: t = 0 .. 0.5 s
    sleep_to(clock, static_cast<double>(k) * kDt);
    command(k, 0.1);
  }
  const double t_last = 0.5;
  node.reset();  // the node is gone
  node.emplace(p, command_topic, teleop::node::arm_command_writer_qos());
  ASSERT_TRUE(node->wait_for_match(1, std::chrono::seconds(2)));
  // The second node from t = 0.8 s; one command of 1e3 N m at t = 1.2 s, then none for 15 periods (fewer
  // than the 20 of the deadline): the refusal holds until a valid newer command arrives, so without the
  // gap a driver tick delayed past the next command's arrival (a host stall) would never see it.
  for (k = 800; k <= 1500; ++k) {
    if (k > 1200 && k <= 1215) continue;
    sleep_to(clock, static_cast<double>(k) * kDt);
    command(k, k == 1200 || k == 1500 ? 1e3 : 0.1);  // its last command is refused too
  }
  ASSERT_EQ(node->wait_for_acks(std::chrono::seconds(1)), DDS_RETCODE_OK);
  node.reset();  // the second node is gone, the arm in its safe action for the refusal
  node.emplace(p, command_topic, teleop::node::arm_command_writer_qos());
  ASSERT_TRUE(node->wait_for_match(1, std::chrono::seconds(2)));
  for (k = 1800; k < 2200; ++k) {  // the third node
    sleep_to(clock, static_cast<double>(k) * kDt);
    command(k, 0.1);
  }
  const int rc = wait_exit(pid, std::chrono::seconds(20));
  EXPECT_EQ(rc, 0);
  std::ifstream f(out / "summary.json");
  ASSERT_TRUE(f) << "no driver summary";
  const nlohmann::json s = nlohmann::json::parse(f);
  const auto& sa = s["safe_action"];
  EXPECT_EQ(sa["action"], "hold_damped");
  EXPECT_EQ(sa["deadline_periods"], 20);

  const nlohmann::json* deadline = nullptr;
  const nlohmann::json* refused = nullptr;
  for (const auto& e : sa["entries"]) {
    if (e["reason"] == "deadline" && std::abs(e["newest_command_t_s"].get<double>() - t_last) < 1e-9) deadline = &e;
    // The refusal of the command sent at 1.2 s: seen once it arrived (clock >= 1.2 s), at the driver's
    // tick then running, which is an earlier one when a host stall made that tick late (t_s 1.198 at
    // clock 1.2009 was seen here), so matched by the clock, within the scheduling margin.
    const double clock_t = e["clock_t_s"].get<double>();
    if (e["reason"] == "refused_command" && clock_t >= 1.2 - 1e-4 && clock_t <= 1.2 + kSchedulingMarginS) refused = &e;
  }
  ASSERT_NE(deadline, nullptr) << sa.dump(2);
  EXPECT_NEAR((*deadline)["t_s"].get<double>() - t_last, 20 * kDt, 0.25 * kDt);  // exactly 20 periods
  const double late = (*deadline)["clock_t_s"].get<double>() - t_last;
  EXPECT_GE(late, 20 * kDt);
  EXPECT_LE(late, 20 * kDt + kSchedulingMarginS) << "entered " << late << " s after the last command";
  ASSERT_NE(refused, nullptr) << sa.dump(2);
  // From 0.52 s until the second node's first command at 0.8 s (minus stalls of this test's sender).
  EXPECT_GE(sa["ticks_deadline"].get<int>(), 270);
  EXPECT_GE(sa["ticks_refused"].get<int>(), 1);
  EXPECT_GE(sa["resumes"].get<int>(), 2);
  EXPECT_GE(sa["resumes"].get<int>(), 3);
  EXPECT_EQ(s["commands"]["invalid_by_kind"]["out_of_range"], 2);
  EXPECT_EQ(s["commands"]["invalid_by_kind"]["foreign_writer"], 0);  // the second and third nodes were let in
  EXPECT_EQ(s["commands"]["writer_releases"], 2);

  const std::string err = teleop::e2e::read_text((out / "stderr.txt").string());
  EXPECT_NE(err.find("safe action hold_damped at t=0.520 s"), std::string::npos) << err;
  EXPECT_NE(err.find("commands resumed at t=0.8"), std::string::npos) << err;
  EXPECT_NE(err.find("commands resumed at t=1.8"), std::string::npos) << err;
  EXPECT_NE(err.find("out_of_range: tau[0] = 1000 outside [-100, 100]"), std::string::npos) << err;
}

}  // namespace
