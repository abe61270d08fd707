#pragma once
// T independent per sample, uniform in [min_s, max_s] (digest section 9: gives a small
// effective delay behind a newest-by-stamp receiver).
#include <cstdint>
#include <random>

#include "teleop/delay/delay_process.hpp"

namespace teleop {

class UniformDelay final : public DelayProcess {
 public:
  /// Throws std::invalid_argument unless 0 <= min_s <= max_s, both finite.
  UniformDelay(double min_s, double max_s, std::uint64_t seed);
  double delay_at(double t_send) override;
  double max_delay() const override { return max_s_; }

 private:
  double min_s_, max_s_;
  std::mt19937_64 rng_;
};

}  // namespace teleop
