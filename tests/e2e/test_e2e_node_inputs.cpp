// A real master_node process against this test in the channel_shaper's place (private domain 214):
// the test reads the node's raw q_m stream and writes the delayed theta_ext_hat stream, mixing
// valid samples with invalid ones (non-finite values, stamps in the future, before the start,
// theta_ext outside the estimator's box).
// Checks: every invalid sample is dropped and counted by kind, a burst is logged in a few lines,
// the valid ones are used (the master ends with the last estimate sent), one q_m per tick arrives.
// With controller.type tdpa (prefix e2e_inputs_tdpa): a falling E_s^in is refused, unless its
// stream ended (the end marker) in between.

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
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

constexpr int kDomain = 214;
constexpr const char* kPrefix = "e2e_inputs";

teleop_msgs_EnvEstimate estimate(std::int64_t stamp, double t_exp, double B, double K, double C) {
  static std::uint64_t seq = 0;  // increasing, as the shaper forwards the slave's
  teleop_msgs_EnvEstimate m{};
  m.seq = ++seq;
  m.source_stamp_ns = stamp;
  m.t_exp = t_exp;
  m.theta_ext[0] = B;
  m.theta_ext[1] = K;
  m.theta_ext[2] = C;
  return m;
}

TEST(MasterNodeInputs, InvalidSamplesAreDroppedCountedAndWarned) {
  const fs::path out = fs::path(TEST_WORK_DIR) / "runs" / "node_inputs";
  fs::remove_all(out);
  const std::int64_t start = stamp_ns() + 2'500'000'000LL;
  const double duration = 2.0;

  teleop::dds::Participant p(kDomain);
  teleop::dds::Topic<teleop_msgs_MasterState> raw(p, std::string(kPrefix) + "/master_state", teleop_msgs_MasterState_desc);
  teleop::dds::Topic<teleop_msgs_EnvEstimate> delayed(p, std::string(kPrefix) + "/env_estimate_delayed",
                                                      teleop_msgs_EnvEstimate_desc);
  std::atomic<std::uint64_t> q_m_received{0}, ends_received{0}, after_end{0};
  std::atomic<bool> q_m_ok{true};
  teleop::dds::Qos rq;
  rq.reliable().keep_all();
  teleop::dds::Reader<teleop_msgs_MasterState> reader(p, raw, rq, [&](const teleop_msgs_MasterState& m,
                                                                      const dds_sample_info_t& si) {
    if (ends_received.load() > 0) ++after_end;
    if (m.flags & teleop_msgs_FLAG_END_OF_STREAM) {  // the node's last message (issue 6 §2)
      ++ends_received;
      if (m.seq != 2000 || si.source_timestamp != m.source_stamp_ns) q_m_ok = false;
      return;
    }
    ++q_m_received;
    if (m.n_joints != 2 || si.source_timestamp != m.source_stamp_ns || !std::isfinite(m.q[0])) q_m_ok = false;
  });
  teleop::dds::Writer<teleop_msgs_EnvEstimate> writer(p, delayed, teleop::node::raw_writer_qos());

  const pid_t pid = spawn({MASTER_NODE_EXE, "--config", std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml",
                           "--set", "dds.domain=" + std::to_string(kDomain), "--set",
                           std::string("dds.topic_prefix=") + kPrefix, "--set", "run.window_s=1", "--duration",
                           std::to_string(duration), "--out", out.string(), "--start-at-ns", std::to_string(start)});
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(writer.wait_for_match(1, std::chrono::seconds(10))) << "master_node's reader did not match";
  ASSERT_TRUE(reader.wait_for_match(1, std::chrono::seconds(10))) << "master_node's writer did not match";

  // Wait for t = 0.3 s, then send: 20 valid estimates, and 10 invalid ones of three kinds.
  while (stamp_ns() < start + 300'000'000) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int valid = 0;
  auto t_now = [&] { return 1e-9 * static_cast<double>(stamp_ns() - start); };
  auto send = [&](const teleop_msgs_EnvEstimate& m) { ASSERT_EQ(writer.write(m, m.source_stamp_ns), DDS_RETCODE_OK); };
  for (int i = 0; i < 10; ++i) {
    const std::int64_t now = stamp_ns();
    send(estimate(now, t_now(), 3.0, 80.0 + i, -0.1));
    ++valid;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (int i = 0; i < 3; ++i) send(estimate(stamp_ns(), t_now(), nan, 80.0, 0.0));              // non_finite
  for (int i = 0; i < 3; ++i) send(estimate(stamp_ns() + 1'000'000'000LL, t_now(), 3, 80, 0));   // future stamp
  for (int i = 0; i < 2; ++i) send(estimate(stamp_ns(), t_now() + 1.0, 3, 80, 0));               // t_exp ahead
  for (int i = 0; i < 2; ++i) send(estimate(start - 1'000'000'000LL, -1.0, 3, 80, 0));              // before start
  send(estimate(stamp_ns(), t_now(), 3.0, 500.0, -0.1));  // K beyond estimator.max (200): out_of_range
  send(estimate(stamp_ns(), t_now(), -0.5, 80.0, -0.1));  // B below estimator.min (0)
  for (int i = 0; i < 10; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    send(estimate(stamp_ns(), t_now(), 4.5, 100.0, -0.2));  // the last valid one: [4.5, 100, -0.2]
    ++valid;
  }

  const int rc = wait_exit(pid, std::chrono::seconds(30));
  EXPECT_EQ(rc, 0);
  std::ifstream f(out / "summary.json");
  ASSERT_TRUE(f) << "no summary";
  const nlohmann::json s = nlohmann::json::parse(f);
  const auto& m = s["messages"];
  EXPECT_EQ(m["dropped_invalid"], 12);
  EXPECT_EQ(m["invalid_by_kind"]["out_of_range"], 2);
  EXPECT_EQ(m["invalid_by_kind"]["non_finite"], 3);
  EXPECT_EQ(m["invalid_by_kind"]["future_stamp"], 5);
  EXPECT_EQ(m["invalid_by_kind"]["bad_time"], 2);
  EXPECT_EQ(m["received"], valid);  // every valid sample arrived and was queued
  EXPECT_EQ(m["accepted"].get<int>() + m["dropped_stale"].get<int>() + m["dropped_duplicate"].get<int>(), valid);
  EXPECT_EQ(s["theta_ext_rx_final"], nlohmann::json({4.5, 100.0, -0.2}));  // the valid ones were used
  EXPECT_EQ(s["steps"], 2000);
  EXPECT_EQ(m["sent"], 2000);
  EXPECT_EQ(q_m_received.load(), 2000u);  // one q_m per tick reached the "shaper"
  EXPECT_TRUE(q_m_ok.load());
  EXPECT_EQ(ends_received.load(), 1u) << "the stream ends with one END_OF_STREAM message (seq 2000)";
  EXPECT_EQ(after_end.load(), 0u) << "nothing after it";
  EXPECT_EQ(s["stream"]["end_marker_sent"], true);
  EXPECT_TRUE(s["start"]["matched_before_start"].get<bool>());

  const std::string text = teleop::e2e::read_text((out / "node.log").string());
  EXPECT_NE(text.find("invalid samples on e2e_inputs/env_estimate_delayed: first dropped"), std::string::npos) << text;
  EXPECT_NE(text.find("non_finite: theta_ext[0] (B) = nan"), std::string::npos) << text;  // the first one, at once
  // One burst: the 12 invalid samples, sent within ~10 ms, give a first line and an end line, not twelve.
  EXPECT_LE(teleop::e2e::count_of(text, "invalid samples on"), 3u) << text;
  EXPECT_NE(text.find("drops stopped"), std::string::npos) << text;
}

// tdpa (issue 7): the slave's E_s^in never decreases within its stream (PortEnergy), so a newer
// sample with a lower energy is refused (non_monotone); a slave restarted behind the same channel
// writer (this test's) starts again from 0 after its stream's end marker, and is not refused.
TEST(MasterNodeInputs, AnEnergyThatFallsIsRefusedUnlessItsStreamEnded) {
  const fs::path out = fs::path(TEST_WORK_DIR) / "runs" / "node_inputs_tdpa";
  fs::remove_all(out);
  const std::int64_t start = stamp_ns() + 2'500'000'000LL;
  const std::string prefix = std::string(kPrefix) + "_tdpa";
  teleop::dds::Participant p(kDomain);
  teleop::dds::Topic<teleop_msgs_MasterState> raw(p, prefix + "/master_state", teleop_msgs_MasterState_desc);
  teleop::dds::Topic<teleop_msgs_SlaveState> delayed(p, prefix + "/slave_state_delayed", teleop_msgs_SlaveState_desc);
  teleop::dds::Qos rq;
  rq.reliable().keep_all();
  teleop::dds::Reader<teleop_msgs_MasterState> reader(p, raw, rq, [](const teleop_msgs_MasterState&, const dds_sample_info_t&) {});
  teleop::dds::Writer<teleop_msgs_SlaveState> writer(p, delayed, teleop::node::raw_writer_qos());
  const pid_t pid = spawn({MASTER_NODE_EXE, "--config", std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml",
                           "--set", "controller.type=tdpa", "--set", "dds.domain=" + std::to_string(kDomain), "--set",
                           "dds.topic_prefix=" + prefix, "--set", "run.window_s=1", "--duration", "2", "--out",
                           out.string(), "--start-at-ns", std::to_string(start)});
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(writer.wait_for_match(1, std::chrono::seconds(10))) << "master_node's reader did not match";
  ASSERT_TRUE(reader.wait_for_match(1, std::chrono::seconds(10))) << "master_node's writer did not match";
  while (stamp_ns() < start + 300'000'000) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  auto send = [&](double energy, std::uint32_t flags) {  // seq and t_exp as a slave's k and k dt
    teleop_msgs_SlaveState m{};
    m.source_stamp_ns = stamp_ns();
    m.t_exp = 1e-9 * static_cast<double>(m.source_stamp_ns - start);
    m.seq = static_cast<std::uint64_t>(std::llround(m.t_exp * 1000.0));
    m.flags = flags;
    m.n_joints = flags ? 0 : 2;
    for (int j = 0; j < (flags ? 0 : 2); ++j) m.energy[j] = energy + 0.5 * j;  // q, qdot, F_s: 0
    ASSERT_EQ(writer.write(m, m.source_stamp_ns), DDS_RETCODE_OK);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  };
  for (int i = 1; i <= 10; ++i) send(0.1 * i, 0);  // E_s^in up to 1.0 (1.5 on joint 2)
  for (int i = 0; i < 3; ++i) send(0.5, 0);          // lower, newer: refused
  send(1.0, 0);                                      // level again: passes
  send(0.0, teleop_msgs_FLAG_END_OF_STREAM);         // the slave's stream ends
  for (int i = 0; i < 10; ++i) send(0.01 * i, 0);    // a restarted slave: from 0, not refused

  EXPECT_EQ(wait_exit(pid, std::chrono::seconds(30)), 0);
  std::ifstream f(out / "summary.json");
  ASSERT_TRUE(f) << "no summary";
  const nlohmann::json s = nlohmann::json::parse(f);
  const auto& m = s["messages"];
  EXPECT_EQ(m["invalid_by_kind"]["non_monotone"], 3) << m.dump();
  EXPECT_EQ(m["dropped_invalid"], 3) << m.dump();
  EXPECT_EQ(m["monotone_reanchors"], 0) << m.dump();
  EXPECT_EQ(m["received"], 21) << m.dump();
  EXPECT_EQ(s["stream"]["ends"], 1) << s["stream"].dump();
  const std::string text = teleop::e2e::read_text((out / "node.log").string());
  EXPECT_NE(text.find("non_monotone: E_s_in[0] = 0.5, below 1 in the newest accepted sample"), std::string::npos) << text;
}

}  // namespace
