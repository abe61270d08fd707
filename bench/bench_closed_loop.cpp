// Benchmarks of the in-process closed loop: one control period, and a whole 60 s Case 1 run.
//   build/bench/bench_closed_loop [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "teleop/config/config_loader.hpp"
#include "teleop/sim/closed_loop_sim.hpp"

namespace {
teleop::ExperimentConfig case1(double duration_s) {
  return teleop::load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml",
                                        {"run.duration_s=" + std::to_string(duration_s)});
}

// One closed-loop step: both plants (RK4), both controllers, target model, filter, estimator, both channels.
void BM_ClosedLoopStep(benchmark::State& state) {
  const auto cfg = case1(1e6);
  teleop::ClosedLoopSim sim(cfg);
  for (auto _ : state) benchmark::DoNotOptimize(sim.step());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosedLoopStep);

// A whole 60 s Case 1 run at 1 kHz (60 000 steps), without telemetry I/O.
void BM_Case1_60s(benchmark::State& state) {
  const auto cfg = case1(60.0);
  for (auto _ : state) {
    teleop::ClosedLoopSim sim(cfg);
    sim.run(nullptr);
    benchmark::DoNotOptimize(sim.t());
  }
}
BENCHMARK(BM_Case1_60s)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
}  // namespace

BENCHMARK_MAIN();
