#pragma once
// Seeds of the two directions' delay and loss draws, derived from run.seed (splitmix64 mixing
// of seed and a stream id, so every stream differs and stays reproducible for a given seed).
#include <cstdint>

namespace teleop::shaper {

enum class SeedStream : std::uint64_t { kForwardDelay = 1, kForwardLoss = 2, kBackwardDelay = 3, kBackwardLoss = 4 };

inline std::uint64_t derive_seed(std::uint64_t run_seed, SeedStream stream) {
  std::uint64_t z = run_seed + 0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(stream) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace teleop::shaper
