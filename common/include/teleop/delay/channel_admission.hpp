#pragma once
// What every delay line does to a sample before it holds it (DelayLine for the shaper,
// NewestDelayLine for the simulator): draw T(t_send), advance the loss model once, check the
// capacity; and the due time of a held sample. One place, so both lines draw and lose alike.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "teleop/delay/delay_process.hpp"
#include "teleop/delay/loss_model.hpp"

namespace teleop {

/// Memory cap of one delay line, in samples (a sample is ~100 bytes in the simulator and the
/// shaper: ~400 MB). The config loader refuses configs that need more (config/README.md).
constexpr std::size_t kMaxDelayLineSamples = 4'000'000;

/// delay_line_capacity() as a double, so a caller can compare it with the cap before any cast.
inline double delay_line_samples(double rate_hz, double max_delay_s) {
  return std::ceil(rate_hz * (max_delay_s + 1.0)) + 256.0;
}

/// Samples a DelayLine must hold at rate_hz when delays reach max_delay_s: one second of margin
/// plus a fixed slack. Throws std::invalid_argument for a non-positive rate, a bad delay, or a
/// capacity above kMaxDelayLineSamples.
inline std::size_t delay_line_capacity(double rate_hz, double max_delay_s) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw std::invalid_argument("delay_line_capacity: rate_hz must be finite and > 0");
  if (!(max_delay_s >= 0.0) || !std::isfinite(max_delay_s))
    throw std::invalid_argument("delay_line_capacity: max delay must be finite and >= 0");
  const double samples = delay_line_samples(rate_hz, max_delay_s);
  if (samples > static_cast<double>(kMaxDelayLineSamples))
    throw std::invalid_argument("delay_line_capacity: " + std::to_string(samples) + " samples exceed the cap of " +
                                std::to_string(kMaxDelayLineSamples));
  return static_cast<std::size_t>(samples);
}

enum class ChannelPushResult { kQueued, kLost, kOverflow };

/// Due time of a sample: t_send + T(t_send), no earlier than its arrival at the channel.
inline double channel_due(double t_send, double requested, double t_arrival) {
  return std::max(t_send + requested, t_arrival);
}

class ChannelAdmission {
 public:
  /// `capacity`: samples that may be in flight at once (> 0); `line` names the line in errors.
  ChannelAdmission(const char* line, std::unique_ptr<DelayProcess> process, LossModel loss, std::size_t capacity)
      : process_(std::move(process)), loss_(std::move(loss)), capacity_(capacity) {
    if (!process_) throw std::invalid_argument(std::string(line) + ": null delay process");
    if (capacity == 0) throw std::invalid_argument(std::string(line) + ": capacity must be positive");
  }

  /// Draw T(t_send) into `requested` (always, so the delay sequence does not depend on loss), then
  /// advance the loss model once (one sample, in push order); kOverflow when `in_flight` samples
  /// already fill the capacity (overflow() counts it), else kQueued.
  ChannelPushResult admit(double t_send, std::size_t in_flight, double& requested) {
    ++pushed_;
    requested = process_->delay_at(t_send);
    if (loss_.lose(t_send)) return ChannelPushResult::kLost;
    if (in_flight >= capacity_) {
      ++overflow_;
      return ChannelPushResult::kOverflow;
    }
    return ChannelPushResult::kQueued;
  }

  const DelayProcess& process() const { return *process_; }
  std::size_t capacity() const { return capacity_; }
  std::uint64_t pushed() const { return pushed_; }
  std::uint64_t lost() const { return loss_.lost(); }
  std::uint64_t overflow() const { return overflow_; }
  const LossModel& loss_model() const { return loss_; }

 private:
  std::unique_ptr<DelayProcess> process_;
  LossModel loss_;
  std::size_t capacity_;
  std::uint64_t pushed_ = 0, overflow_ = 0;
};

}  // namespace teleop
