#include "teleop/delay/constant_delay.hpp"

#include "param_check.hpp"

namespace teleop {

ConstantDelay::ConstantDelay(double value_s) : value_s_(value_s) {
  detail::require_finite_nonneg("ConstantDelay", "value_s", value_s);
}

double ConstantDelay::delay_at(double /*t_send*/) { return value_s_; }

}  // namespace teleop
