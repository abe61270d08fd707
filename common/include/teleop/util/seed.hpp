#pragma once
// Independent, reproducible random streams from one experiment seed (splitmix64).
#include <cstdint>

namespace teleop {

/// Stream ids used by every component that draws random numbers, so the simulator and the
/// channel_shaper produce the same delays and losses for the same seed.
enum class SeedStream : std::uint64_t { kForwardDelay = 1, kForwardLoss = 2, kBackwardDelay = 3, kBackwardLoss = 4 };

inline std::uint64_t derive_seed(std::uint64_t seed, SeedStream stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(stream) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace teleop
