#pragma once
// The simulator's delay line in front of a newest-by-stamp receiver (ReceiverPolicy::kNewestByStamp):
// the same delay and loss draws, capacity rule, release times, in-flight and stale counts as
// DelayLine + LatestSampleReceiver, with the held samples in a FIFO instead of a heap.
// Exact because a sample due strictly after a later-pushed one is released after it (DelayLine's
// order is (due, push order)) and then always arrives stale: it is dropped at push and counted in
// flight, then stale, at the step DelayLine would release it. The samples still held rise in both
// push order and due, so a push pops the back while back.due > due and a release pops the front.
// Releases come once per step k at t = k dt (k = 0, 1, 2, ...), the simulator's grid; a sample
// reaches the line when it is sent (in process) and stamps rise strictly (one sample per step), so
// no release is a duplicate. Each held sample has a payload of `payload_width` doubles beside it
// (the simulator's packed samples). The ring uses 256 slots at first and doubles (moving the
// samples) when full, up to the capacity reserved at construction, so a run touches few pages.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>

#include "teleop/delay/channel_admission.hpp"

namespace teleop {

class NewestDelayLine {
 public:
  using PushResult = ChannelPushResult;
  struct Entry {  // trivial: the ring is allocated without being written
    double t_send;  ///< source stamp (s)
    double due;     ///< channel_due(t_send, T(t_send), t_send)
    std::uint64_t seq;
  };

  /// `capacity`: samples in flight at once (held, and dropped but not yet due); `dt`: the step;
  /// `payload_width`: doubles of payload per held sample.
  NewestDelayLine(std::unique_ptr<DelayProcess> process, LossModel loss, std::size_t capacity, double dt,
                  std::size_t payload_width = 0);
  NewestDelayLine(const NewestDelayLine&) = delete;
  NewestDelayLine& operator=(const NewestDelayLine&) = delete;

  /// A sample sent (and arriving) at t_send, above every earlier stamp (else
  /// std::invalid_argument): the admission's draws (ChannelAdmission::admit), then queued at the
  /// back after dropping every held sample due strictly later. `requested_out`: T(t_send).
  PushResult push(double t_send, std::uint64_t seq, double* requested_out = nullptr);
  /// The payload of the sample the last push queued (payload_width doubles, to be written before
  /// the next push or release).
  double* last_payload() { return payload_.get() + prev(back_) * width_; }

  /// Step k (= next_step(), else std::logic_error) at t = k dt: f(const Entry&, const double*
  /// payload) for every held sample with due <= t, in push order (= due order). Returns the samples
  /// dropped at push that DelayLine would release now: the receiver counts them stale (a newer
  /// one came first).
  template <class F>
  std::uint64_t release_step(std::uint64_t k, F&& f);

  std::uint64_t next_step() const { return next_step_; }
  /// Held plus dropped-not-yet-due: DelayLine::in_flight().
  std::size_t in_flight() const { return held_ + dropped_pending_; }
  std::size_t held() const { return held_; }
  /// Slots in use so far (the ring's size now: 256 or the capacity at first, doubled when full).
  std::size_t slots() const { return used_; }
  std::size_t capacity() const { return admit_.capacity(); }
  std::uint64_t pushed() const { return admit_.pushed(); }
  std::uint64_t lost() const { return admit_.lost(); }
  std::uint64_t overflow() const { return admit_.overflow(); }
  /// Samples DelayLine would have released so far (held ones released and dropped ones due).
  std::uint64_t released() const { return released_ + stale_; }
  /// Dropped samples that came due so far (release_step's returns summed).
  std::uint64_t stale() const { return stale_; }
  const LossModel& loss_model() const { return admit_.loss_model(); }

 private:
  std::size_t prev(std::size_t i) const { return i == 0 ? used_ - 1 : i - 1; }
  void drop_back();  // the back sample: counted in flight until its release step
  void grow();       // a full ring: twice the slots (at most slots_), its samples in order
  [[noreturn]] void fail_step(std::uint64_t k) const;  // the errors, out of the hot paths
  [[noreturn]] void fail_stamp(double t_send) const;
  [[noreturn]] static void fail_due(double due);

  ChannelAdmission admit_;  // the delay and loss draws, the capacity rule (shared with DelayLine)
  double dt_, rate_;                 // the step and 1 / dt (an estimate's factor only)
  std::size_t slots_;                // reserved = capacity (held <= in flight <= capacity)
  std::size_t used_;                 // the ring's size now, <= slots_
  std::size_t width_;                // payload doubles per slot
  std::unique_ptr<Entry[]> ring_;    // held samples in [front_, back_), wrapping at used_
  std::unique_ptr<double[]> payload_;  // slot i's payload at i * width_ (not zero-filled)
  std::size_t front_ = 0, back_ = 0, held_ = 0;
  std::size_t span_;                           // steps a dropped sample can be ahead of next_step_
  std::unique_ptr<std::uint32_t[]> due_drops_;  // dropped samples per release step, a ring of span_
  std::size_t due_head_ = 0;                   // due_drops_'s entry of next_step_
  std::size_t dropped_pending_ = 0;
  std::uint64_t next_step_ = 0, released_ = 0, stale_ = 0;
  double last_send_ = -std::numeric_limits<double>::infinity();
};

// ---- implementation (push and the constructor: common/src/delay/newest_delay_line.cpp) ----
template <class F>
std::uint64_t NewestDelayLine::release_step(std::uint64_t k, F&& f) {
  if (k != next_step_) fail_step(k);
  const double t = static_cast<double>(k) * dt_;
  while (held_ != 0 && ring_[front_].due <= t) {
    const std::size_t slot = front_;
    if (++front_ == used_) front_ = 0;
    --held_;
    ++released_;
    f(static_cast<const Entry&>(ring_[slot]), static_cast<const double*>(payload_.get() + slot * width_));
  }
  const std::uint32_t due_now = due_drops_[due_head_];
  due_drops_[due_head_] = 0;
  if (++due_head_ == span_) due_head_ = 0;
  dropped_pending_ -= due_now;
  stale_ += due_now;
  ++next_step_;
  return due_now;
}

}  // namespace teleop
