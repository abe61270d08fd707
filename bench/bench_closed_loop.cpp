// Benchmarks of the in-process closed loop: one control period of the thesis's 2-link arm and of
// the 7-DOF Panda (config/panda_sine.yaml), a whole 60 s Case 1 run, and the master's and the
// slave's loop-core tick alone on each arm (what a node computes per 1 kHz tick, the plant excluded).
//   build/bench/bench_closed_loop [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "teleop/config/config_loader.hpp"
#include "teleop/sim/closed_loop_sim.hpp"

namespace {
// Both configs run well within 60 s; the step benchmarks start a new run before that.
constexpr double kRunS = 60.0, kRestartS = 55.0;

teleop::ExperimentConfig load(const char* name, double duration_s) {
  return teleop::load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/" + name,
                                        {"run.duration_s=" + std::to_string(duration_s)});
}

// One closed-loop step: both plants (RK4), both controllers, target model, filter, estimator, both channels.
void closed_loop_step(benchmark::State& state, const char* name) {
  const auto cfg = load(name, kRunS);
  auto sim = std::make_unique<teleop::ClosedLoopSim>(cfg);
  for (auto _ : state) {
    if (sim->t() >= kRestartS) {
      state.PauseTiming();
      sim = std::make_unique<teleop::ClosedLoopSim>(cfg);
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(sim->step());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["faulted"] = sim->faulted();
  if (sim->faulted()) state.SkipWithError(("the run faulted: " + sim->fault()).c_str());
}
void BM_ClosedLoopStep(benchmark::State& state) { closed_loop_step(state, "case1_sine.yaml"); }
void BM_ClosedLoopStep_Panda(benchmark::State& state) { closed_loop_step(state, "panda_sine.yaml"); }
BENCHMARK(BM_ClosedLoopStep);
BENCHMARK(BM_ClosedLoopStep_Panda);

// A whole 60 s Case 1 run at 1 kHz (60 000 steps), without telemetry I/O.
void BM_Case1_60s(benchmark::State& state) {
  const auto cfg = load("case1_sine.yaml", kRunS);
  for (auto _ : state) {
    teleop::ClosedLoopSim sim(cfg);
    sim.run(nullptr);
    benchmark::DoNotOptimize(sim.t());
  }
}
BENCHMARK(BM_Case1_60s)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// One side's loop-core tick, timed alone: the two cores run the closed loop as in the simulator
// (each receives the other's state of the last tick, a one-period delay), but the plants' RK4 steps, which a node's
// arm driver does elsewhere, and the other side's tick are outside the timed region. Reports the
// median and the 99th percentile of the timed ticks (manual time per tick).
enum class Side { kMaster, kSlave };
struct Loop {
  std::unique_ptr<teleop::SimulatedArm> m_arm, s_arm;
  std::unique_ptr<teleop::MasterLoopCore> master;
  std::unique_ptr<teleop::SlaveLoopCore> slave;
  std::uint64_t k = 0;
  explicit Loop(const teleop::ExperimentConfig& cfg)
      : m_arm(teleop::SimulatedArm::make_master(cfg)), s_arm(teleop::SimulatedArm::make_slave(cfg)),
        master(std::make_unique<teleop::MasterLoopCore>(cfg, *m_arm, nullptr)),
        slave(std::make_unique<teleop::SlaveLoopCore>(cfg, *s_arm, nullptr)) {}
};

void loop_core_tick(benchmark::State& state, const char* name, Side side) {
  const auto cfg = load(name, kRunS);
  const double dt = 1.0 / cfg.run.rate_hz;
  auto loop = std::make_unique<Loop>(cfg);
  std::vector<double> ticks_us;
  ticks_us.reserve(1 << 20);
  for (auto _ : state) {
    if (static_cast<double>(loop->k) * dt >= kRestartS) loop = std::make_unique<Loop>(cfg);
    const double t = static_cast<double>(loop->k) * dt;
    if (loop->k > 0) {  // each side's first state exists after its first tick
      loop->master->offer(t - dt, dt, loop->slave->theta_ext_hat());
      loop->slave->offer(t - dt, dt, loop->master->q_m());
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (side == Side::kMaster)
      benchmark::DoNotOptimize(loop->master->tick(loop->k));
    else
      benchmark::DoNotOptimize(loop->slave->tick(loop->k));
    const auto t1 = std::chrono::steady_clock::now();
    if (side == Side::kMaster)
      loop->slave->tick(loop->k);
    else
      loop->master->tick(loop->k);
    loop->m_arm->advance(dt);
    loop->s_arm->advance(dt);
    ++loop->k;
    const double s = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(s);
    if (ticks_us.size() < ticks_us.capacity()) ticks_us.push_back(1e6 * s);
  }
  if (ticks_us.empty()) return;
  const auto at = [&](double f) {
    auto it = ticks_us.begin() + static_cast<std::ptrdiff_t>(f * static_cast<double>(ticks_us.size() - 1));
    std::nth_element(ticks_us.begin(), it, ticks_us.end());
    return *it;
  };
  state.counters["median_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["faulted"] = loop->master->faulted() || loop->slave->faulted();
  if (loop->master->faulted() || loop->slave->faulted())
    state.SkipWithError(("a side faulted: " + loop->master->fault() + " " + loop->slave->fault()).c_str());
}
void BM_MasterTick(benchmark::State& s) { loop_core_tick(s, "case1_sine.yaml", Side::kMaster); }
void BM_SlaveTick(benchmark::State& s) { loop_core_tick(s, "case1_sine.yaml", Side::kSlave); }
void BM_MasterTick_Panda(benchmark::State& s) { loop_core_tick(s, "panda_sine.yaml", Side::kMaster); }
void BM_SlaveTick_Panda(benchmark::State& s) { loop_core_tick(s, "panda_sine.yaml", Side::kSlave); }
BENCHMARK(BM_MasterTick)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SlaveTick)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MasterTick_Panda)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SlaveTick_Panda)->UseManualTime()->Unit(benchmark::kMicrosecond);
}  // namespace

BENCHMARK_MAIN();
