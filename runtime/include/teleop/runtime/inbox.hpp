#pragma once
// Inbox: samples handed from a DDS listener (the single producer, on Cyclone's receive thread)
// to the control loop (the single consumer) through a preallocated SpscRing. The producer
// validates (sample_check.hpp) and stamps the arrival time; the loop, at tick k, consumes only
// the samples that had arrived by the tick's nominal time t_k, so a tick run late after a stall
// sees what an on-time tick would have seen. Counters are atomics readable from any thread.
// Sized at construction: `width` values per sample (the codec's fields x the arm's n joints,
// given at run time), `capacity` samples. Each slot's values live in one slab allocated here
// (capacity x width doubles, beside the ring of headers), so a slot costs sizeof(Arrival) + 8 width
// bytes: 56 + 48 = 104 B for the 2-link's MasterState (6 values), 56 + 224 = 280 B for a 7-joint
// SlaveState (28). A fixed array of the largest width (4 fields x 16 joints = 64 doubles) would
// cost 568 B in every slot of every stream, 16384-slot node inbox: 9.3 MB instead of 1.7 MB for
// the 2-link. Nothing is allocated after construction, on either thread.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "teleop/runtime/sample_check.hpp"
#include "teleop/runtime/spsc_ring.hpp"

namespace teleop::runtime {

/// One received sample: its header and a view of its `width` values (going in: the listener's
/// buffer; coming out of an Inbox: the slot's own storage, valid during the drain callback).
struct Arrival {
  double t_exp = 0.0;      ///< sender's nominal experiment time of the sample (s)
  double t_send = 0.0;     ///< sender's source stamp as experiment time (s)
  double t_arrival = 0.0;  ///< receiver's experiment time at arrival (s)
  std::uint64_t seq = 0;
  std::uint32_t flags = 0;  ///< the wire's FLAG_*: an end-of-stream marker carries no values
  std::uint32_t width = 0;  ///< values at `values`
  const double* values = nullptr;
  /// Set by SampleGate: samples of the stream were refused after the one queued before this one
  /// (this sample is not continuous with it: the slave fades its step, ReferenceStepFade).
  bool after_refusal = false;
};

class Inbox {
 public:
  using Item = Arrival;
  /// Up to `capacity` samples (rounded up to a power of two) of `width` values each (width >= 1).
  Inbox(std::size_t capacity, std::uint32_t width) : ring_(capacity), width_(width) {
    if (width == 0) throw std::invalid_argument("Inbox: width must be >= 1 value per sample");
    values_.assign(ring_.capacity() * width, 0.0);
  }
  Inbox(const Inbox&) = delete;
  Inbox& operator=(const Inbox&) = delete;

  std::uint32_t width() const { return width_; }

  // ---- producer (one thread) ----
  /// Queues a valid sample of width() values; false when the ring is full (counted as overflow)
  /// or the sample has another width (counted invalid as wrong_count: never truncated or padded).
  bool accept(const Item& a) {
    if (a.width != width_ || a.values == nullptr) {
      reject(SampleFault::kCount);
      return false;
    }
    if (ring_.try_emplace([&](Item& slot, std::size_t i) { store(slot, i, a); })) {
      received_.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
    overflow_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  /// An in-band marker (end of stream): queued in order with the samples, counted apart; its
  /// values (if any) are not kept.
  void accept_marker(const Item& a) {
    Item m = a;
    m.width = 0;
    if (ring_.try_emplace([&](Item& slot, std::size_t i) { store(slot, i, m); }))
      markers_.fetch_add(1, std::memory_order_relaxed);
    else
      overflow_.fetch_add(1, std::memory_order_relaxed);
  }
  void reject(SampleFault f) {
    invalid_.add(f);
    last_fault_.store(static_cast<std::uint8_t>(f), std::memory_order_relaxed);
  }

  // ---- consumer (the loop) ----
  /// Calls f(const Item&) for each queued sample with t_arrival <= t, oldest first, and removes
  /// it. Returns how many. Never blocks, never allocates.
  template <class F>
  std::size_t drain_until(double t, F&& f) {
    std::size_t n = 0;
    while (const Item* a = ring_.front()) {
      if (a->t_arrival > t) break;
      f(*a);
      ring_.pop();
      ++n;
    }
    consumed_.fetch_add(n, std::memory_order_relaxed);
    return n;
  }

  // ---- counters ----
  std::uint64_t received() const { return received_.load(std::memory_order_relaxed); }  ///< valid, queued
  std::uint64_t overflow() const { return overflow_.load(std::memory_order_relaxed); }  ///< valid, ring full
  std::uint64_t markers() const { return markers_.load(std::memory_order_relaxed); }  ///< markers queued
  std::uint64_t consumed() const { return consumed_.load(std::memory_order_relaxed); }
  std::uint64_t invalid(SampleFault f) const { return invalid_.get(f); }
  std::uint64_t invalid_total() const { return invalid_.total(); }
  const FaultCounts& invalid_counts() const { return invalid_; }
  SampleFault last_fault() const { return static_cast<SampleFault>(last_fault_.load(std::memory_order_relaxed)); }
  std::size_t pending() const { return ring_.size(); }

 private:
  // Producer: the header into the slot, the values into the slot's part of the slab.
  void store(Item& slot, std::size_t i, const Item& a) {
    double* dst = values_.data() + i * width_;
    if (a.width > 0) std::copy(a.values, a.values + a.width, dst);
    slot = a;
    slot.values = dst;
  }

  SpscRing<Item> ring_;
  const std::uint32_t width_;
  std::vector<double> values_;  // ring_.capacity() x width_, slot i at i * width_
  std::atomic<std::uint64_t> received_{0}, overflow_{0}, consumed_{0}, markers_{0};
  FaultCounts invalid_;
  std::atomic<std::uint8_t> last_fault_{0};
};

}  // namespace teleop::runtime
