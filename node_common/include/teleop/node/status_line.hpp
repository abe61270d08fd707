#pragma once
// The node's one-line status (status.txt, read by the launchers' progress line, about once a second):
// "t=<s> <err>=<joint 1>,...,<joint n> <theta>=<B>,<K>,<C> <delay>=<s>", every joint of the arm.
#include <cstdio>
#include <string>

#include "teleop/types.hpp"

namespace teleop::node {

/// err_name: e_pm / e_ps (per joint, n from the model); theta: theta_ext (B, K, C of (3.43)).
template <class Theta>
std::string status_line(double t, const char* err_name, const JointVec& err, const char* theta_name,
                        const Theta& theta, const char* delay_name, double delay_s) {
  char b[96];
  std::snprintf(b, sizeof b, "t=%.3f %s=", t, err_name);
  std::string s = b;
  for (Eigen::Index j = 0; j < err.size(); ++j) {
    std::snprintf(b, sizeof b, j == 0 ? "%.3e" : ",%.3e", err[j]);
    s += b;
  }
  std::snprintf(b, sizeof b, " %s=%.4g,%.4g,%.4g %s=%.4f", theta_name, theta[0], theta[1], theta[2], delay_name,
                delay_s);
  return s + b;
}

}  // namespace teleop::node
