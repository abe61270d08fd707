// The loop-side operations of a node make no C++ heap allocation: the node cores' ticks and
// offers, the Inbox, the TelemetrySink push, and the listener's SampleGate (accepts and drops). Verified with the counting operator new that the
// nodes also use at run time (summary: timing.loop_heap_allocations).
#include <unistd.h>

#include <cstdlib>
#include <limits>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include <cmath>

#include "scratch_dir.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/control/adaptive_robust_law.hpp"
#include "teleop/control/momentum_observer.hpp"
#include "teleop/runtime/alloc_counter.hpp"
#include "teleop/runtime/experiment_clock.hpp"
#include "teleop/runtime/fixed_rate_loop.hpp"
#include "teleop/runtime/inbox.hpp"
#include "teleop/runtime/sample_gate.hpp"
#include "teleop/system/master_loop_core.hpp"
#include "teleop/system/slave_loop_core.hpp"
#include "teleop/runtime/telemetry_sink.hpp"

namespace teleop::runtime {
namespace {

TEST(AllocCounter, CountsOnlyTheArmedThread) {
  ASSERT_TRUE(alloc::counter_active()) << "the counting operator new is not the one in use";
  alloc::reset();
  {
    alloc::Scope scope;
    std::vector<int> v(100);  // one allocation
    v.push_back(1);           // a reallocation
  }
  EXPECT_EQ(alloc::count(), 2u);
  std::vector<int> unarmed(10);
  EXPECT_EQ(alloc::count(), 2u);
  alloc::reset();
  EXPECT_EQ(alloc::count(), 0u);
}

TEST(AllocCounter, MallocIsCountedToo) {
  if (!alloc::malloc_counter_active()) GTEST_SKIP() << "built without TELEOP_COUNT_MALLOC";
  alloc::reset();
  {
    alloc::Scope scope;
    void* volatile p = std::malloc(100);
    std::free(p);
    void* volatile q = std::calloc(4, 8);
    q = std::realloc(q, 64);
    std::free(q);
  }
  EXPECT_EQ(alloc::malloc_count(), 3u);
  EXPECT_EQ(alloc::count(), 0u);  // no operator new among them
}

TEST(AllocCounter, NodeCoreTicksAllocateNothing) {
  const ExperimentConfig cfg = load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml",
                                                      {"run.duration_s=2", "run.window_s=1"});
  auto m_arm = SimulatedArm::make_master(cfg);
  auto s_arm = SimulatedArm::make_slave(cfg);
  MasterLoopCore master(cfg, *m_arm, m_arm.get());
  SlaveLoopCore slave(cfg, *s_arm, s_arm.get());
  Inbox inbox(64, 2);
  const teleop::test::ScratchDir dir("teleop_alloc");
  TelemetrySink sink(dir.file("t.csv"), TelemetrySide::kBoth, 2, 5, 4096);
  auto offer = [&](const Arrival& a) { slave.offer(a.t_exp, a.t_arrival - a.t_send, Vec<2>(a.values[0], a.values[1])); };

  alloc::reset();
  {
    alloc::Scope scope;
    for (std::uint64_t k = 0; k < 2000; ++k) {
      const double t = 1e-3 * static_cast<double>(k);
      master.offer(t - 0.1, 0.1, slave.theta_ext_hat());
      const TelemetryRecord& mr = master.tick(k);
      const double q[2] = {master.q_m()(0), master.q_m()(1)};
      Arrival a;
      a.t_exp = a.t_send = t;
      a.t_arrival = t;
      a.width = 2;
      a.values = q;
      inbox.accept(a);
      inbox.drain_until(t, offer);
      slave.tick(k);
      if (k % 10 == 0) sink.push(mr);
    }
  }
  EXPECT_EQ(alloc::count(), 0u);
  EXPECT_EQ(alloc::malloc_count(), 0u);
  sink.stop();
  EXPECT_EQ(sink.written(), 200u);
}

TEST(AllocCounter, SampleGateAllocatesNothingOnTheListenerPath) {
  const ExperimentClock clock(realtime_ns());
  Inbox inbox(4096, 2);
  StreamBounds b(2);
  b.lo = {-1.0, -1.0};
  b.hi = {1.0, 1.0};
  b.jump = true;
  b.rate = {3.0, 3.0};
  b.jump_margin = 0.05;
  std::size_t lines = 0;
  SampleGate gate(inbox, b, clock, "alloc/stream", nullptr, [&](const std::string&) { ++lines; });
  alloc::reset();
  {
    alloc::Scope scope;  // this thread plays Cyclone's receive thread
    for (std::uint64_t k = 0; k < 3000; ++k) {
      const double v[2] = {k % 11 == 5 ? 1e6 : 0.001, 0.0};  // some out of range
      Arrival a;
      a.seq = k % 7 == 3 ? k - 1 : k;  // some repeated seqs
      a.t_exp = 1e-3 * static_cast<double>(k);
      a.width = 2;
      a.values = v;
      gate.receive(k % 13 == 0 ? SampleFault::kNonFinite : SampleFault::kNone, k % 17 == 0 ? 2 : 1, a);
    }
  }
  EXPECT_EQ(alloc::count(), 0u);
  EXPECT_EQ(alloc::malloc_count(), 0u);
  EXPECT_GT(inbox.invalid_total(), 700u);  // the drops were taken: the path ran
  EXPECT_GT(inbox.received(), 2000u);
}

TEST(AllocCounter, SafetyPathsAllocateNothing) {
  // Stream end, hold, resume with the ramp, estimate stale, then a fault on each side (message,
  // transition, fault log): all inside ticks, none of it allocates.
  const ExperimentConfig cfg = load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml",
                                                      {"run.duration_s=4", "run.window_s=1"});
  auto m_arm = SimulatedArm::make_master(cfg);
  auto s_arm = SimulatedArm::make_slave(cfg);
  MasterLoopCore master(cfg, *m_arm, m_arm.get());
  SlaveLoopCore slave(cfg, *s_arm, s_arm.get());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  alloc::reset();
  {
    alloc::Scope scope;
    for (std::uint64_t k = 0; k < 4000; ++k) {
      const double t = 1e-3 * static_cast<double>(k);
      if (k == 500) slave.set_input_stream(t, InputStream::kEnded, "end of stream");
      if (k == 500) master.set_input_stream(t, InputStream::kChannelLost, "channel lost");
      if (k == 1500) slave.set_input_stream(t, InputStream::kLive, "live again");
      if (k == 1500) master.set_input_stream(t, InputStream::kLive, "live again");
      master.offer(t, 0.0, k == 3500 ? EnvVec(nan, 0.0, 0.0) : slave.theta_ext_hat());
      master.tick(k);
      if (k < 500 || k >= 1500) slave.offer(t, 0.0, k == 3000 ? JointVec(Vec<2>(1e300, 0.0)) : master.q_m());
      slave.tick(k);
    }
  }
  EXPECT_EQ(alloc::count(), 0u);
  EXPECT_EQ(alloc::malloc_count(), 0u);
  EXPECT_TRUE(master.faulted());
  EXPECT_TRUE(slave.faulted());
  EXPECT_EQ(slave.transitions(), 3u);   // safe_hold, normal, fault
  EXPECT_EQ(master.transitions(), 3u);  // estimate_stale, normal, fault
}

TEST(AllocCounter, FixedRateLoopAllocatesNothingPerTick) {
  FixedRateLoop loop(monotonic_ns(), 2000.0, MissedTickPolicy::kRunBackToBack);
  LoopTick tk;
  alloc::reset();
  {
    alloc::Scope scope;
    for (int i = 0; i < 100; ++i) {
      ASSERT_TRUE(loop.wait_next(tk));
      loop.end_tick();
    }
  }
  EXPECT_EQ(alloc::count(), 0u);
}

}  // namespace
}  // namespace teleop::runtime

namespace teleop {

// The run-time-sized control core (issue 8): the model's free functions, the adaptive robust law
// with projection and the momentum observer make no allocation after construction, for a
// 7-joint arm as for the two-link one.
TEST(AllocCounter, ArmModelAndLawsDoNotAllocateForAnyN) {
  for (const ArmModel& model : {ArmModel::two_link(), ArmModel::linear(7)}) {
    const int n = model.joints(), P = model.params();
    const ParamVec theta = ParamVec::Constant(P, 1.5);
    ArmData data(model);
    AdaptiveRobustLaw::Gains g;
    g.K2 = JointVec::Constant(n, 1.0);
    g.Kd = JointVec::Constant(n, 5.0);
    g.gamma = ParamVec::Constant(P, 40.0);
    g.projection = ArmParamBox{0.5 * theta, 2.0 * theta};
    AdaptiveRobustLaw law(model, g, theta);
    MomentumObserver observer(model, theta, 50.0);
    const JointVec q = JointVec::LinSpaced(n, -0.5, 0.5), qdot = JointVec::Constant(n, 0.2);
    double sink = 0.0;
    runtime::alloc::reset();
    {
      runtime::alloc::Scope scope;
      for (int k = 0; k < 100; ++k) {
        sink += inertia(model, data, q, theta).sum() + coriolis(model, data, q, qdot, theta).sum();
        sink += gravity(model, data, q, theta).sum() + damping(model, data, qdot, theta).sum();
        sink += forward_dynamics(model, data, q, qdot, qdot, theta).sum();
        sink += regressor(model, data, q, qdot, qdot, q).sum();
        sink += law.step(q, qdot, 0.5 * qdot, q, 1e-3).u.sum();
        observer.update(1e-3, q, qdot, qdot);
        sink += observer.tau_ext().sum();
      }
    }
    EXPECT_EQ(runtime::alloc::count(), 0u) << "n = " << n;
    EXPECT_TRUE(std::isfinite(sink));
  }
}

}  // namespace teleop
