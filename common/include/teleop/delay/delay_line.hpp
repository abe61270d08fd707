#pragma once
// A one-direction delay channel: holds each sample until send time + T(send time), with loss
// decided by a LossModel (Bernoulli or Gilbert-Elliott, plus outage windows).
// Header-only template; storage is reserved up front, so push/release never allocate. The heap
// orders 16-byte keys (due, push order and slot); a held sample's other fields stay in a slab
// slot, so a heap step moves a key, not the sample (the same bytes per held sample as a heap of
// whole entries: a key and a slot without the due).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>
#include <string>
#include <vector>

#include "teleop/delay/channel_admission.hpp"
#include "teleop/delay/delay_process.hpp"
#include "teleop/delay/loss_model.hpp"

namespace teleop {

template <typename Payload>
class DelayLine {
 public:
  struct Entry {
    double t_send = 0.0;     ///< source stamp (s)
    double t_arrival = 0.0;  ///< when the channel received it (s); equals t_send in-process
    double requested = 0.0;  ///< T(t_send) (s)
    double due = 0.0;        ///< t_send + requested, clamped to no earlier than t_arrival
    std::uint64_t seq = 0;
    Payload payload{};
  };
  using PushResult = ChannelPushResult;

  /// `capacity`: samples that may be in flight at once (e.g. rate * max_delay + margin).
  DelayLine(std::unique_ptr<DelayProcess> process, LossModel loss, std::size_t capacity);
  /// Independent loss with probability `loss` (LossModel::bernoulli).
  DelayLine(std::unique_ptr<DelayProcess> process, double loss, std::uint64_t loss_seed, std::size_t capacity)
      : DelayLine(std::move(process), LossModel::bernoulli(loss, loss_seed), capacity) {}

  /// Draw T(t_send) (always, so the delay sequence does not depend on loss), then advance the
  /// loss model once (one sample, in push order) and lose the sample or queue it. kOverflow means
  /// capacity was exceeded: the sample is not queued and overflow() counts it (callers treat it
  /// as an error).
  PushResult push(double t_send, double t_arrival, std::uint64_t seq, const Payload& payload,
                  double* requested_out = nullptr);

  /// An in-band marker (the end of the stream, §2.8's channel carrying its sender's end): no
  /// delay draw (the delay sequence of the samples is unchanged), no loss, no capacity check
  /// (the vector may grow once when the line is full). Its due is the latest due of the entries
  /// held now, no earlier than t_now, and ties release it after them, so it leaves after every
  /// sample queued before it. Returns its due time; pushed(), lost() do not count it.
  double push_marker(double t_send, double t_now, std::uint64_t seq, const Payload& payload);

  /// Call f(const Entry&) for every entry with due <= t_now, in due order (ties by push order).
  template <class F>
  std::size_t release_due(double t_now, F&& f);

  std::optional<double> next_due() const;
  std::size_t in_flight() const { return heap_.size(); }
  std::size_t capacity() const { return admit_.capacity(); }
  std::uint64_t pushed() const { return admit_.pushed(); }
  std::uint64_t lost() const { return admit_.lost(); }
  std::uint64_t released() const { return released_; }
  std::uint64_t overflow() const { return admit_.overflow(); }
  const LossModel& loss_model() const { return admit_.loss_model(); }
  /// Bytes the line holds per sample in flight (its heap key and its slot).
  static constexpr std::size_t bytes_per_held();

 private:
  struct Held {  // an Entry without its due (in the key); a free slot's seq links the next free one
    double t_send, t_arrival, requested;
    std::uint64_t seq;
    Payload payload;
  };
  // (due, order) is a strict total order (order is unique among held samples), so the release
  // sequence is that of any correct min-queue. The order sits in the high 40 bits of order_slot,
  // the slot in the low 24, so comparing order_slot compares the orders.
  struct Key {
    double due;
    std::uint64_t order_slot;
  };
  static constexpr int kSlotBits = 24;
  static constexpr std::uint64_t kSlotMask = (std::uint64_t{1} << kSlotBits) - 1;
  static constexpr std::uint64_t kOrderLimit = std::uint64_t{1} << (64 - kSlotBits);
  static constexpr std::uint32_t kNoSlot = UINT32_MAX;
  struct Later {  // min-heap on (due, order); a functor so the heap operations inline it
    bool operator()(const Key& a, const Key& b) const {
      return a.due > b.due || (a.due == b.due && a.order_slot > b.order_slot);
    }
  };
  void queue(double due, const Held& h);  // into a slot, its key into the heap
  ChannelAdmission admit_;  // the delay and loss draws, the capacity rule
  std::vector<Key> heap_;
  std::vector<Held> slab_;
  std::uint32_t free_ = kNoSlot;  // the first free slot of slab_
  std::uint64_t order_ = 0, released_ = 0;
};

template <typename Payload>
constexpr std::size_t DelayLine<Payload>::bytes_per_held() {
  return sizeof(Key) + sizeof(Held);
}

// ---- implementation ----
template <typename Payload>
DelayLine<Payload>::DelayLine(std::unique_ptr<DelayProcess> process, LossModel loss, std::size_t capacity)
    : admit_("DelayLine", std::move(process), std::move(loss), capacity) {
  if (capacity > kSlotMask / 2)  // room for the markers beyond it
    throw std::invalid_argument("DelayLine: capacity " + std::to_string(capacity) + " above " +
                                std::to_string(kSlotMask / 2));
  heap_.reserve(capacity);
  slab_.reserve(capacity);
}

template <typename Payload>
void DelayLine<Payload>::queue(double due, const Held& h) {
  if (heap_.empty()) order_ = 0;  // orders matter among held samples only
  if (order_ >= kOrderLimit) throw std::length_error("DelayLine: 2^40 samples in flight without a pause");
  std::uint32_t slot = free_;
  if (slot != kNoSlot) {
    free_ = static_cast<std::uint32_t>(slab_[slot].seq);
    slab_[slot] = h;
  } else {
    if (slab_.size() > kSlotMask) throw std::length_error("DelayLine: 2^24 slots in use");
    slot = static_cast<std::uint32_t>(slab_.size());
    slab_.push_back(h);  // within the reserve, but for markers on a full line
  }
  heap_.push_back(Key{due, (order_++ << kSlotBits) | slot});
  std::push_heap(heap_.begin(), heap_.end(), Later{});
}

template <typename Payload>
typename DelayLine<Payload>::PushResult DelayLine<Payload>::push(double t_send, double t_arrival,
                                                                 std::uint64_t seq,
                                                                 const Payload& payload,
                                                                 double* requested_out) {
  double requested = 0.0;
  const PushResult r = admit_.admit(t_send, heap_.size(), requested);
  if (requested_out) *requested_out = requested;
  if (r == PushResult::kQueued)
    queue(channel_due(t_send, requested, t_arrival), Held{t_send, t_arrival, requested, seq, payload});
  return r;
}

template <typename Payload>
double DelayLine<Payload>::push_marker(double t_send, double t_now, std::uint64_t seq, const Payload& payload) {
  double due = t_now;
  for (const Key& k : heap_) due = std::max(due, k.due);  // a min-heap: the latest is anywhere
  queue(due, Held{t_send, t_now, 0.0, seq, payload});
  return due;
}

template <typename Payload>
template <class F>
std::size_t DelayLine<Payload>::release_due(double t_now, F&& f) {
  std::size_t n = 0;
  while (!heap_.empty() && heap_.front().due <= t_now) {
    std::pop_heap(heap_.begin(), heap_.end(), Later{});
    const Key k = heap_.back();
    heap_.pop_back();
    const auto slot = static_cast<std::uint32_t>(k.order_slot & kSlotMask);
    Held& h = slab_[slot];
    const Entry e{h.t_send, h.t_arrival, h.requested, k.due, h.seq, h.payload};
    h.seq = free_;  // the slot is free from here on
    free_ = slot;
    f(e);
    ++n;
  }
  released_ += n;
  return n;
}

template <typename Payload>
std::optional<double> DelayLine<Payload>::next_due() const {
  if (heap_.empty()) return std::nullopt;
  return heap_.front().due;
}

}  // namespace teleop
