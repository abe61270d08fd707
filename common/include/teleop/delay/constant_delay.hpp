#pragma once
// T(t) = value_s: a constant channel delay (thesis 2.8 with T1, T2 fixed).
#include "teleop/delay/delay_process.hpp"

namespace teleop {

class ConstantDelay final : public DelayProcess {
 public:
  /// Throws std::invalid_argument unless value_s is finite and >= 0.
  explicit ConstantDelay(double value_s);
  double delay_at(double t_send) override;
  double max_delay() const override { return value_s_; }

 private:
  double value_s_;
};

}  // namespace teleop
