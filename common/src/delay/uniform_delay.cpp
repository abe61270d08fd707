#include "teleop/delay/uniform_delay.hpp"

#include "param_check.hpp"
#include "random_draw.hpp"

namespace teleop {

UniformDelay::UniformDelay(double min_s, double max_s, std::uint64_t seed)
    : min_s_(min_s), max_s_(max_s), rng_(seed) {
  detail::require_bounds("UniformDelay", min_s, max_s);
}

double UniformDelay::delay_at(double /*t_send*/) {
  return detail::uniform_draw(rng_, min_s_, max_s_);
}

}  // namespace teleop
