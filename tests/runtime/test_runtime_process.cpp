// Stop signals (the handler sets the flag, the process survives) and CPU-use measurement.
#include <csignal>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "teleop/runtime/cpu_usage.hpp"
#include "teleop/runtime/stop_signal.hpp"

namespace teleop::runtime {
namespace {

TEST(StopSignal, SigtermAndSigintSetTheFlag) {
  install_stop_handlers();
  reset_stop_for_tests();
  EXPECT_FALSE(stop_requested());
  ASSERT_EQ(std::raise(SIGTERM), 0);  // would kill the test without the handler
  EXPECT_TRUE(stop_requested());
  EXPECT_EQ(stop_signal_number(), SIGTERM);
  EXPECT_STREQ(stop_signal_name(), "SIGTERM");
  ASSERT_EQ(std::raise(SIGINT), 0);
  EXPECT_EQ(stop_signal_number(), SIGTERM);  // the first signal is the one reported
  reset_stop_for_tests();
  ASSERT_EQ(std::raise(SIGINT), 0);
  EXPECT_STREQ(stop_signal_name(), "SIGINT");
  reset_stop_for_tests();
  request_stop();
  EXPECT_TRUE(stop_requested());
  EXPECT_EQ(stop_signal_number(), 0);
  reset_stop_for_tests();
}

TEST(CpuUsage, BusyThreadUsesCpuASleepingOneHardlyAny) {
  const CpuSample a = cpu_sample();
  volatile double x = 0.0;
  while (cpu_sample().thread_cpu_ns - a.thread_cpu_ns < 100'000'000) x = x + 1.0;  // 100 ms of CPU
  const CpuSample b = cpu_sample();
  const CpuUse busy = cpu_use(a, b);
  EXPECT_GE(busy.thread_cpu_s, 0.1);
  EXPECT_GE(busy.process_cpu_s, busy.thread_cpu_s - 1e-3);
  EXPECT_GE(busy.wall_s, busy.thread_cpu_s - 1e-3);  // one thread cannot use more than its wall time
  EXPECT_GT(busy.thread_percent, 0.0);

  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const CpuUse idle = cpu_use(b, cpu_sample());
  EXPECT_GE(idle.wall_s, 0.2);
  EXPECT_LT(idle.thread_cpu_s, 0.1);  // sleeping costs (almost) no CPU
  EXPECT_LT(idle.thread_percent, 50.0);
  const auto j = idle.to_json();
  EXPECT_TRUE(j.contains("cpu_percent"));
  EXPECT_TRUE(j.contains("loop_thread_cpu_percent"));
}

}  // namespace
}  // namespace teleop::runtime
