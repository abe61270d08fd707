// The loop cores on the 7-DOF arm (config/panda_sine.yaml: a URDF chain, P_b = 43) make no heap
// allocation per tick, on either side: the master's target model, law and received estimate, the
// slave's filter, law and estimator, and the telemetry row they fill (issue 8). The counting
// operator new and malloc of teleop/runtime/alloc_counter.hpp, as for the two-link arm in
// test_runtime_alloc.cpp.
#include <gtest/gtest.h>

#include <string>

#include "teleop/config/config_loader.hpp"
#include "teleop/runtime/alloc_counter.hpp"
#include "teleop/system/master_loop_core.hpp"
#include "teleop/system/slave_loop_core.hpp"

namespace teleop::runtime {
namespace {

TEST(AllocCounterPanda, BothLoopCoresAllocateNothingPerTick) {
  ASSERT_TRUE(alloc::counter_active()) << "the counting operator new is not the one in use";
  const ExperimentConfig cfg = load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/panda_sine.yaml",
                                                      {"run.duration_s=3", "run.window_s=1"});
  auto m_arm = SimulatedArm::make_master(cfg);
  auto s_arm = SimulatedArm::make_slave(cfg);
  MasterLoopCore master(cfg, *m_arm, m_arm.get());
  SlaveLoopCore slave(cfg, *s_arm, s_arm.get());
  ASSERT_EQ(master.q_m().size(), 7);
  const double delay = 0.1;  // each side receives the other's state of 0.1 s ago, fresh every tick
  alloc::reset();
  {
    alloc::Scope scope;
    for (std::uint64_t k = 0; k < 2000; ++k) {
      const double t = 1e-3 * static_cast<double>(k);
      master.offer(t - delay, delay, slave.theta_ext_hat());
      master.tick(k);
      slave.offer(t - delay, delay, master.q_m());
      slave.tick(k);
    }
  }
  EXPECT_EQ(alloc::count(), 0u);
  EXPECT_EQ(alloc::malloc_count(), 0u);
  EXPECT_FALSE(master.faulted()) << master.fault();  // the ticks ran the control path, not a safe hold
  EXPECT_FALSE(slave.faulted()) << slave.fault();
  EXPECT_EQ(master.safety().safe_mode_ticks(), 0u);
  EXPECT_EQ(slave.safety().safe_mode_ticks(), 0u);
}

}  // namespace
}  // namespace teleop::runtime
