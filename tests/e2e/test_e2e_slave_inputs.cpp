// A real slave_node process against this test in the channel_shaper's place (private domain 221):
// the test writes the delayed q_m stream with one writer (the "shaper") and a second writer (an
// intruder sending plausible values), and mixes in implausible samples: q_m = 1e6, a jump, a
// repeated seq, a lower seq with a newer stamp, a seq far ahead of its stamp (which, taken as the
// newest, would have made every later sample old_seq). Checks (issue 6 §1): each is dropped and counted
// by reason, the valid samples are used, none of the bad values ever shows in the telemetry's
// q_m_rx (logged every tick), and the drops are logged as bursts, not per sample. A sample accepted
// after refused ones does not step the slave's reference: its step is faded out over
// safety.ramp_s (ReferenceStepFade), as a master's arm that teleported would otherwise make it.

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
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
#include "teleop/runtime/experiment_clock.hpp"
#include "e2e_process.hpp"
#include "teleop_msgs.h"

namespace {

namespace fs = std::filesystem;
using teleop::e2e::spawn;
using teleop::e2e::wait_exit;
using teleop::runtime::stamp_ns;

constexpr int kDomain = 221;
constexpr const char* kPrefix = "e2e_slave_inputs";
constexpr double kValidMax = 0.02;  // every valid q_m sent is below this; every bad one above

teleop_msgs_MasterState q_m(std::uint64_t seq, std::int64_t stamp, double t_exp, double q0, double q1) {
  teleop_msgs_MasterState m{};
  m.seq = seq;
  m.source_stamp_ns = stamp;
  m.t_exp = t_exp;
  m.n_joints = 2;
  m.q[0] = q0;
  m.q[1] = q1;
  return m;
}

// The channel_shaper's place on topic prefix `prefix`: the delayed q_m writer, and a reader of the
// slave's output (the slave waits for one).
struct ShaperStandIn {
  explicit ShaperStandIn(const std::string& prefix)
      : p(kDomain),
        raw(p, prefix + "/env_estimate", teleop_msgs_EnvEstimate_desc),
        delayed(p, prefix + "/master_state_delayed", teleop_msgs_MasterState_desc),
        reader(p, raw, teleop::dds::Qos().reliable().keep_all()),
        shaper(p, delayed, teleop::node::raw_writer_qos()) {}
  teleop::dds::Participant p;
  teleop::dds::Topic<teleop_msgs_EnvEstimate> raw;
  teleop::dds::Topic<teleop_msgs_MasterState> delayed;
  teleop::dds::Reader<teleop_msgs_EnvEstimate> reader;
  teleop::dds::Writer<teleop_msgs_MasterState> shaper;
};

// slave_node on case1_sine with telemetry every tick, `duration` s from `start`, plus `sets`.
pid_t spawn_slave(const std::string& prefix, const fs::path& out, double duration, std::int64_t start,
                  const std::vector<std::string>& sets = {}) {
  std::vector<std::string> args = {SLAVE_NODE_EXE, "--config", std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml",
                                   "--set", "dds.domain=" + std::to_string(kDomain), "--set",
                                   "dds.topic_prefix=" + prefix, "--set", "run.window_s=1", "--set",
                                   "run.telemetry_rate_hz=1000", "--duration", std::to_string(duration), "--out",
                                   out.string(), "--start-at-ns", std::to_string(start)};
  for (const std::string& kv : sets) {
    args.push_back("--set");
    args.push_back(kv);
  }
  return spawn(args);
}

TEST(SlaveNodeInputs, ImplausibleAndForeignSamplesAreNeverUsed) {
  const fs::path out = fs::path(TEST_WORK_DIR) / "runs" / "slave_inputs";
  fs::remove_all(out);
  const std::int64_t start = stamp_ns() + 2'500'000'000LL;
  const double duration = 2.0;

  ShaperStandIn channel(kPrefix);
  teleop::dds::Writer<teleop_msgs_MasterState>& shaper = channel.shaper;
  teleop::dds::Reader<teleop_msgs_EnvEstimate>& reader = channel.reader;
  teleop::dds::Participant intruder_p(kDomain);  // another process, as an attacker would be
  teleop::dds::Topic<teleop_msgs_MasterState> delayed2(intruder_p, std::string(kPrefix) + "/master_state_delayed",
                                                       teleop_msgs_MasterState_desc);
  teleop::dds::Writer<teleop_msgs_MasterState> intruder(intruder_p, delayed2, teleop::node::raw_writer_qos());

  const pid_t pid = spawn_slave(kPrefix, out, duration, start);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(shaper.wait_for_match(1, std::chrono::seconds(10))) << "slave_node's reader did not match";
  ASSERT_TRUE(intruder.wait_for_match(1, std::chrono::seconds(10)));
  ASSERT_TRUE(reader.wait_for_match(1, std::chrono::seconds(10))) << "slave_node's writer did not match";

  while (stamp_ns() < start + 200'000'000) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  auto t_now = [&] { return 1e-9 * static_cast<double>(stamp_ns() - start); };
  auto send = [](teleop::dds::Writer<teleop_msgs_MasterState>& w, const teleop_msgs_MasterState& m) {
    ASSERT_EQ(w.write(m, m.source_stamp_ns), DDS_RETCODE_OK);
  };
  std::uint64_t seq = 100;
  int valid = 0;
  auto send_valid = [&](int i) {
    send(shaper, q_m(++seq, stamp_ns(), t_now(), 0.001 * (i % 10), -0.0005 * (i % 10)));
    ++valid;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  };
  for (int i = 0; i < 20; ++i) send_valid(i);
  // Each bad sample is followed by 30 ms without a valid one: had it been used, ~30 telemetry rows show it.
  auto pause = [] { std::this_thread::sleep_for(std::chrono::milliseconds(30)); };
  for (int i = 0; i < 3; ++i, pause()) send(shaper, q_m(++seq, stamp_ns(), t_now(), 1e6, 0.0));    // out_of_range
  send_valid(0);
  for (int i = 0; i < 3; ++i, pause()) send(shaper, q_m(++seq, stamp_ns(), t_now(), 0.5, 0.0));    // jump
  send_valid(1);
  for (int i = 0; i < 3; ++i, pause()) send(shaper, q_m(seq, stamp_ns(), t_now(), 0.04, 0.0));     // duplicate_seq
  for (int i = 0; i < 3; ++i, pause()) send(shaper, q_m(seq - 5, stamp_ns(), t_now(), 0.045, 0.0));  // old_seq
  send_valid(2);
  for (int i = 0; i < 3; ++i, pause())  // seq_jump: a billion periods ahead in 30 ms
    send(shaper, q_m(seq + 1'000'000'000 + static_cast<std::uint64_t>(i), stamp_ns(), t_now(), 0.035, 0.0));
  send_valid(3);
  for (int i = 0; i < 20; ++i) {  // plausible values from a second writer, with its own increasing seq
    send(intruder, q_m(1'000'000 + i, stamp_ns(), t_now(), 0.03, 0.03));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  for (int i = 0; i < 20; ++i) send_valid(i);
  send(shaper, q_m(++seq, stamp_ns(), t_now(), 0.012, -0.007));  // the last valid one
  ++valid;

  const int rc = wait_exit(pid, std::chrono::seconds(30));
  EXPECT_EQ(rc, 0);
  std::ifstream f(out / "summary.json");
  ASSERT_TRUE(f) << "no summary";
  const nlohmann::json s = nlohmann::json::parse(f);
  const auto& m = s["messages"];
  const auto& k = m["invalid_by_kind"];
  EXPECT_EQ(k["out_of_range"], 3);
  EXPECT_EQ(k["jump"], 3);
  EXPECT_EQ(k["duplicate_seq"], 3);
  EXPECT_EQ(k["old_seq"], 3);
  EXPECT_EQ(k["seq_jump"], 3);
  EXPECT_EQ(k["foreign_writer"], 20);
  EXPECT_EQ(m["dropped_invalid"], 35);
  EXPECT_EQ(m["received"], valid);
  EXPECT_EQ(m["writer_lock"]["locks"], 1);
  EXPECT_EQ(m["accepted"].get<int>() + m["dropped_stale"].get<int>() + m["dropped_duplicate"].get<int>(), valid);
  // The valid sample after each run of the stream's own refusals (not the intruder's): faded in.
  EXPECT_EQ(s["safety"]["reference_fades"]["after_refusal"], 4) << s["safety"].dump();

  // q_m_rx of every tick: only values the shaper sent validly, never 1e6, 0.5, 0.04, 0.045, 0.035 or 0.03.
  std::ifstream tf(out / "telemetry.csv");
  std::string header;
  ASSERT_TRUE(std::getline(tf, header));
  std::vector<int> cols;
  {
    std::stringstream hs(header);
    std::string name;
    for (int i = 0; std::getline(hs, name, ','); ++i)
      if (name.rfind("q_m_rx", 0) == 0) cols.push_back(i);
  }
  ASSERT_EQ(cols.size(), 2u) << header;
  int rows = 0, rows_with_q = 0;
  double last0 = std::nan("");
  for (std::string line; std::getline(tf, line); ++rows) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    for (int c : cols) {
      const double v = std::stod(cells.at(static_cast<std::size_t>(c)));
      if (std::isnan(v)) continue;  // before the first sample
      ++rows_with_q;
      EXPECT_LT(std::abs(v), kValidMax) << "row " << rows << ": " << line;
    }
    last0 = std::stod(cells.at(static_cast<std::size_t>(cols[0])));
  }
  EXPECT_GE(rows, 1900);  // one row per tick
  EXPECT_GT(rows_with_q, 2 * 1000);
  EXPECT_DOUBLE_EQ(last0, 0.012);  // the last valid sample is in use at the end

  const std::string log = teleop::e2e::read_text((out / "node.log").string());
  EXPECT_NE(log.find("first dropped"), std::string::npos) << log;
  EXPECT_NE(log.find("out_of_range: q_m[0] = 1e+06 outside [-2.9, 2.9]"), std::string::npos) << log;
  EXPECT_NE(log.find("seq_jump 3"), std::string::npos) << log;
  EXPECT_LE(teleop::e2e::count_of(log, "invalid samples on"), 10u) << log;  // bursts, not 35 lines
}

// The telemetry's columns whose names start with `prefix`, row by row.
std::vector<std::vector<double>> columns(const fs::path& csv, const std::string& prefix) {
  std::ifstream tf(csv);
  std::string header;
  std::vector<std::vector<double>> rows;
  if (!std::getline(tf, header)) return rows;
  std::vector<int> cols;
  std::stringstream hs(header);
  std::string name;
  for (int i = 0; std::getline(hs, name, ','); ++i)
    if (name.rfind(prefix, 0) == 0) cols.push_back(i);
  for (std::string line; std::getline(tf, line);) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    std::vector<double> row;
    for (int c : cols) row.push_back(std::stod(cells.at(static_cast<std::size_t>(c))));
    rows.push_back(row);
  }
  return rows;
}

// A master's q_m that moves 0.3 rad at once (an arm state that teleported): the slave refuses it as
// a jump until the bound, qdot_max x (time since the last accepted sample) + jump_margin_rad, has
// grown past 0.3 rad (~0.08 s), then accepts it. Before, that sample stepped the reference-filter
// input by 0.3 rad in one tick; now the reference moves at most 0.3 dt / ramp_s a tick.
TEST(SlaveNodeInputs, ASampleAcceptedAfterRefusedJumpsDoesNotStepTheReference) {
  const fs::path out = fs::path(TEST_WORK_DIR) / "runs" / "slave_inputs_fade";
  fs::remove_all(out);
  constexpr const char* kFadePrefix = "e2e_slave_fade";
  const std::int64_t start = stamp_ns() + 2'500'000'000LL;
  const double duration = 2.5, ramp_s = 0.5, step = 0.3;

  ShaperStandIn channel(kFadePrefix);
  teleop::dds::Writer<teleop_msgs_MasterState>& shaper = channel.shaper;
  teleop::dds::Reader<teleop_msgs_EnvEstimate>& reader = channel.reader;
  const pid_t pid = spawn_slave(kFadePrefix, out, duration, start, {"safety.ramp_s=0.5"});
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(shaper.wait_for_match(1, std::chrono::seconds(10))) << "slave_node's reader did not match";
  ASSERT_TRUE(reader.wait_for_match(1, std::chrono::seconds(10))) << "slave_node's writer did not match";
  while (stamp_ns() < start + 100'000'000) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  auto t_now = [&] { return 1e-9 * static_cast<double>(stamp_ns() - start); };
  std::uint64_t seq = 1;
  const double t_step = 0.6;
  for (double t = t_now(); t < duration - 0.1; t = t_now()) {  // a sample every 5 ms: 0, then 0.3 on joint 0
    const double q0 = t < t_step ? 0.0 : step;
    ASSERT_EQ(shaper.write(q_m(seq++, stamp_ns(), t, q0, 0.0), stamp_ns()), DDS_RETCODE_OK);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const int rc = wait_exit(pid, std::chrono::seconds(30));
  EXPECT_EQ(rc, 0);
  std::ifstream f(out / "summary.json");
  ASSERT_TRUE(f) << "no summary";
  const nlohmann::json s = nlohmann::json::parse(f);
  // ~0.08 s of 5 ms samples refused (a host stall while sending only makes the run shorter).
  EXPECT_GE(s["messages"]["invalid_by_kind"]["jump"].get<int>(), 5) << s["messages"].dump();
  const auto& fades = s["safety"]["reference_fades"];
  EXPECT_EQ(fades["after_refusal"], 1) << fades.dump();
  EXPECT_NEAR(fades["offset_max_rad"].get<double>(), step, 1e-12) << fades.dump();  // from 0 to 0.3 on joint 0
  EXPECT_GT(fades["last_t"].get<double>(), t_step) << fades.dump();
  const std::string log = teleop::e2e::read_text((out / "node.log").string());
  EXPECT_NE(log.find("1 received sample(s) taken with the step faded in over safety.ramp_s (1 in all, the last at t="),
            std::string::npos)
      << log;
  EXPECT_EQ(s["safety"]["state"], "normal");

  const auto rows = columns(out / "telemetry.csv", "q_m_rx");
  ASSERT_GE(rows.size(), 2000u);
  ASSERT_EQ(rows[0].size(), 2u);
  const double dt = 1e-3, bound = step * dt / ramp_s + 1e-9;  // the samples themselves do not move
  double max_move = 0.0;
  std::size_t moving = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (std::isnan(rows[i - 1][0]) || std::isnan(rows[i][0])) continue;  // before the first sample
    const double move = std::abs(rows[i][0] - rows[i - 1][0]);
    max_move = std::max(max_move, move);
    if (move > 0.0) ++moving;
  }
  EXPECT_LE(max_move, bound) << "the reference stepped";
  EXPECT_GE(moving, 400u);  // it did move, over ramp_s
  EXPECT_DOUBLE_EQ(rows.back()[0], step);  // the fade is over: the sample itself
}

}  // namespace
