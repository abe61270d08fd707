#include "teleop/plant/human_operator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace teleop {

HumanOperator::HumanOperator(const HumanInputConfig& cfg) : cfg_(cfg), sine_(cfg.amplitude.size()) {
  constexpr double kTwoPi = 6.283185307179586;
  for (double T : cfg_.period_s) w_.push_back(kTwoPi / T);
  if (cfg_.kind == HumanInputConfig::Kind::kCsv) {
    if (cfg_.csv_t.empty() || cfg_.csv_t.size() != cfg_.csv_tau.size())
      throw std::invalid_argument("HumanOperator: csv input has no samples (human.csv_path)");
  }
}

JointVec HumanOperator::torque(double t) const {
  const int n = static_cast<int>(cfg_.amplitude.size());
  JointVec tau(n);
  for (int j = 0; j < n; ++j) {
    const double a = cfg_.amplitude[j];
    double v = 0.0;
    switch (cfg_.kind) {
      case HumanInputConfig::Kind::kSine: v = a * sine_[j](w_[j] * t); break;
      case HumanInputConfig::Kind::kSquare: {
        const double s = sine_[j](w_[j] * t);
        v = a * ((s > 0.0) - (s < 0.0));
        break;
      }
      case HumanInputConfig::Kind::kStep: v = t >= cfg_.step_time_s[j] ? a : 0.0; break;
      case HumanInputConfig::Kind::kZero: v = 0.0; break;
      case HumanInputConfig::Kind::kCsv: {
        const auto& ts = cfg_.csv_t;
        if (t <= ts.front()) { v = cfg_.csv_tau.front()[j]; break; }
        if (t >= ts.back()) { v = cfg_.csv_tau.back()[j]; break; }
        const auto it = std::upper_bound(ts.begin(), ts.end(), t);
        const std::size_t k = static_cast<std::size_t>(it - ts.begin());
        const double f = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
        v = cfg_.csv_tau[k - 1][j] + f * (cfg_.csv_tau[k][j] - cfg_.csv_tau[k - 1][j]);
        break;
      }
    }
    tau(j) = v + (cfg_.kind == HumanInputConfig::Kind::kZero ? 0.0 : cfg_.offset[j]);
  }
  return tau;
}

}  // namespace teleop
