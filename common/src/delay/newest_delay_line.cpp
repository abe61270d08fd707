#include "teleop/delay/newest_delay_line.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace teleop {

NewestDelayLine::NewestDelayLine(std::unique_ptr<DelayProcess> process, LossModel loss, std::size_t capacity,
                                 double dt, std::size_t payload_width)
    : admit_("NewestDelayLine", std::move(process), std::move(loss), capacity),
      dt_(dt),
      rate_(1.0 / dt),
      slots_(capacity),
      used_(std::min<std::size_t>(capacity, 256)),
      width_(payload_width) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("NewestDelayLine: dt must be finite and > 0 (got " + std::to_string(dt) + ")");
  if (capacity > kMaxDelayLineSamples)
    throw std::invalid_argument("NewestDelayLine: capacity " + std::to_string(capacity) + " above " +
                                std::to_string(kMaxDelayLineSamples));
  // A dropped sample is due within max_delay of its push: steps ahead of next_step_, plus rounding.
  const double horizon = std::ceil(admit_.process().max_delay() / dt) + 3.0;
  if (!(horizon <= static_cast<double>(kMaxDelayLineSamples)))
    throw std::invalid_argument("NewestDelayLine: max delay / dt = " + std::to_string(horizon) + " steps above " +
                                std::to_string(kMaxDelayLineSamples));
  if (payload_width > 1024)
    throw std::invalid_argument("NewestDelayLine: payload_width " + std::to_string(payload_width) + " above 1024");
  ring_.reset(new Entry[slots_]);
  payload_.reset(new double[slots_ * width_]);
  span_ = static_cast<std::size_t>(horizon);
  due_drops_.reset(new std::uint32_t[span_]());
}

void NewestDelayLine::drop_back() {
  back_ = prev(back_);
  --held_;
  const double due = ring_[back_].due;
  // Its release step: the first m >= next_step_ with due <= m dt, found by release_step's own
  // comparison from an estimate (due / dt, truncated), whatever the rounding of the estimate.
  const auto n = static_cast<std::int64_t>(next_step_);
  const auto span = static_cast<std::int64_t>(span_);
  const double x = due * rate_;
  if (!(x < static_cast<double>(n + span))) fail_due(due);
  std::int64_t m = x > static_cast<double>(n) ? static_cast<std::int64_t>(x) : n;
  while (m > n && due <= static_cast<double>(m - 1) * dt_) --m;
  while (!(due <= static_cast<double>(m) * dt_)) ++m;
  if (m - n >= span) fail_due(due);
  auto i = static_cast<std::size_t>(m - n) + due_head_;
  if (i >= span_) i -= span_;
  ++due_drops_[i];
  ++dropped_pending_;
}

NewestDelayLine::PushResult NewestDelayLine::push(double t_send, std::uint64_t seq, double* requested_out) {
  if (!(t_send > last_send_)) fail_stamp(t_send);
  last_send_ = t_send;
  double requested = 0.0;
  const PushResult r = admit_.admit(t_send, in_flight(), requested);
  if (requested_out) *requested_out = requested;
  if (r != PushResult::kQueued) return r;
  const double due = channel_due(t_send, requested, t_send);
  while (held_ != 0 && ring_[prev(back_)].due > due) drop_back();  // strictly: a tie releases in push order
  if (held_ == used_) grow();  // held_ < capacity = slots_ here: the admission refused a full line
  ring_[back_] = Entry{t_send, due, seq};
  if (++back_ == used_) back_ = 0;
  ++held_;
  return r;
}

void NewestDelayLine::grow() {
  const std::size_t size = std::min(2 * used_, slots_);
  if (front_ == 0) {  // [0, used_) in order: the new slots follow
    back_ = used_;
  } else {  // [front_, used_) then [0, back_ = front_): the first part moves to the new end
    const std::size_t moved = size - used_;
    std::copy_backward(ring_.get() + front_, ring_.get() + used_, ring_.get() + size);
    std::copy_backward(payload_.get() + front_ * width_, payload_.get() + used_ * width_,
                       payload_.get() + size * width_);
    front_ += moved;
  }
  used_ = size;
}

void NewestDelayLine::fail_step(std::uint64_t k) const {
  throw std::logic_error("NewestDelayLine: release at step " + std::to_string(k) + ", expected " +
                         std::to_string(next_step_));
}

void NewestDelayLine::fail_stamp(double t_send) const {
  throw std::invalid_argument("NewestDelayLine: t_send " + std::to_string(t_send) + " not above the last " +
                              std::to_string(last_send_));
}

void NewestDelayLine::fail_due(double due) {
  throw std::logic_error("NewestDelayLine: a sample due at " + std::to_string(due) +
                         " s, beyond the process's max delay");
}

}  // namespace teleop
