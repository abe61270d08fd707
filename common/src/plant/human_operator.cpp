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

double HumanOperator::csv_at(double t, int j) const {
  const auto& ts = cfg_.csv_t;
  if (t <= ts.front()) return cfg_.csv_tau.front()[j];
  if (t >= ts.back()) return cfg_.csv_tau.back()[j];
  const auto it = std::upper_bound(ts.begin(), ts.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - ts.begin());
  const double f = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
  return cfg_.csv_tau[k - 1][j] + f * (cfg_.csv_tau[k][j] - cfg_.csv_tau[k - 1][j]);
}

}  // namespace teleop
