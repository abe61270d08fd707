// The serial-chain model on the shipped 7-DOF Panda (models/panda.urdf): one regressor
// Y(q, qdot, qdot_o, qddot_o) (7 x 70), one inverse dynamics, one forward dynamics (M by unit
// accelerations + LDLT), M and C. Run: build/bench/bench_serial_chain
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "teleop/model/serial_chain.hpp"
#include "teleop/model/urdf_chain.hpp"

namespace {

using teleop::JointVec;

const teleop::SerialChain& panda() {
  static const teleop::SerialChain c =
      teleop::load_urdf_chain(std::string(TELEOP_SOURCE_DIR) + "/models/panda.urdf", "panda_link0", "panda_link8");
  return c;
}

JointVec random_vec(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  JointVec v(panda().n);
  for (int i = 0; i < v.size(); ++i) v(i) = u(rng);
  return v;
}

struct State {
  std::mt19937_64 rng{1};
  JointVec q = random_vec(rng, 2.0), qd = random_vec(rng, 1.0), qo = random_vec(rng, 1.0), ao = random_vec(rng, 3.0);
};

void BM_chain_regressor(benchmark::State& st) {
  teleop::ChainData d(panda());
  State s;
  for (auto _ : st) benchmark::DoNotOptimize(teleop::chain_regressor(panda(), d, s.q, s.qd, s.qo, s.ao).data());
}
void BM_chain_inverse_dynamics(benchmark::State& st) {
  teleop::ChainData d(panda());
  State s;
  for (auto _ : st)
    benchmark::DoNotOptimize(teleop::chain_inverse_dynamics(panda(), d, s.q, s.qd, s.qo, s.ao, panda().pi).data());
}
void BM_chain_forward_dynamics(benchmark::State& st) {
  teleop::ChainData d(panda());
  State s;
  for (auto _ : st)
    benchmark::DoNotOptimize(teleop::chain_forward_dynamics(panda(), d, s.q, s.qd, s.ao, panda().pi, true).data());
}
void BM_chain_inertia(benchmark::State& st) {
  teleop::ChainData d(panda());
  State s;
  for (auto _ : st) benchmark::DoNotOptimize(teleop::chain_inertia(panda(), d, s.q, panda().pi).data());
}
void BM_chain_coriolis(benchmark::State& st) {
  teleop::ChainData d(panda());
  State s;
  for (auto _ : st) benchmark::DoNotOptimize(teleop::chain_coriolis(panda(), d, s.q, s.qd, panda().pi).data());
}

}  // namespace

BENCHMARK(BM_chain_regressor);
BENCHMARK(BM_chain_inverse_dynamics);
BENCHMARK(BM_chain_forward_dynamics);
BENCHMARK(BM_chain_inertia);
BENCHMARK(BM_chain_coriolis);
BENCHMARK_MAIN();
