#pragma once
// T(t) from a recorded trace: linear interpolation of (t_i, T_i); before the first point the first
// value is held, after the last point the last value.
#include <cstddef>
#include <vector>

#include "teleop/delay/delay_process.hpp"

namespace teleop {

class TraceDelay final : public DelayProcess {
 public:
  /// Throws std::invalid_argument unless t and delay have the same non-zero length, t is finite and
  /// strictly increasing, and every delay is finite and >= 0.
  TraceDelay(std::vector<double> t, std::vector<double> delay);
  /// Any order of t_send is accepted (a cursor makes non-decreasing calls O(1) amortised).
  double delay_at(double t_send) override;
  double max_delay() const override { return max_delay_; }

 private:
  std::vector<double> t_, d_;
  double max_delay_ = 0.0;
  std::size_t i_ = 0;  ///< cursor: t_[i_] <= last t < t_[i_ + 1]
};

}  // namespace teleop
