#pragma once
// Helpers of the closed-loop tests: load a shipped config with overrides, run the simulator to
// the end, and the largest entry of a per-joint summary array (null counts as infinite).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "teleop/config/config_loader.hpp"
#include "teleop/sim/closed_loop_sim.hpp"

namespace teleop::test {

inline ExperimentConfig load_shipped(const std::string& name, const std::vector<std::string>& sets = {}) {
  return load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/" + name, sets);
}

inline nlohmann::json run_to_end(const ExperimentConfig& cfg) {
  ClosedLoopSim sim(cfg);
  sim.run(nullptr);
  return sim.summary();
}

inline double max_of(const nlohmann::json& a) {
  double m = 0.0;
  for (const auto& v : a) m = std::max(m, v.is_null() ? INFINITY : v.get<double>());
  return m;
}

}  // namespace teleop::test
