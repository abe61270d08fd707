#pragma once
// The caps the config loader enforces beyond the per-key ranges (config/README.md "Caps"):
// the size and nesting of the YAML text, checked before yaml-cpp parses it, and the derived
// bounds that keep a run finite in time and memory. The command lines use the same figures.
#include <cstddef>

namespace teleop::config_limits {

constexpr std::size_t kMaxConfigBytes = 1u << 20;  ///< 1 MiB of YAML text (file or --set value)
constexpr int kMaxConfigDepth = 32;                ///< nested maps/lists (the schema needs 4)
constexpr double kMinRateHz = 1.0;                 ///< run.rate_hz range: a period of at most 1 s
constexpr double kMaxRateHz = 100000.0;            ///< ... and at least 10 us
constexpr double kMaxNodeRateHz = 10000.0;         ///< the DDS nodes' loop (tick + DDS hop ~ tens of us)
constexpr double kMaxDurationS = 1e6;              ///< run.duration_s (11.6 days)
constexpr double kMaxTicks = 1e9;                  ///< run.duration_s * run.rate_hz
constexpr double kMaxMagnitude = 1e12;             ///< |any number| (SI units): no quantity here comes near it

}  // namespace teleop::config_limits
