// examples/minimal_arm_driver (the plain-C driver a lab copies) against a real master_node and
// slave_node --arm external and against this test in the node's place (private domain 233: CYCLONEDDS_URI has
// config/cyclonedds/high_domains.xml appended). This test reads the command topic beside the driver.
//  * A whole run of each side, started 6 s ahead (the driver streams its state from its own start):
//    the node completes its ticks without a fault, the driver's states all accepted, the stand-in's
//    interaction torque recorded as tau_hum / tau_ext, the commands the driver got are finite,
//    within safety.<side>.tau_max and applied; the node's
//    exit puts the driver into its safe action within the deadline; SIGINT stops it (exit 0).
//  * kill -9 of the node: its writer stays matched for the 1 s lease, so only the driver's own
//    deadline catches it: the safe action within 20 periods (+ the driver's own period and a 0.3 s
//    margin for host stalls, well inside the lease) of the last command, and the reason "deadline"; SIGTERM stops it.
//  * Bad commands written by this test: non-finite, wrong n_joints, out of range, an older and a
//    repeated seq, a t_exp in the future and a seq far ahead of its t_exp are refused: the safe
//    action until a valid newer command.
//  * The driver with --safe-action zero_torque: a kill -9 of the node, then this test as the next
//    node with a refused command and a silence: the torque the driver applies, recovered from the
//    stand-in plant's published states (StateTap, applied_torque), is exactly zero on every joint
//    throughout each safe action, and the valid command itself once commands resume.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <regex>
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
#include "teleop/node/node_qos.hpp"
#include "teleop/node/topics.hpp"
#include "teleop/runtime/experiment_clock.hpp"
#include "e2e_process.hpp"
#include "teleop_msgs.h"

namespace {

namespace fs = std::filesystem;
using teleop::e2e::read_text;
using teleop::e2e::sleep_to;
using teleop::e2e::spawn;
using teleop::e2e::wait_exit;
using teleop::runtime::stamp_ns;

constexpr int kDomain = 233;
constexpr const char* kPrefix = "e2e_minimal_driver";
constexpr double kDt = 1e-3;
constexpr int kDeadlinePeriods = 20;
constexpr double kTauMax[2] = {100.0, 50.0};  // safety.master.tau_max = safety.slave.tau_max of config/case1_sine.yaml
constexpr double kSchedulingMarginS = 0.030;
// How late the driver's deadline may notice a node that has gone: a host stall of the driver's own
// loop delays its check (90 ms seen here after a kill), and 0.3 s still tells its deadline from the
// 1 s lease that would otherwise be what notices.
constexpr double kDeadlineStallMarginS = 0.300;

const std::string kConfig = std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml";

fs::path fresh_dir(const std::string& name) {
  const fs::path out = fs::path(TEST_WORK_DIR) / "runs" / "minimal_arm_driver" / name;
  fs::remove_all(out);
  fs::create_directories(out);
  return out;
}

// The driver for one side of case1_sine (its tau_max, damping, deadline: the driver's defaults are
// these, passed anyway as a lab would), its stand-in pushing with sin(pi t) N m (the operator on the
// master, the environment on the slave) so that the node's commands are not zero.
constexpr double kPush = 1.0;  // --stand-in-push
pid_t spawn_driver(std::int64_t start, const fs::path& out, const std::string& side = "master",
                   const std::string& safe_action = "hold_damped") {
  return spawn({MINIMAL_ARM_DRIVER_EXE, "--side", side, "--start-at-ns", std::to_string(start), "--domain",
                std::to_string(kDomain), "--prefix", kPrefix, "--rate", "1000", "--n", "2", "--tau-max", "100,50",
                "--damping", "5,1", "--deadline-periods", std::to_string(kDeadlinePeriods), "--safe-action",
                safe_action, "--stand-in-push", std::to_string(kPush)},
               (out / "driver_stderr.txt").string());
}

pid_t spawn_node(std::int64_t start, double duration, const fs::path& out, const std::string& side) {
  // The stand-in plant is case1's linear arm, which arc (a rigid arm's parameters) does not take: tdpa.
  // The node's own stop on a stale arm state waits 500 periods, as in e2e_runtime_external_arms: a
  // host stall of 20 ms on this VM (once in a few runs here: "SAFE STOP: arm_state_age = 20
  // periods") would end the whole run with exit 3. The driver's deadline under test stays 20
  // (its --deadline-periods).
  return spawn({side == "master" ? MASTER_NODE_EXE : SLAVE_NODE_EXE, "--config", kConfig, "--set", "safety.driver_deadline_periods=500", "--set",
                "arm.model=linear", "--set", "controller.type=tdpa", "--set",
                "dds.domain=" + std::to_string(kDomain), "--set", std::string("dds.topic_prefix=") + kPrefix, "--set",
                "run.window_s=1", "--out", (out / side).string(), "--start-at-ns", std::to_string(start),
                "--duration", std::to_string(duration), "--arm", "external", "--match-timeout", "5"},
               (out / (side + "_stderr.txt")).string());
}
pid_t spawn_master(std::int64_t start, double duration, const fs::path& out) { return spawn_node(start, duration, out, "master"); }

// The master's driver (with `safe_action`), then master_node against it for 10 s, killed with -9
// at 1.5 s: our own child, by pid, so no goodbye, and its writer stays matched for the lease.
// Returns the driver's pid (> 0), or 0 after a failed expectation.
pid_t driver_with_killed_master(const teleop::runtime::ExperimentClock& clock, std::int64_t start, const fs::path& out,
                                const std::string& safe_action) {
  const pid_t driver = spawn_driver(start, out, "master", safe_action);
  EXPECT_GT(driver, 0);
  const pid_t master = spawn_master(start, 10.0, out);
  EXPECT_GT(master, 0);
  if (driver <= 0 || master <= 0) return 0;
  sleep_to(clock, 1.5);
  kill(master, SIGKILL);
  EXPECT_EQ(wait_exit(master, std::chrono::seconds(5)), 128 + SIGKILL);
  return driver;
}

// The driver's lines "safe action ACTION at t=T s: REASON[ (newest command t_exp C s)]" (no
// newest command before the first one: C is NaN), of the action it was started with.
struct SafeActionLine {
  double t = std::numeric_limits<double>::quiet_NaN(), newest = std::numeric_limits<double>::quiet_NaN();
  std::string reason;
};
std::vector<SafeActionLine> safe_actions(const std::string& err, const std::string& action = "hold_damped") {
  const std::regex re("safe action " + action +
                      R"( at t=([-0-9.]+) s: ([a-z ]+)( \(newest command t_exp ([-0-9.]+) s\))?\n)");
  std::vector<SafeActionLine> v;
  for (auto it = std::sregex_iterator(err.begin(), err.end(), re); it != std::sregex_iterator(); ++it) {
    SafeActionLine l;
    l.t = std::stod((*it)[1]);
    l.reason = (*it)[2];
    if ((*it)[4].matched) l.newest = std::stod((*it)[4]);
    v.push_back(l);
  }
  return v;
}
// When the driver refused the command `seq` ("refused the command seq S (t_exp X s) at t=Y s"): Y.
std::optional<double> refused_at(const std::string& err, std::uint64_t seq) {
  const std::regex re("refused the command seq " + std::to_string(seq) + R"( \(t_exp [-0-9.]+ s\) at t=([-0-9.]+) s)");
  std::smatch m;
  if (!std::regex_search(err, m, re)) return std::nullopt;
  return std::stod(m[1]);
}
std::vector<double> resumes_of(const std::string& err) {
  static const std::regex re(R"(commands resumed at t=([-0-9.]+) s)");
  std::vector<double> v;
  for (auto it = std::sregex_iterator(err.begin(), err.end(), re); it != std::sregex_iterator(); ++it)
    v.push_back(std::stod((*it)[1]));
  return v;
}
// The entry for the command of t_exp `newest` (within half a period), if any.
std::optional<SafeActionLine> safe_action_after_command(const std::string& err, double newest) {
  for (const auto& l : safe_actions(err))
    if (std::abs(l.newest - newest) < 0.5 * kDt) return l;
  return std::nullopt;
}

// The safe action the driver entered after the node's last commands: the first line whose newest
// command lies within kLostAtKill periods of the last one the test's own reader saw. A kill -9 can
// land between the node's sends to its two readers, so the last command or two may reach the test
// and not the driver (seen: the test's last t_exp 1.500 s, the driver's 1.499 s).
constexpr int kLostAtKill = 5;
std::optional<SafeActionLine> safe_action_after_last_commands(const std::string& err, double t_last,
                                                              const std::string& action = "hold_damped") {
  for (const auto& l : safe_actions(err, action))
    if (l.newest > t_last - (kLostAtKill + 0.5) * kDt && l.newest < t_last + 0.5 * kDt) return l;
  return std::nullopt;
}

// The driver's last line: "stopped: commands accepted A, refused R, foreign F; ticks on a command T,
// in the safe action U".
std::vector<long> stop_counts(const std::string& err) {
  static const std::regex re(
      R"(stopped: commands accepted (\d+), refused (\d+), foreign (\d+); ticks on a command (\d+), in the safe action (\d+))");
  std::smatch m;
  if (!std::regex_search(err, m, re)) return {};
  std::vector<long> v;
  for (std::size_t i = 1; i < m.size(); ++i) v.push_back(std::stol(m[i]));
  return v;
}

// What is written on one of a side's arm topics, as the reader beside it sees it: the commands
// (the driver's reader, kArmCommand) or the driver's states (the node's reader, kArmState).
template <class Msg>
class Tap {
 public:
  Tap(const teleop::dds::Participant& p, const char* side, const char* kind, const dds_topic_descriptor_t& desc,
      const teleop::dds::Qos& qos)
      : topic_(p, teleop::node::arm_topic_name(kPrefix, side, kind), desc),
        reader_(p, topic_, qos, [this](const Msg& m, const dds_sample_info_t&) {
          std::lock_guard<std::mutex> lock(mu_);
          got_.push_back(m);
        }) {}
  std::vector<Msg> received() {
    std::lock_guard<std::mutex> lock(mu_);
    return got_;
  }

 private:
  teleop::dds::Topic<Msg> topic_;
  std::mutex mu_;
  std::vector<Msg> got_;
  teleop::dds::Reader<Msg> reader_;
};

struct CommandTap : Tap<teleop_msgs_ArmCommand> {
  explicit CommandTap(const teleop::dds::Participant& p, const char* side = "master")
      : Tap(p, side, teleop::node::kArmCommand, teleop_msgs_ArmCommand_desc, teleop::node::arm_command_reader_qos()) {}
  std::vector<teleop_msgs_ArmCommand> commands() { return received(); }
};

struct StateTap : Tap<teleop_msgs_ArmStateMsg> {
  explicit StateTap(const teleop::dds::Participant& p)
      : Tap(p, "master", teleop::node::kArmState, teleop_msgs_ArmStateMsg_desc, teleop::node::arm_state_reader_qos()) {}
  std::vector<teleop_msgs_ArmStateMsg> states() { return received(); }
};

// The torque the driver held on its master-side stand-in plant between two of its readings a and b
// (minimal_arm_driver.c, sdk_read_state: J qddot + B qdot = tau + tau_ext per joint, J = [4, 3],
// B = [2, 2], Euler steps of 0.1 ms up to each reading, tau_ext = push sin(pi t) from t = 0,
// updated at the end of each step). The plant is linear in tau, so tau = (qdot_b - free_b) / gain:
// free_b is qdot at b from qdot_a under tau = 0 (the push alone), gain the response to 1 N m.
// Exact up to rounding (~1e-13 N m here).
std::array<double, 2> applied_torque(const teleop_msgs_ArmStateMsg& a, const teleop_msgs_ArmStateMsg& b) {
  constexpr double kJ[2] = {4.0, 3.0}, kB[2] = {2.0, 2.0}, kH = 1e-4, kPi = 3.14159265358979;  // the stand-in's
  const long steps = std::lround((b.t_exp - a.t_exp) / kH);
  std::array<double, 2> tau{};
  for (int j = 0; j < 2; ++j) {
    double free = a.qdot[j], gain = 0.0, ext = a.tau_ext[j];
    for (long i = 0; i < steps; ++i) {
      free += kH * (ext - kB[j] * free) / kJ[j];
      gain += kH * (1.0 - kB[j] * gain) / kJ[j];
      const double t1 = a.t_exp + static_cast<double>(i + 1) * kH;
      ext = t1 > 0.0 ? kPush * std::sin(kPi * t1) : 0.0;
    }
    tau[static_cast<std::size_t>(j)] = (b.qdot[j] - free) / gain;
  }
  return tau;
}

// The node of `side` runs a whole experiment against the driver; its exit brings the driver's safe action.
void whole_run(const std::string& side) {
  const fs::path out = fresh_dir("whole_run_" + side);
  // 6 s ahead: the driver streams its state from its own start, and before the node drained it
  // while waiting for the start, 4096 states (4.1 s) filled its inbox and tick 0 found a state
  // 1.9 s old (a stale_state safe stop at t = 0, exit 3).
  const std::int64_t start = stamp_ns() + 6'000'000'000LL;
  teleop::dds::Participant p(kDomain);
  CommandTap tap(p, side.c_str());
  const pid_t driver = spawn_driver(start, out, side);
  ASSERT_GT(driver, 0);
  const double duration = 3.0;
  const pid_t node = spawn_node(start, duration, out, side);
  ASSERT_GT(node, 0);
  const int node_rc = wait_exit(node, std::chrono::seconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the driver sees the node leave
  kill(driver, SIGINT);  // our own child, by pid
  const int driver_rc = wait_exit(driver, std::chrono::seconds(5));
  const std::string node_err = read_text((out / (side + "_stderr.txt")).string());
  const std::string err = read_text((out / "driver_stderr.txt").string());
  EXPECT_EQ(node_rc, 0) << node_err;
  EXPECT_EQ(driver_rc, 0) << err;

  std::ifstream f(out / side / "summary.json");
  ASSERT_TRUE(f) << "no " << side << " summary\n" << node_err;
  const nlohmann::json s = nlohmann::json::parse(f);
  const auto ticks = static_cast<std::uint64_t>(std::llround(duration / kDt));
  EXPECT_EQ(s["diverged"], false);
  EXPECT_EQ(s["timing"]["ticks"], ticks);
  EXPECT_EQ(s["safety"]["transitions"].size(), 0u) << s["safety"].dump(2);  // no safe stop, no fault
  const auto& arm = s["arm_link"];
  EXPECT_EQ(arm["states_invalid"], 0) << arm.dump(2);
  EXPECT_GE(arm["states_received"].get<std::uint64_t>(), ticks - 50) << arm.dump(2);
  EXPECT_EQ(arm["ticks_past_deadline"], 0) << arm.dump(2);
  EXPECT_EQ(arm["commands_sent"], ticks) << arm.dump(2);

  // What the driver was sent: every command finite, of 2 joints, within tau_max, and not all zero
  // (the node closed the loop on the stand-in arm started off its q0).
  const std::vector<teleop_msgs_ArmCommand> cmds = tap.commands();
  EXPECT_GE(cmds.size(), ticks - 50);
  double max_abs = 0.0;
  for (const auto& c : cmds) {
    ASSERT_EQ(c.n_joints, 2u);
    for (int j = 0; j < 2; ++j) {
      ASSERT_TRUE(std::isfinite(c.tau[j])) << "seq " << c.seq;
      ASSERT_LE(std::abs(c.tau[j]), kTauMax[j]) << "seq " << c.seq;
      max_abs = std::max(max_abs, std::abs(c.tau[j]));
    }
  }
  EXPECT_GT(max_abs, 0.1);
  // ... and what it accepted: nearly all of them, none refused or from another writer.
  const std::vector<long> n = stop_counts(err);
  ASSERT_EQ(n.size(), 5u) << err;
  EXPECT_GE(n[0], static_cast<long>(ticks) - 50) << err;
  EXPECT_LE(n[0], static_cast<long>(ticks)) << err;
  EXPECT_EQ(n[1], 0) << err;
  EXPECT_EQ(n[2], 0) << err;
  // Ticks on a command: all but those a host stall pushed past the deadline (this VM stalls for
  // tens of ms; 2945 of 3000 seen), each such entry checked below to be a deadline, not a refusal.
  EXPECT_GE(n[3], static_cast<long>(ticks) * 9 / 10) << err;
  // The state's tau_ext reached the node (as tau_hum on the master): the stand-in's sin(pi t) at
  // t = 0.5 s, 1.5 s.
  std::ifstream tel(out / side / "telemetry.csv");
  std::string header, line;
  ASSERT_TRUE(std::getline(tel, header));
  int checked = 0;
  while (std::getline(tel, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    std::stringstream hs(header);
    int col = 0, t_col = -1, hum_col = -1;
    for (std::string h; std::getline(hs, h, ','); ++col) {
      if (h == "t") t_col = col;
      if (h == (side == "master" ? "tau_hum_1" : "tau_ext_1")) hum_col = col;  // the measured interaction
    }
    ASSERT_GE(hum_col, 0) << header;
    const double t = std::stod(cells.at(t_col));
    if (std::abs(t - 0.5) < 1e-9 || std::abs(t - 1.5) < 1e-9) {
      EXPECT_NEAR(std::stod(cells.at(hum_col)), std::sin(M_PI * t), 0.01) << line;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2);

  // While the node ran, the safe action only for a deadline (a host stall of 20 ms or more, which
  // this shared VM has: it held the arm until commands resumed), never for a refusal; the node's
  // exit: the safe action within the deadline of its last command.
  ASSERT_FALSE(cmds.empty());
  const double t_last = cmds.back().t_exp;
  for (const auto& l : safe_actions(err)) {
    if (l.t > 0.0 && l.t < t_last) {
      EXPECT_EQ(l.reason, "deadline") << err;
    }
  }
  const auto sa = safe_action_after_command(err, t_last);
  ASSERT_TRUE(sa) << "no safe action after the last command (t_exp " << t_last << ")\n" << err;
  EXPECT_GT(sa->t, t_last) << err;
  EXPECT_LE(sa->t - t_last, (kDeadlinePeriods + 1) * kDt + kDeadlineStallMarginS) << err;
}

TEST(MinimalArmDriver, MasterNodeRunsItsTicksAgainstItAndItsExitBringsTheSafeAction) { whole_run("master"); }

// The slave side: the stand-in's push acts against the arm as the environment's torque (2.7) and
// reaches the node as tau_ext.
TEST(MinimalArmDriver, SlaveNodeRunsItsTicksAgainstItAndItsExitBringsTheSafeAction) { whole_run("slave"); }

TEST(MinimalArmDriver, AKilledNodeIsCaughtByTheDriversDeadline) {
  const fs::path out = fresh_dir("node_killed");
  const std::int64_t start = stamp_ns() + 3'000'000'000LL;
  const teleop::runtime::ExperimentClock clock(start);
  teleop::dds::Participant p(kDomain);
  CommandTap tap(p);
  const pid_t driver = driver_with_killed_master(clock, start, out, "hold_damped");
  ASSERT_GT(driver, 0);
  sleep_to(clock, 3.0);  // past the lease (1 s): the driver also sees the node gone
  kill(driver, SIGTERM);
  const int driver_rc = wait_exit(driver, std::chrono::seconds(5));
  const std::string err = read_text((out / "driver_stderr.txt").string());
  EXPECT_EQ(driver_rc, 0) << err;

  const std::vector<teleop_msgs_ArmCommand> cmds = tap.commands();
  ASSERT_FALSE(cmds.empty());
  const double t_last = cmds.back().t_exp;
  EXPECT_GT(t_last, 1.4);
  const auto sa = safe_action_after_last_commands(err, t_last);
  ASSERT_TRUE(sa) << "no safe action after the last command (t_exp " << t_last << ")\n" << err;
  EXPECT_EQ(sa->reason, "deadline") << err;
  EXPECT_GE(sa->t - sa->newest, kDeadlinePeriods * kDt) << err;
  EXPECT_LE(sa->t - sa->newest, (kDeadlinePeriods + 1) * kDt + kDeadlineStallMarginS)
      << "entered " << sa->t - sa->newest << " s after the last command\n" << err;
  const std::vector<long> n = stop_counts(err);
  ASSERT_EQ(n.size(), 5u) << err;
  EXPECT_EQ(n[1], 0) << err;
}

// zero_torque (safety.driver_safe_action: a real arm whose own controller holds it against gravity):
// a kill -9 of master_node, then this test as the next node (once the lease has told the driver the
// killed one is gone) with one refused command among valid ones, then silence. Throughout every safe
// action (before the first command, the kill's deadline and the lease's "node gone", the refusal,
// the silence's deadline) the torque the driver applies is exactly zero on every joint, and between
// them the valid command's own torque: recovered from the stand-in plant's states
// (applied_torque), within 1e-9 N m, where hold_damped would apply -damping qdot (~0.1-1 N m here).
TEST(MinimalArmDriver, ZeroTorqueIsExactlyZeroOnEveryJointUntilAValidNewerCommand) {
  const fs::path out = fresh_dir("zero_torque");
  const std::int64_t start = stamp_ns() + 3'000'000'000LL;
  const teleop::runtime::ExperimentClock clock(start);
  teleop::dds::Participant p(kDomain);
  CommandTap tap(p);
  StateTap states(p);
  const pid_t driver = driver_with_killed_master(clock, start, out, "zero_torque");
  ASSERT_GT(driver, 0);
  const double t_node_last = [&] {
    const auto c = tap.commands();
    return c.empty() ? std::numeric_limits<double>::quiet_NaN() : c.back().t_exp;
  }();

  // The next node: this test, past the lease (1 s), when the driver has released the killed one.
  const teleop::dds::Topic<teleop_msgs_ArmCommand> topic(
      p, teleop::node::arm_topic_name(kPrefix, "master", teleop::node::kArmCommand), teleop_msgs_ArmCommand_desc);
  teleop::dds::Writer<teleop_msgs_ArmCommand> node(p, topic, teleop::node::arm_command_writer_qos());
  constexpr double kTau[2] = {0.3, -0.2};  // within tau_max, unlike what hold_damped or the plant would give
  auto command = [&](std::uint64_t seq, double t_exp, double tau0) {
    teleop_msgs_ArmCommand m{};
    m.seq = seq;
    m.t_exp = t_exp;
    m.n_joints = 2;
    m.tau[0] = tau0;
    m.tau[1] = kTau[1];
    m.source_stamp_ns = stamp_ns();
    ASSERT_EQ(node.write(m, m.source_stamp_ns), DDS_RETCODE_OK);
  };
  // Commands from t = 3.0 s to 3.6 s; at 3.3 s one out of range, then 15 periods without one
  // (fewer than the deadline's 20: only the refusal holds the safe action); then silence.
  for (std::uint64_t k = 3000; k <= 3600; ++k) {
    if (k > 3300 && k <= 3315) continue;
    sleep_to(clock, static_cast<double>(k) * kDt);
    command(k, static_cast<double>(k) * kDt, k == 3300 ? 1e3 : kTau[0]);
  }
  sleep_to(clock, 3.8);  // the silence's deadline at 3.62 s
  kill(driver, SIGTERM);
  const int driver_rc = wait_exit(driver, std::chrono::seconds(5));
  const std::string err = read_text((out / "driver_stderr.txt").string());
  EXPECT_EQ(driver_rc, 0) << err;

  // The kill: caught by the deadline, not before it, and before the lease told the driver the node
  // was gone (the reason). How soon after the deadline is AKilledNodeIsCaughtByTheDriversDeadline's
  // check; here a host stall after the kill (90 ms seen once) must not fail the torque's.
  ASSERT_TRUE(std::isfinite(t_node_last) && t_node_last > 1.4) << "the node's last command t_exp " << t_node_last;
  const auto sa = safe_action_after_last_commands(err, t_node_last, "zero_torque");
  ASSERT_TRUE(sa) << "no zero_torque safe action after the node's last command (t_exp " << t_node_last << ")\n" << err;
  EXPECT_EQ(sa->reason, "deadline") << err;
  EXPECT_GE(sa->t - sa->newest, kDeadlinePeriods * kDt) << err;
  EXPECT_EQ(safe_actions(err, "hold_damped").size(), 0u) << err;
  EXPECT_NE(err.find("refused the command seq 3300 (t_exp 3.300 s)"), std::string::npos) << err;
  const std::vector<long> n = stop_counts(err);
  ASSERT_EQ(n.size(), 5u) << err;
  EXPECT_EQ(n[1], 1) << err;
  EXPECT_EQ(n[2], 0) << err;

  // The driver's safe-action intervals [entry, resume) from its lines, in order.
  const std::vector<SafeActionLine> entries = safe_actions(err, "zero_torque");
  const std::vector<double> resumes = resumes_of(err);
  struct Interval {
    double from, to;
    bool safe;
  };
  std::vector<Interval> iv;
  {
    std::vector<std::pair<double, bool>> marks;  // (t, entering the safe action)
    for (const auto& l : entries) marks.push_back({l.t, true});
    for (double r : resumes) marks.push_back({r, false});
    std::sort(marks.begin(), marks.end());
    ASSERT_FALSE(marks.empty() || !marks.front().second) << err;  // the first line: no command yet
    for (std::size_t i = 0; i < marks.size(); ++i) {
      ASSERT_TRUE(i == 0 || marks[i].second != marks[i - 1].second) << "entries and resumes alternate\n" << err;
      iv.push_back({marks[i].first, i + 1 < marks.size() ? marks[i + 1].first : 1e9, marks[i].second});
    }
  }
  // The refusal brings the safe action in the period that took it, unless a stall of the driver
  // let the next valid command (3.316 s) arrive by then too: taken in the same period, it is newer.
  static const std::regex refused_at(R"(refused the command seq 3300 \(t_exp 3\.300 s\) at t=([-0-9.]+) s)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(err, m, refused_at)) << err;
  const double t_refused = std::stod(m[1]);
  double refusal_from = -1.0, refusal_to = -1.0;
  bool silence_seen = false;
  for (const auto& l : entries) {
    if (l.reason == "refused command" && std::abs(l.t - t_refused) < kDt) refusal_from = l.t;
    silence_seen = silence_seen || (l.reason == "deadline" && l.t >= 3.6 + kDeadlinePeriods * kDt);
  }
  for (double r : resumes)
    if (refusal_from >= 0.0 && r > refusal_from && refusal_to < 0.0) refusal_to = r;
  if (t_refused < 3.316 - kDt) {
    EXPECT_GE(refusal_from, 0.0) << "no safe action for the refusal at t=" << t_refused << "\n" << err;
  }
  EXPECT_TRUE(silence_seen) << err;

  // Each pair of consecutive readings (seq + 1: one period, one torque held, the one written at
  // the first reading's period) strictly inside an interval: the period of reading a begins
  // before a's t_exp + 1 period and after it, its torque is held until b. The lines print the
  // driver's clock to 0.1 ms; 0.2 ms of margin at each end.
  const std::vector<teleop_msgs_ArmStateMsg> st = states.states();
  int zero_pairs = 0, zero_pairs_kill = 0, zero_pairs_refusal = 0, zero_pairs_silence = 0, cmd_pairs = 0, node_pairs = 0;
  double zero_max = 0.0, cmd_err_max = 0.0, node_max = 0.0;
  constexpr double kMargin = 2e-4, kExact = 1e-9;
  int bad = 0;  // periods whose torque is not the one the driver should apply
  std::ostringstream first_bad;
  for (std::size_t i = 1; i < st.size(); ++i) {
    const auto& a = st[i - 1];
    const auto& b = st[i];
    if (b.seq != a.seq + 1) continue;  // a reading lost to the tap, or periods the driver skipped
    for (const auto& v : iv) {
      if (!(a.t_exp > v.from + kMargin && b.t_exp < v.to - kMargin)) continue;
      const std::array<double, 2> tau = applied_torque(a, b);
      if (v.safe) {
        ++zero_pairs;
        if (v.from >= 1.5 && v.from < 3.0) ++zero_pairs_kill;
        if (v.from == refusal_from) ++zero_pairs_refusal;
        if (v.from >= 3.6) ++zero_pairs_silence;
        zero_max = std::max({zero_max, std::abs(tau[0]), std::abs(tau[1])});
        if (std::max(std::abs(tau[0]), std::abs(tau[1])) > kExact && bad++ == 0)
          first_bad << "torque [" << tau[0] << ", " << tau[1] << "] N m applied in the safe action (entered at t="
                    << v.from << " s), reading t_exp " << a.t_exp << " s";
      } else if (v.from >= 3.0) {  // this test's commands
        ++cmd_pairs;
        const double e = std::max(std::abs(tau[0] - kTau[0]), std::abs(tau[1] - kTau[1]));
        cmd_err_max = std::max(cmd_err_max, e);
        if (e > kExact && bad++ == 0)
          first_bad << "torque [" << tau[0] << ", " << tau[1] << "] N m applied on the command [" << kTau[0] << ", "
                    << kTau[1] << "], reading t_exp " << a.t_exp << " s";
      } else {  // master_node's
        ++node_pairs;
        node_max = std::max({node_max, std::abs(tau[0]), std::abs(tau[1])});
      }
    }
  }
  std::printf("zero_torque: %d periods in the safe action (%d after the kill, %d in the refusal's, %d in the "
              "silence), |tau| max %.3g N m; %d on the test's command, error max %.3g N m; %d on master_node's "
              "commands, |tau| max %.3g N m; %zu readings\n",
              zero_pairs, zero_pairs_kill, zero_pairs_refusal, zero_pairs_silence, zero_max, cmd_pairs, cmd_err_max,
              node_pairs, node_max, st.size());
  // Counts, not timings: the kill's safe action lasts ~1.5 s (1500 periods), the refusal's 16, the
  // silence's ~180 until SIGTERM, the commands 0.6 s; a host stall costs a few tens.
  EXPECT_EQ(bad, 0) << "the first of them: " << first_bad.str();
  EXPECT_GE(zero_pairs_kill, 1000);
  if (refusal_to - refusal_from > 5 * kDt) {  // it held for periods the tap can have seen
    EXPECT_GE(zero_pairs_refusal, 1);
  }
  EXPECT_GE(zero_pairs_silence, 50);
  EXPECT_GE(cmd_pairs, 300);
  EXPECT_GE(node_pairs, 1000);
  EXPECT_GT(node_max, 0.01) << "the node's commands were seen as torques (the recovery is not vacuous)";
}

TEST(MinimalArmDriver, RefusesBadCommandsWithTheSafeActionUntilAValidNewerOne) {
  const fs::path out = fresh_dir("bad_commands");
  const std::int64_t start = stamp_ns() + 2'000'000'000LL;
  const teleop::runtime::ExperimentClock clock(start);
  teleop::dds::Participant p(kDomain);
  const teleop::dds::Topic<teleop_msgs_ArmCommand> topic(
      p, teleop::node::arm_topic_name(kPrefix, "master", teleop::node::kArmCommand), teleop_msgs_ArmCommand_desc);
  teleop::dds::Writer<teleop_msgs_ArmCommand> node(p, topic, teleop::node::arm_command_writer_qos());
  const pid_t driver = spawn_driver(start, out);
  ASSERT_GT(driver, 0);
  ASSERT_TRUE(node.wait_for_match(1, std::chrono::seconds(10))) << "the driver's command reader did not match";

  auto command = [&](std::uint64_t seq, double t_exp, std::uint32_t n_joints, double tau0) {
    teleop_msgs_ArmCommand m{};
    m.seq = seq;
    m.t_exp = t_exp;
    m.n_joints = n_joints;
    m.tau[0] = tau0;
    m.source_stamp_ns = stamp_ns();
    ASSERT_EQ(node.write(m, m.source_stamp_ns), DDS_RETCODE_OK);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // After each bad command 15 periods without one (fewer than the deadline's 20): the refusal holds
  // until a valid newer command arrives, so without the gap a driver tick run after both had arrived
  // (a host stall) would never apply the safe action. The gap is kept in real time too: after a stall
  // of this sender its late commands go out back to back, and without it the valid one after the gap
  // reached the driver in the same tick as the refused one (CI, stop 31: no safe action for the
  // refusal of seq 300, sent 25 ms late after a 31 ms stall).
  const std::vector<double> bad_at = {0.1, 0.2, 0.3, 0.35, 0.4, 0.45, 0.5};
  const std::vector<std::uint64_t> bad_seq = {100, 200, 300, 340, 400, 450, 10500};
  double not_before = -1.0;  // the next command no sooner than this (experiment time)
  for (std::uint64_t k = 0; k <= 600; ++k) {
    if (k > 100 && k % 50 > 0 && k % 50 <= 15 && k < 520) continue;
    sleep_to(clock, std::max(static_cast<double>(k) * kDt, not_before));
    if (k == 100) command(k, k * kDt, 2, nan);            // non_finite
    else if (k == 200) command(k, k * kDt, 3, 0.1);       // wrong_count
    else if (k == 300) command(k, k * kDt, 2, 1e3);       // out_of_range
    else if (k == 450) command(k, k * kDt + 0.5, 2, 0.1); // future_stamp: it would look fresh past the deadline
    else if (k == 500) command(k + 10000, k * kDt, 2, 0.1);  // seq_jump: taken, it would refuse every later one
    else command(k, k * kDt, 2, 0.1);
    if (k == 350) command(340, 0.340, 2, 0.1);            // an older seq (a replay)
    if (k == 400) command(400, 0.400, 2, 0.1);            // the same again
    if (k >= 100 && k <= 500 && k % 50 == 0) not_before = clock.now() + 16 * kDt;
  }
  ASSERT_EQ(node.wait_for_acks(std::chrono::seconds(1)), DDS_RETCODE_OK);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(driver, SIGTERM);
  const int rc = wait_exit(driver, std::chrono::seconds(5));
  const std::string err = read_text((out / "driver_stderr.txt").string());
  EXPECT_EQ(rc, 0) << err;
  EXPECT_NE(err.find("refused the command seq 100 (t_exp 0.100 s) at t="), std::string::npos) << err;
  EXPECT_NE(err.find("s: non_finite"), std::string::npos) << err;
  EXPECT_NE(err.find("refused the command seq 200"), std::string::npos) << err;
  EXPECT_NE(err.find("s: wrong_count"), std::string::npos) << err;
  EXPECT_NE(err.find("refused the command seq 300"), std::string::npos) << err;
  EXPECT_NE(err.find("s: out_of_range"), std::string::npos) << err;
  EXPECT_NE(err.find("refused the command seq 340 (t_exp 0.340 s) at t=0.35"), std::string::npos) << err;
  EXPECT_NE(err.find("refused the command seq 400 (t_exp 0.400 s) at t=0.40"), std::string::npos) << err;
  EXPECT_EQ(teleop::e2e::count_of(err, "s: old_seq"), 2u) << err;
  EXPECT_NE(err.find("refused the command seq 450 (t_exp 0.950 s)"), std::string::npos) << err;
  EXPECT_NE(err.find("s: future_stamp"), std::string::npos) << err;
  EXPECT_NE(err.find("refused the command seq 10500 (t_exp 0.500 s)"), std::string::npos) << err;
  EXPECT_NE(err.find("s: seq_jump"), std::string::npos) << err;
  // Each refusal: the safe action in the tick that refused it, then resumed at the next valid command
  // (16 periods later), counted from when the driver refused it (the command of t, normally at t).
  const std::vector<double> resumes = resumes_of(err);
  const std::vector<SafeActionLine> entries = safe_actions(err);
  for (std::size_t i = 0; i < bad_at.size(); ++i) {
    const std::optional<double> refused = refused_at(err, bad_seq[i]);
    ASSERT_TRUE(refused.has_value()) << "no refusal of seq " << bad_seq[i] << "\n" << err;
    EXPECT_GE(*refused, bad_at[i] - 0.5 * kDt) << "seq " << bad_seq[i] << " refused before it was sent\n" << err;
    const double t = *refused - kDt;  // its tick's time, printed to 1 ms
    const bool refused_then = std::any_of(entries.begin(), entries.end(), [&](const SafeActionLine& l) {
      return l.reason == "refused command" && l.t >= t && l.t <= t + kDt + kSchedulingMarginS;
    });
    // Or the driver was in the safe action already (a deadline after a stall of this sender), entered
    // in an earlier tick and not resumed since: the refusal keeps it (the driver says it once).
    const bool safe_already = std::any_of(entries.begin(), entries.end(), [&](const SafeActionLine& e) {
      return e.t < *refused - 0.6 * kDt &&
             std::none_of(resumes.begin(), resumes.end(), [&](double r) { return r > e.t && r <= *refused + 0.6 * kDt; });
    });
    EXPECT_TRUE(refused_then || safe_already) << "no safe action for the refusal at t=" << t << "\n" << err;
    const bool resumed_after = std::any_of(resumes.begin(), resumes.end(), [&](double r) {
      return r > t + 0.015 && r < t + 0.016 + kDt + kSchedulingMarginS;
    });
    EXPECT_TRUE(resumed_after) << "no resume after the refusal at t=" << t << "\n" << err;
  }
  const std::vector<long> n = stop_counts(err);
  ASSERT_EQ(n.size(), 5u) << err;
  EXPECT_EQ(n[1], 7) << err;
  EXPECT_EQ(n[2], 0) << err;
}

}  // namespace
