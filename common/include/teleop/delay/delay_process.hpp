#pragma once
// Delay processes T(t) of the communication channel (thesis 2.8, 4.4, 5.3; digest section 9).
// Shared by the in-process simulator and channel_shaper. Pure: time is passed in, no clocks.
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "teleop/delay/loss_model.hpp"

namespace teleop {

/// Configuration of one direction's delay process. `kind` selects which fields matter.
struct DelayProcessConfig {
  enum class Kind { kConstant, kUniform, kPiecewise, kSmooth, kTrace };
  Kind kind = Kind::kUniform;
  double value_s = 0.0;     ///< kConstant: the delay
  double min_s = 0.0;       ///< kUniform/kPiecewise/kSmooth: lower bound
  double max_s = 2.0;       ///< kUniform/kPiecewise/kSmooth: upper bound
  double hold_s = 1.0;      ///< kPiecewise: time between redraws
  double max_rate = 0.5;    ///< kSmooth: bound r on |dT/dt|, 0 < r < 1 (order kept)
  std::string trace_path;   ///< kTrace: CSV with header `t,delay` (seconds)
  std::vector<double> trace_t, trace_delay;  ///< kTrace: filled from the CSV by the config loader (or tests)
  double loss = 0.0;        ///< loss_model bernoulli: independent loss probability per sample, in [0, 1)
  LossModelKind loss_model = LossModelKind::kBernoulli;
  GilbertElliottParams ge;          ///< loss_model gilbert_elliott: the two-state chain
  std::vector<OutageWindow> outage; ///< windows of t_send in which every sample is lost (ordered, disjoint)
};

const char* to_string(DelayProcessConfig::Kind kind);

/// T(t): the delay a sample sent at time t receives. Calls come with non-decreasing t_send.
class DelayProcess {
 public:
  virtual ~DelayProcess() = default;
  /// Requested delay in seconds for a sample sent at t_send (seconds since experiment start).
  virtual double delay_at(double t_send) = 0;
  /// Upper bound of any delay this process can return (for sizing buffers).
  virtual double max_delay() const = 0;
};

/// Build the process described by `cfg`, seeded with `seed` (reproducible).
std::unique_ptr<DelayProcess> make_delay_process(const DelayProcessConfig& cfg, std::uint64_t seed);

/// Build the loss model of `cfg` (loss_model, loss or ge, outage), seeded with the direction's loss seed.
LossModel make_loss_model(const DelayProcessConfig& cfg, std::uint64_t seed);

}  // namespace teleop
