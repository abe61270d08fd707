// The end of a stream through the real channel_shaper (issue 6 §2): its END_OF_STREAM marker is
// released after every sample still in flight (constant 1 s delay: ~1 s after the writer ended)
// and survives 30 % loss; after kill -9 of the sender the shaper synthesises the marker, still
// behind the in-flight samples; a foreign raw writer is ignored (counted), and after the locked
// writer's end a new one (a restarted node) is locked. A sample whose time the shaper cannot key its
// delay by (t_exp ahead of its clock, or not finite) is dropped and counted, and the samples after
// it keep their delay; one whose t_exp regressed is keyed at the previous key, and delays.csv says
// so. Senders are stream_sender processes.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "spawned_process.hpp"
#include "teleop/dds/dds.hpp"
#include "teleop_msgs.h"

namespace fs = std::filesystem;
namespace tdds = teleop::dds;
using namespace std::chrono_literals;
using teleop::test::read_file;
using teleop::test::stamp_ns;
using teleop::test::SpawnedProcess;

namespace {

constexpr dds_domainid_t kDomain = TEST_DDS_DOMAIN;
constexpr double kDelay = 1.0;

struct Got {
  std::uint64_t seq;
  std::uint32_t flags;
  std::int64_t stamp_ns, recv_ns;
};

class ShaperStream : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(TEST_WORK_DIR) / (std::string("stream_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    xml_ = (dir_ / "dds.xml").string();
    std::ofstream(xml_) << teleop::test::kLoopbackDdsXml;
    setenv("CYCLONEDDS_URI", ("file://" + xml_).c_str(), 1);  // for the spawned senders
    prefix_ = std::string("stream_test/") + info->name();
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  /// Starts the shaper (constant kDelay forward, `loss`) and a reader of the delayed topic.
  void start(double loss, double duration_s) {
    start_ns_ = stamp_ns();
    std::ofstream(dir_ / "exp.yaml") << "run:\n  name: stream_test\n  duration_s: 60\n  rate_hz: 1000\n  seed: 5\n"
                                     << "channel:\n  forward: {process: constant, value_s: " << kDelay
                                     << ", loss: " << loss << "}\n  backward: {process: constant, value_s: 0.1}\n"
                                     << "dds:\n  domain: " << kDomain << "\n  topic_prefix: " << prefix_ << "\n";
    shaper_ = std::make_unique<SpawnedProcess>(
        CHANNEL_SHAPER_EXE,
        std::vector<std::string>{"--config", (dir_ / "exp.yaml").string(), "--out", (dir_ / "out").string(),
                                 "--start-at-ns", std::to_string(start_ns_), "--duration", std::to_string(duration_s),
                                 "--grace", "0.5", "--dds-config", xml_},
        (dir_ / "shaper.log").string());
    ASSERT_TRUE(shaper_->started());
    domain_ = std::make_unique<tdds::Domain>(kDomain, teleop::test::kLoopbackDdsXml);
    pp_ = std::make_unique<tdds::Participant>(kDomain);
    raw_ = std::make_unique<tdds::Topic<teleop_msgs_MasterState>>(*pp_, prefix_ + "/master_state",
                                                                  teleop_msgs_MasterState_desc);
    del_ = std::make_unique<tdds::Topic<teleop_msgs_MasterState>>(*pp_, prefix_ + "/master_state_delayed",
                                                                  teleop_msgs_MasterState_desc);
    tdds::Qos rq;
    rq.reliable().keep_all();
    reader_ = std::make_unique<tdds::Reader<teleop_msgs_MasterState>>(
        *pp_, *del_, rq, [this](const teleop_msgs_MasterState& m, const dds_sample_info_t&) {
          const std::int64_t now = stamp_ns();
          std::lock_guard<std::mutex> lk(mu_);
          got_.push_back({m.seq, m.flags, m.source_stamp_ns, now});
        });
    ASSERT_TRUE(reader_->wait_for_match(1, 10s)) << read_file(dir_ / "shaper.log");
  }
  std::unique_ptr<SpawnedProcess> sender(const std::string& name, long count, std::uint64_t seq0, const char* mode) {
    return std::make_unique<SpawnedProcess>(
        STREAM_SENDER_EXE,
        std::vector<std::string>{std::to_string(kDomain), prefix_, std::to_string(start_ns_), std::to_string(count),
                                 std::to_string(seq0), mode, (dir_ / (name + ".done")).string()},
        (dir_ / (name + ".log")).string());
  }
  bool wait_file(const std::string& name, std::chrono::seconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!fs::exists(dir_ / name))
      if (std::chrono::steady_clock::now() > end) return false;
      else std::this_thread::sleep_for(5ms);
    return true;
  }
  std::vector<Got> received() {
    std::lock_guard<std::mutex> lk(mu_);
    return got_;
  }
  bool wait_markers(std::size_t n, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto g = received();
      if (std::count_if(g.begin(), g.end(), [](const Got& x) { return x.flags & teleop_msgs_FLAG_END_OF_STREAM; }) >=
          static_cast<long>(n))
        return true;
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(10ms);
    }
  }
  nlohmann::json stop_shaper() {
    shaper_->signal(SIGTERM);
    EXPECT_EQ(shaper_->wait(10s), 0) << read_file(dir_ / "shaper.log");
    return nlohmann::json::parse(read_file(dir_ / "out" / "summary.json"));
  }

  fs::path dir_;
  std::string xml_, prefix_;
  std::int64_t start_ns_ = 0;
  std::unique_ptr<SpawnedProcess> shaper_;
  std::unique_ptr<tdds::Domain> domain_;
  std::unique_ptr<tdds::Participant> pp_;
  std::unique_ptr<tdds::Topic<teleop_msgs_MasterState>> raw_, del_;
  std::unique_ptr<tdds::Reader<teleop_msgs_MasterState>> reader_;
  std::mutex mu_;
  std::vector<Got> got_;
};

bool is_end(const Got& g) { return (g.flags & teleop_msgs_FLAG_END_OF_STREAM) != 0; }

}  // namespace

TEST_F(ShaperStream, EndMarkerFollowsTheInFlightSamplesAndIsNeverLost) {
  start(0.3, 20.0);
  auto s = sender("a", 500, 0, "end");
  ASSERT_TRUE(wait_file("a.done", 15s)) << read_file(dir_ / "a.log");
  ASSERT_EQ(s->wait(5s), 0) << read_file(dir_ / "a.log");
  ASSERT_TRUE(wait_markers(1, 5s)) << read_file(dir_ / "shaper.log");
  std::this_thread::sleep_for(200ms);  // nothing may follow it
  const auto g = received();
  const auto summary = stop_shaper();
  ASSERT_FALSE(g.empty());
  const Got& end = g.back();
  ASSERT_TRUE(is_end(end)) << "the marker is the last message of the stream";
  EXPECT_EQ(std::count_if(g.begin(), g.end(), is_end), 1);
  EXPECT_EQ(end.seq, 500u);  // the sender's marker: seq after its last sample
  const double marker_delay = 1e-9 * static_cast<double>(end.recv_ns - end.stamp_ns);
  std::printf("marker arrived %.3f s after the sender wrote it (constant delay %.1f s)\n", marker_delay, kDelay);
  EXPECT_GT(marker_delay, kDelay - 0.05) << "released before the samples in flight were due";
  EXPECT_LT(marker_delay, kDelay + 0.5);
  const std::size_t data = g.size() - 1;
  const auto& fwd = summary["fwd"];
  EXPECT_EQ(fwd["received"], 500u);
  EXPECT_EQ(fwd["released"].get<std::size_t>(), data);
  EXPECT_EQ(fwd["released"].get<std::uint64_t>() + fwd["lost"].get<std::uint64_t>(), 500u);  // markers apart
  EXPECT_GT(fwd["lost"].get<std::uint64_t>(), 100u);  // 30 % of 500 (test sanity: the loss process ran)
  EXPECT_EQ(fwd["stream"]["ends_received"], 1u);
  EXPECT_EQ(fwd["stream"]["ends_synthesised"], 0u);
  EXPECT_EQ(fwd["stream"]["ends_released"], 1u);
  EXPECT_EQ(fwd["dropped"]["foreign_writer"], 0u);
}

TEST_F(ShaperStream, SynthesisesTheEndAfterKillOfTheSenderBehindTheInFlightSamples) {
  start(0.0, 20.0);
  auto s = sender("a", 400, 0, "hold");
  ASSERT_TRUE(wait_file("a.done", 15s)) << read_file(dir_ / "a.log");
  const std::int64_t t_kill = stamp_ns();
  s->signal(SIGKILL);  // no goodbye: only the 1 s lease tells the shaper
  ASSERT_TRUE(wait_markers(1, 6s)) << read_file(dir_ / "shaper.log");
  const auto g = received();
  const auto summary = stop_shaper();
  ASSERT_EQ(g.size(), 401u);
  ASSERT_TRUE(is_end(g.back()));
  for (std::size_t i = 0; i + 1 < g.size(); ++i) EXPECT_EQ(g[i].seq, i);
  const double after_kill = 1e-9 * static_cast<double>(g.back().recv_ns - t_kill);
  std::printf("synthesised marker arrived %.3f s after kill -9 (lease 1 s, delay %.1f s)\n", after_kill, kDelay);
  EXPECT_GT(after_kill, 0.5) << "the lease (1 s) cannot expire at once";
  EXPECT_LT(after_kill, 2.5) << "lease 1 s + the in-flight samples' remaining delay (< 1 s) + margin";
  EXPECT_GE(g.back().recv_ns, g[g.size() - 2].recv_ns);
  EXPECT_EQ(summary["fwd"]["stream"]["ends_synthesised"], 1u);
  EXPECT_EQ(summary["fwd"]["stream"]["ends_received"], 0u);
  EXPECT_EQ(summary["fwd"]["writers"]["lost"], 1u);
}

TEST_F(ShaperStream, IgnoresAForeignRawWriterAndLocksARestartedOne) {
  start(0.0, 30.0);
  auto a = sender("a", 1500, 0, "end");
  // A second writer while the first is locked: every sample dropped, counted.
  tdds::Qos wq;
  wq.reliable(DDS_MSECS(10)).keep_all();
  tdds::Writer<teleop_msgs_MasterState> foreign(*pp_, *raw_, wq);
  ASSERT_TRUE(foreign.wait_for_match(1, 5s));
  while (received().empty()) std::this_thread::sleep_for(5ms);  // the sender is locked (its samples come out)
  for (std::uint64_t i = 0; i < 200; ++i) {
    teleop_msgs_MasterState m{};
    m.seq = 10'000 + i;
    m.source_stamp_ns = stamp_ns();
    m.t_exp = 1e-9 * static_cast<double>(m.source_stamp_ns - start_ns_);
    m.n_joints = 2;
    ASSERT_EQ(foreign.write(m, m.source_stamp_ns), DDS_RETCODE_OK);
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_EQ(foreign.wait_for_acks(2s), DDS_RETCODE_OK);
  ASSERT_EQ(a->wait(15s), 0) << read_file(dir_ / "a.log");
  // The restarted node: a new writer after the first one's end is locked and relayed.
  auto b = sender("b", 300, 20'000, "end");
  ASSERT_EQ(b->wait(15s), 0) << read_file(dir_ / "b.log");
  ASSERT_TRUE(wait_markers(2, 5s)) << read_file(dir_ / "shaper.log");
  const auto g = received();
  const auto summary = stop_shaper();
  std::size_t from_a = 0, from_b = 0, foreign_seen = 0, ends = 0;
  for (const Got& x : g) {
    if (is_end(x)) ++ends;
    else if (x.seq >= 20'000) ++from_b;
    else if (x.seq >= 10'000) ++foreign_seen;
    else ++from_a;
  }
  EXPECT_EQ(from_a, 1500u);
  EXPECT_EQ(foreign_seen, 0u);
  EXPECT_EQ(from_b, 300u);
  EXPECT_EQ(ends, 2u);
  const auto& fwd = summary["fwd"];
  EXPECT_EQ(fwd["dropped"]["foreign_writer"], 200u);
  EXPECT_EQ(fwd["stream"]["writers_locked"], 2u);
  EXPECT_EQ(fwd["stream"]["restarts"], 1u);
  EXPECT_EQ(fwd["stream"]["ends_received"], 2u);
}

// One sample of the locked writer 1000 s ahead of the shaper's clock (a sender whose start or clock
// differs), one with a non-finite t_exp and a stamp at the int64 minimum: both are dropped and
// counted as dropped.bad_time, the first with a warning naming it. Keyed by its t_exp the first one
// would have moved the delay process's time 1000 s on, and every later sample (keyed no earlier than
// the previous one) would have been held to the end. One sample with a seq 1e12 ahead is relayed (the
// nodes judge it: seq_jump) and counted as raw_reader.seq_jumps, not as 1e12 missing samples (seq 300
// itself is missing).
TEST_F(ShaperStream, DropsASampleItCannotKeyAndKeepsDelayingTheRest) {
  start(0.0, 20.0);
  tdds::Qos wq;
  wq.reliable(DDS_MSECS(10)).keep_all();
  tdds::Writer<teleop_msgs_MasterState> w(*pp_, *raw_, wq);
  ASSERT_TRUE(w.wait_for_match(1, 5s));
  constexpr std::uint64_t kCount = 400, kAhead = 100, kNonFinite = 200, kSeqJump = 300, kRegressed = 350;
  for (std::uint64_t i = 0; i < kCount; ++i) {
    teleop_msgs_MasterState m{};
    m.seq = i;
    m.source_stamp_ns = stamp_ns();
    m.t_exp = 1e-9 * static_cast<double>(m.source_stamp_ns - start_ns_);
    m.n_joints = 2;
    const std::int64_t ts = m.source_stamp_ns;
    if (i == kAhead) m.t_exp += 1000.0;
    if (i == kSeqJump) m.seq = 1'000'000'000'000ULL + i;
    if (i == kRegressed) m.t_exp -= 0.5;  // a stamp regression: keyed at the previous sample's key
    if (i == kNonFinite) {
      m.t_exp = std::numeric_limits<double>::quiet_NaN();
      m.source_stamp_ns = std::numeric_limits<std::int64_t>::min();
    }
    ASSERT_EQ(w.write(m, ts), DDS_RETCODE_OK);
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_EQ(w.wait_for_acks(2s), DDS_RETCODE_OK);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(kDelay + 5.0);
  while (received().size() < kCount - 2 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
  std::this_thread::sleep_for(200ms);  // nothing else may come
  const auto g = received();
  const auto summary = stop_shaper();
  const std::string log = read_file(dir_ / "shaper.log");
  ASSERT_EQ(g.size(), kCount - 2) << log;
  double worst = 0.0;
  for (const Got& x : g) {
    EXPECT_NE(x.seq, kAhead);
    EXPECT_NE(x.seq, kNonFinite);
    const double d = 1e-9 * static_cast<double>(x.recv_ns - x.stamp_ns);
    worst = std::max(worst, std::abs(d - kDelay));
    EXPECT_GT(d, kDelay - 0.05) << "seq " << x.seq;
    EXPECT_LT(d, kDelay + 0.5) << "seq " << x.seq;
  }
  std::printf("%zu samples delayed by %.1f s, worst deviation %.4f s\n", g.size(), kDelay, worst);
  const auto& fwd = summary["fwd"];
  EXPECT_EQ(fwd["received"], kCount);
  EXPECT_EQ(fwd["released"], kCount - 2);
  EXPECT_EQ(fwd["in_flight_at_end"], 0u);
  EXPECT_EQ(fwd["dropped"]["bad_time"], 2u);
  EXPECT_EQ(fwd["stamp_regressions"], 1u);
  // The balance merge_summaries checks: a bad_time drop was received, and is counted (the audit found
  // it missing from the balance).
  EXPECT_EQ(fwd["received"].get<std::uint64_t>(),
            fwd["released"].get<std::uint64_t>() + fwd["lost"].get<std::uint64_t>() +
                fwd["overflow"].get<std::uint64_t>() + fwd["in_flight_at_end"].get<std::uint64_t>() +
                fwd["malformed"].get<std::uint64_t>() + fwd["process_errors"].get<std::uint64_t>() +
                fwd["dropped"]["bad_time"].get<std::uint64_t>());
  // delays.csv: due = max(t_exp + requested, arrival) on every row, t_exp being the delay's key; the
  // regressed sample's row carries the key it was delayed by (the previous sample's), not its own
  // t_exp (which logged a due 0.5 s off the formula).
  std::ifstream csv(dir_ / "out" / "delays.csv");
  std::string line;
  std::getline(csv, line);
  ASSERT_EQ(line, "direction,seq,send_stamp,arrival,due,release,requested_delay,t_exp");
  double prev_key = -1.0, regressed_key = -2.0;
  int rows = 0;
  while (std::getline(csv, line)) {
    if (line.rfind("fwd,", 0) != 0) continue;
    std::vector<std::string> f;
    std::size_t a = 0;
    for (std::size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1) f.push_back(line.substr(a, b - a));
    f.push_back(line.substr(a));
    ASSERT_EQ(f.size(), 8u) << line;
    const std::uint64_t seq = std::stoull(f[1]);
    const double arrival = std::stod(f[3]), due = std::stod(f[4]), requested = std::stod(f[6]), key = std::stod(f[7]);
    EXPECT_NEAR(due, std::max(key + requested, arrival), 2e-9) << line;
    if (seq == kRegressed) {
      regressed_key = key;
      EXPECT_EQ(key, prev_key) << "the regressed sample is keyed at the previous key";
    }
    prev_key = key;
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(kCount - 2));
  EXPECT_GT(regressed_key, 0.0) << "no row for seq " << kRegressed;
  EXPECT_EQ(fwd["raw_reader"]["seq_jumps"], 1u);
  EXPECT_EQ(fwd["raw_reader"]["missing"], 1u);  // seq 300 itself never came (1e12 + 300 did)
  EXPECT_EQ(fwd["raw_reader"]["seq_repeats"], 0u);
  EXPECT_NE(log.find("seq 100: t_exp"), std::string::npos) << log;
  EXPECT_NE(log.find("ahead of this shaper's clock"), std::string::npos) << log;
}

TEST_F(ShaperStream, JoinAllowsAStartInThePastAndItIsRefusedWithout) {
  start_ns_ = stamp_ns() - 10'000'000'000LL;  // started 10 s ago
  std::ofstream(dir_ / "exp.yaml") << "run: {duration_s: 60, window_s: 1}\ndds: {domain: " << kDomain << "}\n";
  auto args = [&](bool join) {
    std::vector<std::string> a{"--config", (dir_ / "exp.yaml").string(), "--out", (dir_ / "o").string(),
                               "--start-at-ns", std::to_string(start_ns_), "--duration", "11", "--grace", "0",
                               "--dds-config", xml_};
    if (join) a.push_back("--join");
    return a;
  };
  SpawnedProcess refused(CHANNEL_SHAPER_EXE, args(false), (dir_ / "refused.log").string());
  EXPECT_NE(refused.wait(10s), 0);
  EXPECT_NE(read_file(dir_ / "refused.log").find("--join"), std::string::npos) << read_file(dir_ / "refused.log");
  SpawnedProcess joined(CHANNEL_SHAPER_EXE, args(true), (dir_ / "joined.log").string());
  EXPECT_EQ(joined.wait(10s), 0) << read_file(dir_ / "joined.log");
  const auto summary = nlohmann::json::parse(read_file(dir_ / "o" / "summary.json"));
  EXPECT_GT(summary["joined_at_s"].get<double>(), 9.9);
  EXPECT_EQ(summary["exit_reason"], "deadline");
}
