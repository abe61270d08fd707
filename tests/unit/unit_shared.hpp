#pragma once
// Tests only: the constants and small helpers several test files share (tests/unit, tests/sim and
// the node tests of tests/dds). Their files build as one executable per directory in unity batches
// (tests/CMakeLists.txt), where two files' anonymous namespaces are one namespace: what more than
// one file needs is defined here once, and a file takes it into its own anonymous namespace with a
// using-declaration.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "teleop/config/config_loader.hpp"

namespace teleop::test {

inline constexpr double kDt = 1e-3;  ///< the period of the 1 kHz loops and streams the tests use (s)
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();
/// The thesis's two_link arm (the defaults' and case1's): n = 2, theta = [th1..th5] (4.3).
inline constexpr int kTwoLinkJoints = 2, kTwoLinkParams = 5;
/// The shipped configs.
inline const std::string kConfigDir = std::string(TELEOP_SOURCE_DIR) + "/config";

/// The next double above / below x.
inline double next_up(double x) { return std::nextafter(x, kInf); }
inline double next_down(double x) { return std::nextafter(x, -kInf); }

/// |a - b| in units in the last place of b.
inline double ulps(double a, double b) {
  const double ulp = next_up(std::fabs(b)) - std::fabs(b);
  return std::fabs(a - b) / ulp;
}

/// A whole file's bytes.
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// --set overrides: smooth random delays both ways (channel.*.process=smooth).
inline const std::vector<std::string> kSmooth = {"channel.forward.process=smooth", "channel.backward.process=smooth"};

/// Case 1 (config/case1_sine.yaml) for 10 s with a 2 s window, then `extra` (--set k=v).
inline ExperimentConfig case1_10s(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"run.duration_s=10", "run.window_s=2"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_experiment_config(kConfigDir + "/case1_sine.yaml", sets);
}

}  // namespace teleop::test
