#pragma once
// The samples held by one of the simulator's DelayLines (SimChannel's latest_arrival path: the
// newest-by-stamp path's NewestDelayLine holds its samples itself). The line's heap orders small
// entries whose payload is an index into this pool, and the pool keeps each sample packed (Sample::pack:
// its fields' n entries, no capacity padding): 13 doubles for a 2-joint BackwardSample instead of
// the ~0.7 KB of a capacity-sized one, so a run touches few pages and a put copies little.
// channel_shaper keeps its samples apart from its line the same way. Storage is allocated at
// construction (the line's capacity plus the one sample being pushed, not zero-filled: pages are
// touched as slots are first used), so put/get/release never allocate.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace teleop {

template <typename Sample>
class SamplePool {
 public:
  /// `capacity` slots of samples with n joints.
  SamplePool(std::size_t capacity, int n) : capacity_(capacity), n_(n), width_(Sample::packed_size(n)) {
    if (capacity == 0 || capacity >= UINT32_MAX)
      throw std::invalid_argument("SamplePool: capacity must be in [1, 2^32-1), got " + std::to_string(capacity));
    if (n < 1) throw std::invalid_argument("SamplePool: joints must be >= 1, got " + std::to_string(n));
    values_.reset(new double[capacity * width_]);
    free_.reserve(capacity);
  }

  /// s (n joints, else std::invalid_argument) packed into a free slot; its index. Throws
  /// std::length_error when every slot is in use.
  std::uint32_t put(const Sample& s) {
    if (s.q.size() != n_)
      throw std::invalid_argument("SamplePool: a sample of " + std::to_string(s.q.size()) + " joints in a pool of " +
                                  std::to_string(n_));
    std::uint32_t i;
    if (!free_.empty()) {
      i = free_.back();
      free_.pop_back();
    } else if (used_ < capacity_) {
      i = static_cast<std::uint32_t>(used_++);
    } else {
      throw std::length_error("SamplePool: all " + std::to_string(capacity_) + " slots in use");
    }
    s.pack(values_.get() + static_cast<std::size_t>(i) * width_, n_);
    return i;
  }
  /// The sample in slot i, unpacked into `out` (its fields resized to n: no allocation).
  void get(std::uint32_t i, Sample& out) const { out.unpack(values_.get() + static_cast<std::size_t>(i) * width_, n_); }
  void release(std::uint32_t i) { free_.push_back(i); }
  std::size_t in_use() const { return used_ - free_.size(); }
  int joints() const { return n_; }

 private:
  std::size_t capacity_;
  int n_;
  std::size_t width_;
  std::unique_ptr<double[]> values_;  // capacity_ rows of width_ doubles
  std::size_t used_ = 0;              // slots handed out at least once (the rest never touched)
  std::vector<std::uint32_t> free_;
};

}  // namespace teleop
