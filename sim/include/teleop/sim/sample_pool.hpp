#pragma once
// The samples held by one of the simulator's delay lines. The line's heap orders small entries
// whose payload is an index into this pool, so a heap step moves ~60 bytes instead of a whole
// capacity-sized sample (~0.7 KB); channel_shaper keeps its samples apart from its line the same way.
// Storage is reserved at construction (the line's capacity plus the one sample being pushed), so
// put/release never allocate.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace teleop {

template <typename Sample>
class SamplePool {
 public:
  explicit SamplePool(std::size_t capacity) : capacity_(capacity) {
    if (capacity == 0 || capacity >= UINT32_MAX)
      throw std::invalid_argument("SamplePool: capacity must be in [1, 2^32-1), got " + std::to_string(capacity));
    samples_.reserve(capacity);
    free_.reserve(capacity);
  }

  /// A copy of s in a free slot; its index. Throws std::length_error when every slot is in use.
  std::uint32_t put(const Sample& s) {
    if (!free_.empty()) {
      const std::uint32_t i = free_.back();
      free_.pop_back();
      samples_[i] = s;
      return i;
    }
    if (samples_.size() == capacity_) throw std::length_error("SamplePool: all " + std::to_string(capacity_) + " slots in use");
    samples_.push_back(s);  // within the reserve: no allocation
    return static_cast<std::uint32_t>(samples_.size() - 1);
  }
  const Sample& at(std::uint32_t i) const { return samples_[i]; }
  void release(std::uint32_t i) { free_.push_back(i); }
  std::size_t in_use() const { return samples_.size() - free_.size(); }

 private:
  std::size_t capacity_;
  std::vector<Sample> samples_;
  std::vector<std::uint32_t> free_;
};

}  // namespace teleop
