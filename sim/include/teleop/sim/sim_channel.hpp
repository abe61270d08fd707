#pragma once
// One direction of the simulator's channel: its delay line and the samples it holds, packed
// (Sample::pack: n entries per field). Behind a newest-by-stamp receiver (every thesis case) a
// NewestDelayLine holding the packed samples beside its entries; behind latest_arrival, or when a test asks
// for the reference, the shaper's DelayLine with a SamplePool. Chosen once, at construction.
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "teleop/delay/delay_line.hpp"
#include "teleop/delay/newest_delay_line.hpp"
#include "teleop/delay/receiver.hpp"
#include "teleop/sim/sample_pool.hpp"

namespace teleop {

/// Which line a SimChannel runs: kByPolicy (NewestDelayLine behind kNewestByStamp, else DelayLine)
/// or kDelayLine (always DelayLine: the reference the tests compare kByPolicy with).
enum class SimChannelLine { kByPolicy, kDelayLine };

template <typename Sample>
class SimChannel {
 public:
  /// `c`'s delay process and loss model with their seeds, a line of delay_line_capacity(rate_hz,
  /// max delay) samples of n joints.
  SimChannel(const DelayProcessConfig& c, std::uint64_t delay_seed, std::uint64_t loss_seed, double rate_hz, int n,
             ReceiverPolicy policy, SimChannelLine line);
  SimChannel(const SimChannel&) = delete;
  SimChannel& operator=(const SimChannel&) = delete;

  /// Send s (n joints, else std::invalid_argument) at step k, t = k dt; `requested` = T(t).
  /// True on an overflow (the sample is not held).
  /// kQueued (held to its due time), kLost (the loss model) or kOverflow (the line is full).
  ChannelPushResult push(std::uint64_t k, double t, const Sample& s, double& requested);
  /// Step k, t = k dt: every sample due by t offered to `core` (offer_with: unpacked only when
  /// taken into use), then the samples NewestDelayLine dropped at push that are due now counted
  /// stale (core.count_stale), as the receiver would have dropped them.
  template <class Core>
  void release(std::uint64_t k, double t, Core& core);

  bool newest() const { return newest_.has_value(); }
  std::uint64_t lost() const { return newest_ ? newest_->lost() : heap_->lost(); }
  const LossModel& loss_model() const { return newest_ ? newest_->loss_model() : heap_->loss_model(); }
  std::size_t in_flight() const { return newest_ ? newest_->in_flight() : heap_->in_flight(); }
  std::size_t capacity() const { return newest_ ? newest_->capacity() : heap_->capacity(); }

 private:
  int n_;
  std::size_t width_;  // Sample::packed_size(n_)
  std::optional<NewestDelayLine> newest_;  // holding the samples packed
  std::optional<DelayLine<std::uint32_t>> heap_;  // else: the payload is a pool_ slot
  std::optional<SamplePool<Sample>> pool_;
};

// ---- implementation ----
template <typename Sample>
SimChannel<Sample>::SimChannel(const DelayProcessConfig& c, std::uint64_t delay_seed, std::uint64_t loss_seed,
                               double rate_hz, int n, ReceiverPolicy policy, SimChannelLine line)
    : n_(n), width_(static_cast<std::size_t>(Sample::packed_size(n))) {
  if (n < 1) throw std::invalid_argument("SimChannel: joints must be >= 1, got " + std::to_string(n));
  const std::size_t capacity = delay_line_capacity(rate_hz, make_delay_process(c, 0)->max_delay());
  if (line == SimChannelLine::kByPolicy && policy == ReceiverPolicy::kNewestByStamp) {
    newest_.emplace(make_delay_process(c, delay_seed), make_loss_model(c, loss_seed), capacity, 1.0 / rate_hz,
                    width_);
  } else {
    heap_.emplace(make_delay_process(c, delay_seed), make_loss_model(c, loss_seed), capacity);
    pool_.emplace(capacity + 1, n);  // + the sample being pushed
  }
}

template <typename Sample>
ChannelPushResult SimChannel<Sample>::push(std::uint64_t k, double t, const Sample& s, double& requested) {
  if (newest_) {
    if (s.q.size() != n_)
      throw std::invalid_argument("SimChannel: a sample of " + std::to_string(s.q.size()) + " joints on a line of " +
                                  std::to_string(n_));
    const auto r = newest_->push(t, k, &requested);
    if (r == ChannelPushResult::kQueued) s.pack(newest_->last_payload(), n_);
    return r;
  }
  const std::uint32_t slot = pool_->put(s);
  const auto r = heap_->push(t, t, k, slot, &requested);
  if (r != ChannelPushResult::kQueued) pool_->release(slot);
  return r;
}

template <typename Sample>
template <class Core>
void SimChannel<Sample>::release(std::uint64_t k, double t, Core& core) {
  if (newest_) {
    const std::uint64_t stale = newest_->release_step(k, [&](const NewestDelayLine::Entry& e, const double* packed) {
      core.offer_with(e.t_send, t - e.t_send, [&](Sample& s) { s.unpack(packed, n_); });
    });
    core.count_stale(stale);
    return;
  }
  heap_->release_due(t, [&](const DelayLine<std::uint32_t>::Entry& e) {
    core.offer_with(e.t_send, t - e.t_send, [&](Sample& s) { pool_->get(e.payload, s); });
    pool_->release(e.payload);
  });
}

}  // namespace teleop
