// DdsArmDriver (the node's proxy of an external arm driver) against an in-process test driver
// (private domain 224): ArmState::periods_since_update is 0 while a state arrives for every
// tick and counts the periods once the driver falls silent; the ticks at or past
// safety.driver_deadline_periods are counted in stats_json (issue 6 §1); an implausible state
// (qdot beyond 2 qdot_max, or q that moved faster than that since the last state) is dropped by
// reason and not used; a driver restarted (its writer
// gone, a new one) is accepted, not refused as a foreign writer for the rest of the run.
#include <time.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/topic.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/node/arm_messages.hpp"
#include "teleop/node/dds_arm_driver.hpp"
#include "teleop/node/node_qos.hpp"
#include "teleop/node/topics.hpp"
#include "teleop/runtime/experiment_clock.hpp"

namespace teleop::node {
namespace {

constexpr int kDomain = 224;
constexpr double kDt = 1e-2;  // 100 Hz: margins of 5 ms for the state to arrive (this VM stalls)

void sleep_to(const runtime::ExperimentClock& clock, double t) {
  const std::int64_t ns = clock.monotonic_of(t);
  timespec ts{static_cast<time_t>(ns / 1000000000LL), static_cast<long>(ns % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// The node's side (cfg, clock, the proxy) and the topics a test driver writes and reads, on
// topic prefix `prefix`, the start `lead_ns` from now.
struct ProxyRig {
  static ExperimentConfig config(const std::string& prefix) {
    ExperimentConfig c;
    c.dds.domain = kDomain;
    c.dds.topic_prefix = prefix;
    c.run.rate_hz = 1.0 / kDt;
    c.safety.driver_deadline_periods = 20;
    return c;
  }
  static runtime::SampleLimits limits_of(std::int64_t start) {
    runtime::SampleLimits l;
    l.start_realtime_ns = start;
    return l;
  }
  ProxyRig(const std::string& prefix, std::int64_t lead_ns)
      : cfg(config(prefix)),
        clock(runtime::stamp_ns() + lead_ns),
        p(kDomain),
        st(p, arm_topic_name(cfg.dds.topic_prefix, "slave", kArmState), teleop_msgs_ArmStateMsg_desc),
        ct(p, arm_topic_name(cfg.dds.topic_prefix, "slave", kArmCommand), teleop_msgs_ArmCommand_desc),
        commands(p, ct, arm_command_reader_qos()),
        proxy(p, cfg, "slave", clock, limits_of(clock.start_realtime_ns()),
              [this](const std::string& l) { lines.push_back(l); }) {}
  ExperimentConfig cfg;
  runtime::ExperimentClock clock;
  dds::Participant p;
  dds::Topic<teleop_msgs_ArmStateMsg> st;
  dds::Topic<teleop_msgs_ArmCommand> ct;
  dds::Reader<teleop_msgs_ArmCommand> commands;
  std::vector<std::string> lines;
  DdsArmDriver proxy;
};

TEST(DdsArmProxy, PeriodsSinceUpdateAndTheDeadline) {
  ProxyRig r("dds_arm_proxy_deadline", 1'000'000'000LL);
  const runtime::ExperimentClock& clock = r.clock;
  DdsArmDriver& proxy = r.proxy;
  dds::Writer<teleop_msgs_ArmStateMsg> driver(r.p, r.st, arm_state_writer_qos());
  ASSERT_TRUE(driver.wait_for_match(1, std::chrono::seconds(5)));

  constexpr int kLastState = 40, kTicks = 80;
  std::vector<std::uint64_t> periods;
  ArmState s(2);  // the config's default arm: the two_link
  for (int k = 0; k <= kTicks; ++k) {
    const double t = k * kDt;
    if (k <= kLastState) {  // the state of t_k, published just before t_k
      sleep_to(clock, t - 0.5 * kDt);
      s.q << 0.01, 0.0;
      s.qdot << (k == 10 ? 7.0 : 0.0), 0.0;  // k = 10: 7 rad/s > 2 * 3 rad/s, implausible
      teleop_msgs_ArmStateMsg m;
      fill_arm_state(m, static_cast<std::uint64_t>(k), runtime::stamp_ns(), t, s);
      ASSERT_EQ(driver.write(m, m.source_stamp_ns), DDS_RETCODE_OK);
    }
    sleep_to(clock, t + 0.3 * kDt);
    proxy.begin_tick(static_cast<std::uint64_t>(k), t);
    const ArmState r = proxy.read();
    EXPECT_LT(std::abs(r.qdot(0)), 1.0) << "the implausible state was used at tick " << k;
    periods.push_back(r.periods_since_update);
  }
  int fresh = 0;
  for (int k = 0; k <= kLastState; ++k) fresh += periods[static_cast<std::size_t>(k)] == 0 ? 1 : 0;
  EXPECT_GE(fresh, kLastState - 3);  // a state per tick (a late arrival on this VM costs one)
  EXPECT_GE(periods[10], 1u);        // tick 10's state was dropped: an older one is in use
  for (int k = kLastState + 1; k <= kTicks; ++k)
    EXPECT_EQ(periods[static_cast<std::size_t>(k)], static_cast<std::uint64_t>(k - kLastState)) << k;

  const nlohmann::json j = proxy.stats_json();
  EXPECT_EQ(j["deadline_periods"], 20);
  EXPECT_EQ(j["ticks_past_deadline"], kTicks - (kLastState + 20) + 1);  // ticks 60 .. 80
  EXPECT_EQ(j["deadline_events"], 1);
  EXPECT_NEAR(j["first_deadline_t_s"].get<double>(), (kLastState + 20) * kDt, 1e-9);
  EXPECT_EQ(j["max_periods_since_update"], kTicks - kLastState);
  EXPECT_EQ(j["states_invalid_by_kind"]["out_of_range"], 1);
}


// A reading whose position moved faster than a velocity reading may be (2 qdot_max: a glitch, an
// encoder wrap) is dropped as a jump, so neither the core nor the peer ever sees it; the arm's own
// motion, at 2.5 rad/s (below qdot_max = 3), is taken state by state.
TEST(DdsArmProxy, AStateThatMovedFasterThanItsVelocityMayReadIsDroppedAsAJump) {
  ProxyRig r("dds_arm_proxy_jump", 1'000'000'000LL);
  dds::Writer<teleop_msgs_ArmStateMsg> driver(r.p, r.st, arm_state_writer_qos());
  ASSERT_TRUE(driver.wait_for_match(1, std::chrono::seconds(5)));
  constexpr int kTicks = 40;
  auto q_of = [](int k) { return k < 20 ? 0.01 : 0.01 + 0.025 * (k - 20); };  // 2.5 rad/s from tick 20
  std::vector<std::uint64_t> periods;
  ArmState s(2);
  for (int k = 0; k <= kTicks; ++k) {
    const double t = k * kDt;
    sleep_to(r.clock, t - 0.5 * kDt);
    s.q << (k == 10 ? 1.0 : q_of(k)), 0.0;  // k = 10: 0.99 rad in one 10 ms period, bound 6 x 0.01 + 0.05
    s.qdot << (k < 20 ? 0.0 : 2.5), 0.0;
    teleop_msgs_ArmStateMsg m;
    fill_arm_state(m, static_cast<std::uint64_t>(k), runtime::stamp_ns(), t, s);
    ASSERT_EQ(driver.write(m, m.source_stamp_ns), DDS_RETCODE_OK);
    sleep_to(r.clock, t + 0.3 * kDt);
    r.proxy.begin_tick(static_cast<std::uint64_t>(k), t);
    const ArmState got = r.proxy.read();
    EXPECT_LT(got.q(0), 0.9) << "the glitch was used at tick " << k;
    periods.push_back(got.periods_since_update);
  }
  EXPECT_GE(periods[10], 1u);  // tick 10's state was dropped: tick 9's is in use
  int fresh = 0;
  for (int k = 20; k <= kTicks; ++k) fresh += periods[static_cast<std::size_t>(k)] == 0 ? 1 : 0;
  EXPECT_GE(fresh, 21 - 3);  // the arm's own motion is taken (a late arrival on this VM costs one)
  const nlohmann::json j = r.proxy.stats_json();
  EXPECT_EQ(j["states_invalid_by_kind"]["jump"], 1) << j.dump();
  EXPECT_EQ(j["states_invalid_by_kind"]["out_of_range"], 0) << j.dump();
}

TEST(DdsArmProxy, ARestartedDriversStatesAreAcceptedOnceTheFirstWriterIsGone) {
  ProxyRig r("dds_arm_proxy_restart", 500'000'000LL);
  const runtime::ExperimentClock& clock = r.clock;
  DdsArmDriver& proxy = r.proxy;
  std::optional<dds::Writer<teleop_msgs_ArmStateMsg>> driver;
  driver.emplace(r.p, r.st, arm_state_writer_qos());
  ASSERT_TRUE(driver->wait_for_match(1, std::chrono::seconds(5)));

  ArmState s(2);
  s.q << 0.01, 0.0;
  s.qdot << 0.0, 0.0;
  const auto publish_and_read = [&](int k) {
    const double t = k * kDt;
    sleep_to(clock, t - 0.5 * kDt);
    teleop_msgs_ArmStateMsg m;
    fill_arm_state(m, static_cast<std::uint64_t>(k), runtime::stamp_ns(), t, s);
    EXPECT_EQ(driver->write(m, m.source_stamp_ns), DDS_RETCODE_OK);
    sleep_to(clock, t + 0.3 * kDt);
    proxy.begin_tick(static_cast<std::uint64_t>(k), t);
    return proxy.read().periods_since_update;
  };
  for (int k = 0; k < 20; ++k) publish_and_read(k);
  driver.reset();  // driver A stops: its writer is deleted
  for (int i = 0; i < 500 && proxy.stats_json()["writer_releases"] != 1; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(proxy.stats_json()["writer_releases"], 1) << "the lost writer was not released";
  driver.emplace(r.p, r.st, arm_state_writer_qos());  // driver B, restarted
  ASSERT_TRUE(driver->wait_for_match(1, std::chrono::seconds(5)));
  const int resume = static_cast<int>(std::ceil((clock.now() + 0.1) / kDt));  // B's first tick, 0.1 s ahead
  int fresh = 0;
  for (int k = resume; k < resume + 20; ++k) fresh += publish_and_read(k) == 0 ? 1 : 0;
  EXPECT_GE(fresh, 17) << "the restarted driver's states were not used";  // a late arrival costs one

  const nlohmann::json j = proxy.stats_json();
  EXPECT_EQ(j["writer_locks"], 2);
  EXPECT_EQ(j["states_invalid_by_kind"]["foreign_writer"], 0) << j.dump();
}

}  // namespace
}  // namespace teleop::node
