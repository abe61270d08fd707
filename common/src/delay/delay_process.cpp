#include "teleop/delay/delay_process.hpp"

#include <stdexcept>
#include <string>

#include "teleop/delay/constant_delay.hpp"
#include "teleop/delay/piecewise_delay.hpp"
#include "teleop/delay/smooth_delay.hpp"
#include "teleop/delay/trace_delay.hpp"
#include "teleop/delay/uniform_delay.hpp"

namespace teleop {

const char* to_string(DelayProcessConfig::Kind kind) {
  switch (kind) {
    case DelayProcessConfig::Kind::kConstant: return "constant";
    case DelayProcessConfig::Kind::kUniform: return "uniform";
    case DelayProcessConfig::Kind::kPiecewise: return "piecewise";
    case DelayProcessConfig::Kind::kSmooth: return "smooth";
    case DelayProcessConfig::Kind::kTrace: return "trace";
  }
  return "unknown";
}

std::unique_ptr<DelayProcess> make_delay_process(const DelayProcessConfig& cfg, std::uint64_t seed) {
  using Kind = DelayProcessConfig::Kind;
  switch (cfg.kind) {
    case Kind::kConstant: return std::make_unique<ConstantDelay>(cfg.value_s);
    case Kind::kUniform: return std::make_unique<UniformDelay>(cfg.min_s, cfg.max_s, seed);
    case Kind::kPiecewise:
      return std::make_unique<PiecewiseDelay>(cfg.min_s, cfg.max_s, cfg.hold_s, seed);
    case Kind::kSmooth: return std::make_unique<SmoothDelay>(cfg.min_s, cfg.max_s, cfg.max_rate, seed);
    case Kind::kTrace:
      if (cfg.trace_t.empty() && cfg.trace_delay.empty())
        throw std::invalid_argument("make_delay_process: trace kind with no points loaded (trace_path '" +
                                    cfg.trace_path + "')");
      return std::make_unique<TraceDelay>(cfg.trace_t, cfg.trace_delay);
  }
  throw std::invalid_argument("make_delay_process: unknown kind " +
                              std::to_string(static_cast<int>(cfg.kind)));
}

LossModel make_loss_model(const DelayProcessConfig& cfg, std::uint64_t seed) {
  if (cfg.loss_model == LossModelKind::kGilbertElliott) return LossModel::gilbert_elliott(cfg.ge, seed, cfg.outage);
  return LossModel::bernoulli(cfg.loss, seed, cfg.outage);
}

}  // namespace teleop
