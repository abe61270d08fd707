#pragma once
// Inbox<N>: samples handed from a DDS listener (the single producer, on Cyclone's receive thread)
// to the control loop (the single consumer) through a preallocated SpscRing. The producer
// validates (sample_check.hpp) and stamps the arrival time; the loop, at tick k, consumes only
// the samples that had arrived by the tick's nominal time t_k, so a tick run late after a stall
// sees what an on-time tick would have seen. Counters are atomics readable from any thread.
#include <array>
#include <atomic>
#include <cstdint>

#include "teleop/runtime/sample_check.hpp"
#include "teleop/runtime/spsc_ring.hpp"

namespace teleop::runtime {

template <int N>
struct Arrival {
  double t_exp = 0.0;      ///< sender's nominal experiment time of the sample (s)
  double t_send = 0.0;     ///< sender's source stamp as experiment time (s)
  double t_arrival = 0.0;  ///< receiver's experiment time at arrival (s)
  std::uint64_t seq = 0;
  std::uint32_t flags = 0;  ///< the wire's FLAG_*: an end-of-stream marker carries no values
  std::array<double, N> values{};
};

template <int N>
class Inbox {
 public:
  using Item = Arrival<N>;
  explicit Inbox(std::size_t capacity) : ring_(capacity) {}

  // ---- producer (one thread) ----
  /// Queues a valid sample; false (counted as overflow) when the ring is full.
  bool accept(const Item& a) {
    if (ring_.try_push(a)) {
      received_.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
    overflow_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  /// An in-band marker (end of stream): queued in order with the samples, counted apart.
  void accept_marker(const Item& a) {
    if (ring_.try_push(a)) markers_.fetch_add(1, std::memory_order_relaxed);
    else overflow_.fetch_add(1, std::memory_order_relaxed);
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
  SpscRing<Item> ring_;
  std::atomic<std::uint64_t> received_{0}, overflow_{0}, consumed_{0}, markers_{0};
  FaultCounts invalid_;
  std::atomic<std::uint8_t> last_fault_{0};
};

}  // namespace teleop::runtime
