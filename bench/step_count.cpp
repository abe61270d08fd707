// step_count CONFIG WARMUP STEPS [--set k=v ...]: runs WARMUP closed-loop steps, then STEPS more
// inside run_steps(), the function bench/step_instructions.sh counts under callgrind. Not a timing
// benchmark: instruction counts do not drift with this VM's speed (bench_closed_loop times the step).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "teleop/config/config_loader.hpp"
#include "teleop/sim/closed_loop_sim.hpp"

namespace {

// The counted region: callgrind's --toggle-collect names this function.
__attribute__((noinline)) void run_steps(teleop::ClosedLoopSim& sim, long steps) {
  for (long i = 0; i < steps; ++i) sim.step();
}

long parse_count(const char* what, const char* text) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < 0) {
    std::fprintf(stderr, "step_count: %s must be a non-negative integer (got '%s')\n", what, text);
    std::exit(1);
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: step_count CONFIG WARMUP STEPS [--set key=value ...]\n");
    return 1;
  }
  const long warmup = parse_count("WARMUP", argv[2]);
  const long steps = parse_count("STEPS", argv[3]);
  std::vector<std::string> sets;
  for (int i = 4; i < argc; ++i) {
    if (std::string(argv[i]) != "--set" || i + 1 >= argc) {
      std::fprintf(stderr, "step_count: unknown argument '%s' (only --set key=value)\n", argv[i]);
      return 1;
    }
    sets.emplace_back(argv[++i]);
  }
  try {
    const auto cfg = teleop::load_experiment_config(argv[1], sets);
    auto sim = std::make_unique<teleop::ClosedLoopSim>(cfg);
    for (long i = 0; i < warmup; ++i) sim->step();
    run_steps(*sim, steps);
    std::printf("t = %.6f s after %ld steps\n", sim->t(), warmup + steps);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "step_count: %s\n", e.what());
    return 1;
  }
  return 0;
}
