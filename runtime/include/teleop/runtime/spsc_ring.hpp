#pragma once
// SpscRing<T>: a bounded single-producer single-consumer queue, preallocated at construction;
// push/pop never allocate, never block and never take a lock (acquire/release indices).
// Used to hand samples from a DDS listener thread to the control loop, and telemetry rows from
// the control loop to a writer thread.
#include <atomic>
#include <cstddef>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace teleop::runtime {

template <typename T>
class SpscRing {
  static_assert(std::is_copy_assignable_v<T>, "SpscRing stores copies");

 public:
  /// Holds up to `capacity` items (rounded up to a power of two).
  explicit SpscRing(std::size_t capacity) {
    if (capacity == 0 || capacity > (std::size_t{1} << 30))
      throw std::invalid_argument("SpscRing: capacity must be in [1, 2^30], got " + std::to_string(capacity));
    std::size_t n = 1;
    while (n < capacity) n <<= 1;
    slots_.resize(n);
    mask_ = n - 1;
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  std::size_t capacity() const { return slots_.size(); }

  /// Producer: false (nothing stored) if the ring is full.
  bool try_push(const T& v) {
    return try_emplace([&v](T& slot, std::size_t) { slot = v; });
  }
  /// Producer: fill(T& slot, std::size_t index) writes the next slot in place before it is
  /// published; index in [0, capacity()) names the slot, for storage a caller keeps beside the
  /// ring (one entry per slot, e.g. Inbox's values). False (fill not called) if the ring is full.
  template <class Fill>
  bool try_emplace(Fill&& fill) {
    const std::size_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_cache_ == slots_.size()) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (h - tail_cache_ == slots_.size()) return false;
    }
    fill(slots_[h & mask_], h & mask_);
    head_.store(h + 1, std::memory_order_release);
    return true;
  }

  /// Consumer: the oldest item, or nullptr if empty. Valid until pop().
  const T* front() {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (t == head_cache_) return nullptr;
    }
    return &slots_[t & mask_];
  }
  /// Consumer: drops the item front() returned (call only after a non-null front()).
  void pop() { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }
  /// Consumer: copies and removes the oldest item; false if empty.
  bool try_pop(T& out) {
    const T* f = front();
    if (!f) return false;
    out = *f;
    pop();
    return true;
  }
  /// Items queued now (exact from either side's own point of view, approximate otherwise).
  std::size_t size() const { return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire); }

 private:
  static constexpr std::size_t kLine = 64;
  std::vector<T> slots_;
  std::size_t mask_ = 0;
  alignas(kLine) std::atomic<std::size_t> head_{0};  // written by the producer
  std::size_t tail_cache_ = 0;                       // producer's view of tail_
  alignas(kLine) std::atomic<std::size_t> tail_{0};  // written by the consumer
  std::size_t head_cache_ = 0;                       // consumer's view of head_
};

}  // namespace teleop::runtime
