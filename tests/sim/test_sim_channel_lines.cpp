// The simulator on NewestDelayLine (its default behind the newest-by-stamp receiver) against the
// same simulator on the reference DelayLine (SimChannelLine::kDelayLine): every step's telemetry
// row bit for bit and the whole summary (counts, stale drops, in flight at the end, faults) equal,
// for the thesis cases, losses and outages, every delay process, every controller, 7 joints, a
// faster rate, and runs that end early (divergence) or go on after a safe stop.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "closed_loop_run.hpp"
#include "teleop/report/telemetry.hpp"

namespace teleop {
namespace {

struct Case {
  std::string config;
  std::vector<std::string> sets;
};

void expect_same_runs(ExperimentConfig cfg, const std::string& name) {
  SCOPED_TRACE(name);
  ClosedLoopSim newest(cfg), ref(cfg, SimChannelLine::kDelayLine);
  for (bool ok = true; ok;) {
    const std::uint64_t before = ref.steps_done();
    ok = newest.step();
    ASSERT_EQ(ok, ref.step()) << "step " << before;
    ASSERT_EQ(newest.steps_done(), ref.steps_done());
    if (ref.steps_done() == before) break;  // at the end: nothing ran
    const std::vector<double> a = TelemetryWriter::values(newest.last_record(), TelemetrySide::kBoth);
    const std::vector<double> b = TelemetryWriter::values(ref.last_record(), TelemetrySide::kBoth);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << "row of step " << before;
  }
  EXPECT_EQ(newest.steps_done(), ref.steps_done());
  EXPECT_EQ(newest.summary(), ref.summary());
  EXPECT_EQ(newest.summary()["delay_fwd"]["dropped_duplicate"], 0) << "one stamp per step: no duplicate";
}

TEST(SimChannelLines, NewestDelayLineRunsExactlyAsDelayLine) {
  const std::vector<Case> cases = {
      {"case1_sine.yaml", {"run.duration_s=8", "run.window_s=2"}},
      {"case2_square.yaml", {"run.duration_s=8", "run.window_s=2"}},
      {"bursty_loss.yaml", {"run.duration_s=6", "run.window_s=2", "channel.forward.outage=[[1,1.5]]",
                            "channel.backward.outage=[[2,2.2]]"}},
      {"delay200.yaml", {"run.duration_s=6", "run.window_s=2"}},
      {"mismatch_5pct.yaml", {"run.duration_s=4", "run.window_s=2"}},
      {"case1_sine.yaml", {"run.duration_s=4", "run.window_s=2", "controller.type=wave", "arm.model=linear"}},
      {"case1_sine.yaml", {"run.duration_s=4", "run.window_s=2", "controller.type=hashemzadeh"}},
      {"case1_sine.yaml", {"run.duration_s=4", "run.window_s=2", "controller.type=tdpa"}},
      {"panda_sine.yaml", {"run.duration_s=1.5", "run.window_s=1"}},
      {"case1_sine.yaml", {"run.duration_s=4", "run.window_s=2", "run.rate_hz=3000", "run.telemetry_rate_hz=100"}},
      {"case1_sine.yaml", {"run.duration_s=4", "run.window_s=2", "channel.forward.process=piecewise",
                           "channel.forward.hold_s=0.05", "channel.backward.process=constant",
                           "channel.backward.value_s=0.3", "channel.forward.loss=0.3"}},
      {"case1_sine.yaml", {"run.duration_s=4", "run.window_s=2", "channel.forward.process=smooth",
                           "channel.forward.max_s=0.5", "channel.backward.min_s=0.5", "channel.backward.max_s=0.6"}},
      // A safe stop (joint-velocity limit): the run goes on holding; a divergence ends it early.
      {"case1_sine.yaml", {"run.duration_s=3", "run.window_s=1", "safety.slave.qdot_max=0.001"}},
      {"case1_sine.yaml", {"run.duration_s=5", "run.window_s=1", "master.adaptive_law=printed"}},
  };
  for (const Case& c : cases) {
    std::string name = c.config;
    for (const auto& s : c.sets) name += " " + s;
    expect_same_runs(test::load_shipped(c.config, c.sets), name);
    if (HasFatalFailure()) return;
  }
}

// A recorded trace (set in the config struct as the loader would fill it): slope -2 reorders, a
// slope of -1 nearly ties the dues.
TEST(SimChannelLines, TraceDelaysRunExactlyAsDelayLine) {
  ExperimentConfig cfg = test::load_shipped("case1_sine.yaml", {"run.duration_s=4", "run.window_s=2"});
  for (DelayProcessConfig* ch : {&cfg.channel.forward, &cfg.channel.backward}) {
    ch->kind = DelayProcessConfig::Kind::kTrace;
    ch->trace_t = {0.0, 1.0, 1.5, 2.0, 3.0, 4.0};
    ch->trace_delay = {1.0, 0.0, 1.0, 0.0, 0.4, 0.1};
  }
  expect_same_runs(cfg, "trace");
}

TEST(SimChannelLines, RunsEndingInDivergenceLeaveTheSameSamplesInFlight) {
  // A divergence bound below the motion: the run stops within its first second, samples in flight.
  const ExperimentConfig cfg =
      test::load_shipped("case1_sine.yaml", {"run.duration_s=5", "run.window_s=1", "run.divergence_bound=0.02"});
  ClosedLoopSim newest(cfg), ref(cfg, SimChannelLine::kDelayLine);
  newest.run(nullptr);
  ref.run(nullptr);
  ASSERT_TRUE(ref.diverged());
  ASSERT_LT(ref.steps_done(), ref.total_steps());
  EXPECT_EQ(newest.steps_done(), ref.steps_done());
  EXPECT_GT(ref.summary()["delay_fwd"]["in_flight_at_end"].get<int>(), 0);
  EXPECT_EQ(newest.summary(), ref.summary());
}

}  // namespace
}  // namespace teleop
