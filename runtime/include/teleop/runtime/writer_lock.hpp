#pragma once
// WriterLock: one writer per stream (issue 6 §1). The first writer instance (DDS publication
// handle) a receiver accepts is locked; samples of any other handle are refused and counted
// ("foreign_writer") until release() (the locked writer is gone, or its stream ended), after
// which the next writer accepted is locked. accept() runs on the listener thread; release() and
// the counters may be called from any thread. Lock-free, no allocation.
#include <atomic>
#include <cstdint>

namespace teleop::runtime {

class WriterLock {
 public:
  enum class Result : std::uint8_t {
    kLocked,   ///< the locked writer
    kNewLock,  ///< no writer was locked: this one is now (its stream starts afresh)
    kForeign,  ///< another writer is locked: refuse the sample
  };
  static constexpr std::uint64_t kNone = 0;  ///< DDS instance handles are never 0

  Result accept(std::uint64_t handle) {
    std::uint64_t cur = locked_.load(std::memory_order_acquire);
    if (handle != kNone && cur == handle) return Result::kLocked;
    if (handle != kNone && cur == kNone && locked_.compare_exchange_strong(cur, handle, std::memory_order_acq_rel)) {
      locks_.fetch_add(1, std::memory_order_relaxed);
      return Result::kNewLock;
    }
    foreign_.fetch_add(1, std::memory_order_relaxed);
    return Result::kForeign;
  }
  /// True if another writer than `handle` is locked (counted as a refused sample, as accept()
  /// counts it); never takes the lock. For a sample refused before accept() would see it.
  bool refuses(std::uint64_t handle) {
    const std::uint64_t cur = locked_.load(std::memory_order_acquire);
    if (cur == kNone || cur == handle) return false;
    foreign_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  /// Frees the stream for the next writer. True if a writer was locked.
  bool release() {
    if (locked_.exchange(kNone, std::memory_order_acq_rel) == kNone) return false;
    releases_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  /// Releases only if `handle` is the locked writer (a writer-lost event for another one is ignored).
  bool release_if(std::uint64_t handle) {
    std::uint64_t cur = handle;
    if (handle == kNone || !locked_.compare_exchange_strong(cur, kNone, std::memory_order_acq_rel)) return false;
    releases_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }

  std::uint64_t locked() const { return locked_.load(std::memory_order_acquire); }  ///< kNone: free
  std::uint64_t locks() const { return locks_.load(std::memory_order_relaxed); }
  std::uint64_t releases() const { return releases_.load(std::memory_order_relaxed); }
  std::uint64_t foreign() const { return foreign_.load(std::memory_order_relaxed); }  ///< refused samples

 private:
  std::atomic<std::uint64_t> locked_{kNone}, locks_{0}, releases_{0}, foreign_{0};
};

}  // namespace teleop::runtime
