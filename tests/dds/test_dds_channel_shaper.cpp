// Starts the real channel_shaper binary on a private domain, feeds both raw topics at 1 kHz
// and checks the delayed streams it republishes: a constant 0.2 s delay with 1 % loss, and
// Gilbert-Elliott loss with an outage (the same lost samples as the simulator's for the seed).
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "spawned_process.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/dds/dds.hpp"
#include "teleop/delay/delay_process.hpp"
#include "teleop/util/seed.hpp"
#include "teleop_msgs.h"

namespace fs = std::filesystem;
namespace tdds = teleop::dds;
using namespace std::chrono_literals;

namespace {

constexpr dds_domainid_t kDomain = TEST_DDS_DOMAIN;
constexpr double kDelay = 0.2;
constexpr double kLoss = 0.01;

using teleop::test::read_file;
using teleop::test::stamp_ns;
const char* const kDdsXml = teleop::test::kLoopbackDdsXml;

struct Received {
  std::uint64_t seq;
  std::int64_t stamp_ns, info_stamp_ns, recv_ns;
  double v0;
};

struct ShaperProcess : teleop::test::SpawnedProcess {
  ShaperProcess(const std::vector<std::string>& args, const std::string& log_path)
      : SpawnedProcess(CHANNEL_SHAPER_EXE, args, log_path) {}
};

class ChannelShaper : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(TEST_WORK_DIR) / (std::string("shaper_") + info->name() + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    xml_path_ = (dir_ / "dds.xml").string();
    std::ofstream(xml_path_) << kDdsXml;
    prefix_ = std::string("shaper_test/") + info->name();
    std::ofstream(dir_ / "exp.yaml") << "run:\n  name: shaper_test\n  duration_s: 60\n  rate_hz: 1000\n  seed: 11\n  window_s: 1\n"
                                     << "channel:\n"
                                     << "  forward: {process: constant, value_s: " << kDelay << ", loss: " << kLoss << "}\n"
                                     << "  backward: {process: constant, value_s: " << kDelay << ", loss: " << kLoss << "}\n"
                                     << "dds:\n  domain: " << kDomain << "\n  topic_prefix: " << prefix_ << "\n";
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);  // kept for inspection when a check failed
  }
  std::vector<std::string> shaper_args(std::int64_t start_ns, double duration_s) const {
    return {"--config", (dir_ / "exp.yaml").string(), "--out", (dir_ / "out").string(),
            "--start-at-ns", std::to_string(start_ns), "--duration", std::to_string(duration_s),
            "--grace", "0.5", "--dds-config", xml_path_};
  }
  fs::path dir_;
  std::string xml_path_, prefix_;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

/// The test's side of the raw topics: the domain, a participant and a reliable keep-all writer per
/// direction that blocks up to `max_blocking` on flow control.
struct RawFeed {
  RawFeed(const std::string& prefix, dds_duration_t max_blocking)
      : domain(kDomain, kDdsXml),
        pp(kDomain),
        raw_f(pp, prefix + "/master_state", teleop_msgs_MasterState_desc),
        raw_b(pp, prefix + "/env_estimate", teleop_msgs_EnvEstimate_desc),
        wf(pp, raw_f, qos(max_blocking)),
        wb(pp, raw_b, qos(max_blocking)) {}
  static tdds::Qos qos(dds_duration_t max_blocking) {
    tdds::Qos q;
    q.reliable(max_blocking).keep_all();
    return q;
  }
  tdds::Domain domain;
  tdds::Participant pp;
  tdds::Topic<teleop_msgs_MasterState> raw_f;
  tdds::Topic<teleop_msgs_EnvEstimate> raw_b;
  tdds::Writer<teleop_msgs_MasterState> wf;
  tdds::Writer<teleop_msgs_EnvEstimate> wb;
};

/// The rows of a shaper's delays.csv after its header, split into their 8 columns (the release
/// column, f[5], is empty for a lost sample).
std::vector<std::vector<std::string>> delay_rows(const fs::path& path) {
  std::ifstream csv(path);
  std::string line;
  std::vector<std::vector<std::string>> rows;
  if (!std::getline(csv, line)) {
    ADD_FAILURE() << path << " is empty";
    return rows;
  }
  EXPECT_EQ(line, "direction,seq,send_stamp,arrival,due,release,requested_delay,t_exp");
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (f.size() != 8 || (f[0] != "fwd" && f[0] != "bwd")) {
      ADD_FAILURE() << "bad delays.csv line: " << line;
      continue;
    }
    rows.push_back(std::move(f));
  }
  return rows;
}

}  // namespace

TEST_F(ChannelShaper, ConstantDelayWithLossBothDirections) {
  constexpr int kSamples = 2000;
  constexpr double kDuration = 6.0;  // discovery (< 1 s here) + 2 s of sending + delay + slack
  const std::int64_t start_ns = stamp_ns();
  ShaperProcess shaper(shaper_args(start_ns, kDuration), (dir_ / "shaper.log").string());
  ASSERT_TRUE(shaper.started());

  RawFeed feed(prefix_, DDS_MSECS(10));
  tdds::Participant& pp = feed.pp;
  tdds::Writer<teleop_msgs_MasterState>& wf = feed.wf;
  tdds::Writer<teleop_msgs_EnvEstimate>& wb = feed.wb;
  tdds::Topic<teleop_msgs_MasterState> del_f(pp, prefix_ + "/master_state_delayed", teleop_msgs_MasterState_desc);
  tdds::Topic<teleop_msgs_EnvEstimate> del_b(pp, prefix_ + "/env_estimate_delayed", teleop_msgs_EnvEstimate_desc);

  std::mutex mu;
  std::vector<Received> got_f, got_b;
  got_f.reserve(kSamples);
  got_b.reserve(kSamples);
  tdds::Qos rq;
  rq.reliable().keep_all();
  tdds::Reader<teleop_msgs_MasterState> rf(pp, del_f, rq, [&](const teleop_msgs_MasterState& m, const dds_sample_info_t& si) {
    const std::int64_t now = stamp_ns();
    std::lock_guard<std::mutex> lk(mu);
    got_f.push_back({m.seq, m.source_stamp_ns, si.source_timestamp, now, m.q[0]});
  });
  tdds::Reader<teleop_msgs_EnvEstimate> rb(pp, del_b, rq, [&](const teleop_msgs_EnvEstimate& m, const dds_sample_info_t& si) {
    const std::int64_t now = stamp_ns();
    std::lock_guard<std::mutex> lk(mu);
    got_b.push_back({m.seq, m.source_stamp_ns, si.source_timestamp, now, m.theta_ext[1]});
  });
  ASSERT_TRUE(wf.wait_for_match(1, 5s) && wb.wait_for_match(1, 5s) && rf.wait_for_match(1, 5s) &&
              rb.wait_for_match(1, 5s))
      << "shaper did not match; its log:\n" << read_file(dir_ / "shaper.log");

  // Publish at 1 kHz on absolute MONOTONIC deadlines; stamps are CLOCK_REALTIME (as the nodes do).
  int write_failures = 0;
  timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (int i = 0; i < kSamples; ++i) {
    const std::int64_t stamp = stamp_ns();
    teleop_msgs_MasterState m{};
    m.seq = static_cast<std::uint64_t>(i);
    m.source_stamp_ns = stamp;
    m.t_exp = (stamp - start_ns) * 1e-9;
    m.n_joints = 2;
    m.q[0] = 0.001 * i;
    m.q[1] = -1.0;
    teleop_msgs_EnvEstimate e{};
    e.seq = static_cast<std::uint64_t>(i);
    e.source_stamp_ns = stamp;
    e.t_exp = m.t_exp;
    e.theta_ext[0] = 4.5;
    e.theta_ext[1] = 100.0 + i;
    e.theta_ext[2] = -0.2;
    if (wf.write(m, stamp) != DDS_RETCODE_OK) ++write_failures;
    if (wb.write(e, stamp) != DDS_RETCODE_OK) ++write_failures;
    next.tv_nsec += 1000000;
    if (next.tv_nsec >= 1000000000) {
      next.tv_nsec -= 1000000000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }
  const double sent_until = (stamp_ns() - start_ns) * 1e-9;
  ASSERT_EQ(write_failures, 0);
  ASSERT_LT(sent_until + kDelay + 0.2, kDuration) << "sending took too long for the shaper's run time";

  const int rc = shaper.wait(std::chrono::milliseconds(static_cast<int>(kDuration * 1000) + 8000));
  ASSERT_EQ(rc, 0) << read_file(dir_ / "shaper.log");

  const auto summary = nlohmann::json::parse(read_file(dir_ / "out" / "summary.json"));
  EXPECT_EQ(summary["exit_reason"], "deadline");
  std::lock_guard<std::mutex> lk(mu);
  const std::pair<const char*, const std::vector<Received>*> dirs[] = {{"fwd", &got_f}, {"bwd", &got_b}};
  for (const auto& [name, got] : dirs) {
    SCOPED_TRACE(name);
    const auto& s = summary[name];
    const std::uint64_t lost = s["lost"];
    EXPECT_EQ(s["received"], static_cast<std::uint64_t>(kSamples));
    EXPECT_EQ(got->size() + lost, static_cast<std::size_t>(kSamples));  // sent = received + lost
    EXPECT_EQ(s["released"], got->size());
    EXPECT_EQ(s["in_flight_at_end"], 0u);
    EXPECT_EQ(s["overflow"], 0u);
    EXPECT_EQ(s["write_errors"], 0u);
    // 1 % of 2000: a binomial count far from 0 and from 100 (seeded, so reproducible).
    EXPECT_GT(lost, 0u);
    EXPECT_LT(lost, 60u);
    std::vector<double> delays;
    std::set<std::uint64_t> seen;
    for (std::size_t k = 0; k < got->size(); ++k) {
      const Received& r = (*got)[k];
      EXPECT_EQ(r.stamp_ns, r.info_stamp_ns) << "seq " << r.seq;  // republished with the source stamp
      const double d = (r.recv_ns - r.stamp_ns) * 1e-9;
      EXPECT_GE(d, kDelay - 1e-6) << "seq " << r.seq << " released early";
      delays.push_back(d);
      if (k > 0) {
        EXPECT_GT(r.seq, (*got)[k - 1].seq) << "out of order";
      }
      EXPECT_TRUE(seen.insert(r.seq).second);
      const double v0_expected = std::string(name) == "fwd" ? 0.001 * r.seq : 100.0 + r.seq;
      EXPECT_EQ(r.v0, v0_expected) << "payload changed, seq " << r.seq;
    }
    EXPECT_NEAR(median(delays), kDelay, 2e-3);
  }

  // delays.csv: one line per sample and direction; empty release exactly for the lost ones.
  std::map<std::string, std::set<std::uint64_t>> seqs;
  std::map<std::string, std::uint64_t> lost_lines;
  for (const auto& f : delay_rows(dir_ / "out" / "delays.csv")) {
    EXPECT_TRUE(seqs[f[0]].insert(std::stoull(f[1])).second) << "duplicate seq " << f[1];
    const double send = std::stod(f[2]), due = std::stod(f[4]), requested = std::stod(f[6]);
    const double t_exp = std::stod(f[7]);
    EXPECT_NEAR(requested, kDelay, 1e-12);
    EXPECT_NEAR(due, t_exp + kDelay, 1e-6);  // keyed by the nominal send time, as in the simulator
    EXPECT_NEAR(t_exp, send, 1e-6);          // this test stamps t_exp from the source stamp
    if (f[5].empty()) {
      ++lost_lines[f[0]];
    } else {
      EXPECT_GE(std::stod(f[5]), due) << "seq " << f[1];
    }
  }
  for (const char* name : {"fwd", "bwd"}) {
    EXPECT_EQ(seqs[name].size(), static_cast<std::size_t>(kSamples)) << name;
    EXPECT_EQ(lost_lines[name], summary[name]["lost"].get<std::uint64_t>()) << name;
  }
}

TEST_F(ChannelShaper, SigtermStopsItPromptlyAndWritesTheSummary) {
  const std::int64_t start_ns = stamp_ns();
  ShaperProcess shaper(shaper_args(start_ns, 60.0), (dir_ / "shaper.log").string());
  ASSERT_TRUE(shaper.started());
  tdds::Domain domain(kDomain, kDdsXml);
  tdds::Participant pp(kDomain);
  tdds::Topic<teleop_msgs_MasterState> raw_f(pp, prefix_ + "/master_state", teleop_msgs_MasterState_desc);
  tdds::Writer<teleop_msgs_MasterState> wf(pp, raw_f);
  ASSERT_TRUE(wf.wait_for_match(1, 5s)) << read_file(dir_ / "shaper.log");  // the shaper is up
  teleop_msgs_MasterState m{};
  m.n_joints = 2;
  m.source_stamp_ns = stamp_ns();
  m.t_exp = (m.source_stamp_ns - start_ns) * 1e-9;  // due 0.2 s from now, not from start_ns (discovery may take that)
  ASSERT_EQ(wf.write(m, m.source_stamp_ns), DDS_RETCODE_OK);
  std::this_thread::sleep_for(100ms);
  shaper.signal(SIGTERM);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(shaper.wait(5s), 0) << read_file(dir_ / "shaper.log");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s);
  // It deleted its participant: our writer sees the reader leave well before the 1 s lease
  // would expire (allow 500 ms for our receive thread to process the goodbye).
  const auto gone_by = std::chrono::steady_clock::now() + 500ms;
  while (wf.matched_count() > 0 && std::chrono::steady_clock::now() < gone_by) std::this_thread::sleep_for(1ms);
  EXPECT_EQ(wf.matched_count(), 0u);
  const auto summary = nlohmann::json::parse(read_file(dir_ / "out" / "summary.json"));
  EXPECT_EQ(summary["exit_reason"], "SIGTERM");
  EXPECT_EQ(summary["fwd"]["received"], 1u);
  EXPECT_EQ(summary["fwd"]["in_flight_at_end"], 1u);  // 0.2 s delay: still held when stopped
  EXPECT_GT(summary["process"]["vm_hwm_kb"].get<std::int64_t>(), 0);
}

TEST_F(ChannelShaper, BadCommandLineAndConfigGiveNonZeroExit) {
  {
    ShaperProcess p({"--config", (dir_ / "exp.yaml").string()}, (dir_ / "a.log").string());  // no --out
    EXPECT_EQ(p.wait(10s), 1);  // kExitUsage (teleop/exit_codes.hpp)
  }
  {
    ShaperProcess p({"--config", (dir_ / "exp.yaml").string(), "--out", (dir_ / "o").string(), "--set",
                     "channel.forward.loss=1.5"},
                    (dir_ / "b.log").string());
    EXPECT_EQ(p.wait(10s), 1);  // kExitUsage (teleop/exit_codes.hpp)
    EXPECT_NE(read_file(dir_ / "b.log").find("channel.forward.loss"), std::string::npos) << read_file(dir_ / "b.log");
  }
  {
    ShaperProcess p({"--config", (dir_ / "exp.yaml").string(), "--out", (dir_ / "o").string(), "--dds-config",
                     (dir_ / "missing.xml").string()},
                    (dir_ / "c.log").string());
    EXPECT_EQ(p.wait(10s), 1);  // kExitUsage (teleop/exit_codes.hpp)
    EXPECT_NE(read_file(dir_ / "c.log").find("--dds-config"), std::string::npos);
  }
}

TEST_F(ChannelShaper, GilbertElliottLossAndOutageLoseTheSimulatorsSamples) {
  // Bursty loss (mean burst 20 samples, 20 % average) and an outage of t_exp in [0.5, 0.8) both
  // ways. Samples carry the nominal t_exp = k * dt, as the nodes send them, so the shaper keys its
  // loss model exactly as the simulator does; its lost set must be the simulator's for this seed.
  std::ofstream(dir_ / "exp.yaml")
      << "run:\n  name: shaper_ge\n  duration_s: 60\n  rate_hz: 1000\n  seed: 23\n  window_s: 1\n"
      << "channel:\n"
      << "  forward: {process: constant, value_s: 0.05, loss_model: gilbert_elliott,\n"
      << "            ge: {p_good_to_bad: 0.0125, p_bad_to_good: 0.05, loss_good: 0.0, loss_bad: 1.0},\n"
      << "            outage: [[0.5, 0.8]]}\n"
      << "  backward: {process: constant, value_s: 0.05, loss_model: gilbert_elliott,\n"
      << "             ge: {p_good_to_bad: 0.0125, p_bad_to_good: 0.05, loss_good: 0.02, loss_bad: 0.9},\n"
      << "             outage: [[0.5, 0.8]]}\n"
      << "dds:\n  domain: " << kDomain << "\n  topic_prefix: " << prefix_ << "\n";
  const teleop::ExperimentConfig cfg = teleop::load_experiment_config((dir_ / "exp.yaml").string());
  constexpr int kSamples = 2000;
  constexpr double kDt = 1e-3, kDuration = 10.0;  // discovery + 2-3 s of sending + slack under load
  const std::int64_t start_ns = stamp_ns();
  ShaperProcess shaper(shaper_args(start_ns, kDuration), (dir_ / "shaper.log").string());
  ASSERT_TRUE(shaper.started());

  RawFeed feed(prefix_, DDS_SECS(1));  // t_exp is nominal: a write held up by flow control changes nothing
  auto& wf = feed.wf;
  auto& wb = feed.wb;
  ASSERT_TRUE(wf.wait_for_match(1, 5s) && wb.wait_for_match(1, 5s)) << read_file(dir_ / "shaper.log");
  for (int i = 0; i < kSamples; ++i) {
    const std::int64_t stamp = stamp_ns();
    teleop_msgs_MasterState m{};
    m.seq = static_cast<std::uint64_t>(i);
    m.source_stamp_ns = stamp;
    m.t_exp = i * kDt;
    m.n_joints = 2;
    teleop_msgs_EnvEstimate e{};
    e.seq = m.seq;
    e.source_stamp_ns = stamp;
    e.t_exp = m.t_exp;
    ASSERT_EQ(wf.write(m, stamp), DDS_RETCODE_OK);
    ASSERT_EQ(wb.write(e, stamp), DDS_RETCODE_OK);
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_EQ(shaper.wait(std::chrono::milliseconds(static_cast<int>(kDuration * 1000) + 8000)), 0)
      << read_file(dir_ / "shaper.log");

  // delays.csv: the lost set of each direction (empty release column).
  std::map<std::string, std::set<std::uint64_t>> lost, logged;
  for (const auto& f : delay_rows(dir_ / "out" / "delays.csv")) {
    logged[f[0]].insert(std::stoull(f[1]));
    if (f[5].empty()) lost[f[0]].insert(std::stoull(f[1]));
  }
  const auto summary = nlohmann::json::parse(read_file(dir_ / "out" / "summary.json"));
  const std::tuple<const char*, const teleop::DelayProcessConfig*, teleop::SeedStream> dirs[] = {
      {"fwd", &cfg.channel.forward, teleop::SeedStream::kForwardLoss},
      {"bwd", &cfg.channel.backward, teleop::SeedStream::kBackwardLoss}};
  for (const auto& [name, dcfg, stream] : dirs) {
    SCOPED_TRACE(name);
    // The simulator's channel: the same loss model, seed stream and nominal send times.
    teleop::LossModel sim = teleop::make_loss_model(*dcfg, teleop::derive_seed(cfg.run.seed, stream));
    std::set<std::uint64_t> sim_lost;
    for (int i = 0; i < kSamples; ++i)
      if (sim.lose(i * kDt)) sim_lost.insert(static_cast<std::uint64_t>(i));
    EXPECT_EQ(logged[name].size(), static_cast<std::size_t>(kSamples));
    EXPECT_EQ(lost[name], sim_lost);
    for (std::uint64_t k = 500; k < 800; ++k) EXPECT_EQ(lost[name].count(k), 1u) << "outage sample " << k;
    EXPECT_GT(sim_lost.size(), 300u + 100u);  // the outage and the bursts
    const auto& s = summary[name];
    EXPECT_EQ(s["loss_model"], "gilbert_elliott");
    EXPECT_EQ(s["lost"].get<std::uint64_t>(), sim.lost());
    EXPECT_EQ(s["lost_in_outage"].get<std::uint64_t>(), sim.lost_in_outage());
    EXPECT_DOUBLE_EQ(s["bad_state_fraction"].get<double>(), sim.bad_state_fraction());
  }
}

namespace {

/// One direction of a relay check: a raw writer and a reader of the delayed copy of message M. The
/// writer may block up to 1 s on flow control: the check is of fields, not timing, and a 10 ms bound
/// made a write time out (DDS_RETCODE_TIMEOUT) once in CI while the fuzz test loaded both cores.
template <class M>
struct Hop {
  Hop(tdds::Participant& pp, const std::string& raw, const std::string& delayed, const dds_topic_descriptor_t& desc)
      : raw_t(pp, raw, desc), del_t(pp, delayed, desc), w(pp, raw_t, RawFeed::qos(DDS_SECS(1))),
        r(pp, del_t, RawFeed::qos(DDS_MSECS(10)), [this](const M& m, const dds_sample_info_t&) {
          std::lock_guard<std::mutex> lk(mu);
          got.push_back(m);
        }) {}
  tdds::Topic<M> raw_t, del_t;
  tdds::Writer<M> w;
  std::mutex mu;
  std::vector<M> got;
  tdds::Reader<M> r;
};

/// A message of seq i whose every per-joint array has its own values (value = field + i / 1000).
template <class M>
M numbered(std::uint64_t i, std::int64_t stamp, double t_exp, std::initializer_list<double (M::*)[teleop_msgs_MAX_JOINTS]> fields) {
  M m{};
  m.seq = i;
  m.source_stamp_ns = stamp;
  m.t_exp = t_exp;
  m.n_joints = 2;
  double f0 = 1.0;
  for (auto f : fields) {
    (m.*f)[0] = f0 + 1e-3 * static_cast<double>(i);
    (m.*f)[1] = -f0 - 1e-3 * static_cast<double>(i);
    f0 += 1.0;
  }
  return m;
}

}  // namespace

// The comparison controllers' wire types (issue 7): with controller.type tdpa the shaper relays
// MasterState forward and SlaveState back, with wave WaveVariable both ways, on their own topics,
// every field unchanged, and forwards each stream's END_OF_STREAM marker after its samples.
TEST_F(ChannelShaper, RelaysEveryFieldOfTheComparisonControllersWireTypes) {
  using MS = teleop_msgs_MasterState;
  using SS = teleop_msgs_SlaveState;
  using WV = teleop_msgs_WaveVariable;
  constexpr int kSamples = 50;
  for (const std::string type : {"tdpa", "wave"}) {
    SCOPED_TRACE(type);
    const std::string prefix = prefix_ + "_" + type;
    std::ofstream(dir_ / "exp.yaml") << "run:\n  name: shaper_test\n  duration_s: 60\n  rate_hz: 1000\n  seed: 11\n  window_s: 1\n"
                                     << "controller:\n  type: " << type << "\n"
                                     << "channel:\n  forward: {process: constant, value_s: 0.05}\n"
                                     << "  backward: {process: constant, value_s: 0.05}\n"
                                     << "dds:\n  domain: " << kDomain << "\n  topic_prefix: " << prefix << "\n";
    fs::remove_all(dir_ / "out");
    const std::int64_t start_ns = stamp_ns();
    constexpr double kDuration = 3.0;
    ShaperProcess shaper(shaper_args(start_ns, kDuration), (dir_ / ("shaper_" + type + ".log")).string());
    ASSERT_TRUE(shaper.started());
    tdds::Domain domain(kDomain, kDdsXml);
    tdds::Participant pp(kDomain);
    auto run = [&](auto& fwd, auto& bwd, auto make_f, auto make_b) {
      ASSERT_TRUE(fwd.w.wait_for_match(1, 5s) && bwd.w.wait_for_match(1, 5s) && fwd.r.wait_for_match(1, 5s) &&
                  bwd.r.wait_for_match(1, 5s))
          << read_file(dir_ / ("shaper_" + type + ".log"));
      for (int i = 0; i < kSamples; ++i) {
        const std::int64_t stamp = stamp_ns();
        const double t = (stamp - start_ns) * 1e-9;
        ASSERT_EQ(fwd.w.write(make_f(i, stamp, t), stamp), DDS_RETCODE_OK);
        ASSERT_EQ(bwd.w.write(make_b(i, stamp, t), stamp), DDS_RETCODE_OK);
        std::this_thread::sleep_for(1ms);
      }
      auto end = [&](auto& hop) {
        using M = std::decay_t<decltype(hop.got.front())>;
        M m{};
        m.seq = kSamples;
        m.source_stamp_ns = stamp_ns();
        m.t_exp = (m.source_stamp_ns - start_ns) * 1e-9;
        m.flags = teleop_msgs_FLAG_END_OF_STREAM;
        ASSERT_EQ(hop.w.write(m, m.source_stamp_ns), DDS_RETCODE_OK);
      };
      end(fwd);
      end(bwd);
      ASSERT_EQ(shaper.wait(std::chrono::milliseconds(static_cast<int>(kDuration * 1000) + 8000)), 0);
      auto check = [&](auto& hop, auto make) {
        std::lock_guard<std::mutex> lk(hop.mu);
        ASSERT_EQ(hop.got.size(), static_cast<std::size_t>(kSamples + 1));
        for (int i = 0; i < kSamples; ++i) {
          auto want = make(i, hop.got[i].source_stamp_ns, hop.got[i].t_exp);
          EXPECT_EQ(std::memcmp(&want, &hop.got[i], sizeof want), 0) << "sample " << i << " changed on the way";
        }
        EXPECT_EQ(hop.got.back().flags, teleop_msgs_FLAG_END_OF_STREAM);
        EXPECT_EQ(hop.got.back().seq, static_cast<std::uint64_t>(kSamples));
      };
      check(fwd, make_f);
      check(bwd, make_b);
      const auto summary = nlohmann::json::parse(read_file(dir_ / "out" / "summary.json"));
      EXPECT_EQ(summary["topics"]["fwd"]["raw"], fwd.raw_t.name());
      EXPECT_EQ(summary["topics"]["bwd"]["delayed"], bwd.del_t.name());
      for (const char* d : {"fwd", "bwd"}) {
        EXPECT_EQ(summary[d]["received"], kSamples) << d;
        EXPECT_EQ(summary[d]["released"], kSamples) << d;
        EXPECT_EQ(summary[d]["malformed"], 0) << d;
      }
    };
    if (type == "tdpa") {
      Hop<MS> fwd(pp, prefix + "/master_state", prefix + "/master_state_delayed", teleop_msgs_MasterState_desc);
      Hop<SS> bwd(pp, prefix + "/slave_state", prefix + "/slave_state_delayed", teleop_msgs_SlaveState_desc);
      run(fwd, bwd, [](int i, std::int64_t s, double t) { return numbered<MS>(i, s, t, {&MS::q, &MS::qdot, &MS::energy}); },
          [](int i, std::int64_t s, double t) {
            return numbered<SS>(i, s, t, {&SS::q, &SS::qdot, &SS::effort, &SS::energy});
          });
    } else {
      Hop<WV> fwd(pp, prefix + "/wave_fwd", prefix + "/wave_fwd_delayed", teleop_msgs_WaveVariable_desc);
      Hop<WV> bwd(pp, prefix + "/wave_bwd", prefix + "/wave_bwd_delayed", teleop_msgs_WaveVariable_desc);
      run(fwd, bwd, [](int i, std::int64_t s, double t) { return numbered<WV>(i, s, t, {&WV::w, &WV::q}); },
          [](int i, std::int64_t s, double t) { return numbered<WV>(i, s, t, {&WV::q, &WV::w}); });
    }
  }
}
