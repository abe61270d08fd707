// libFuzzer target: the YAML config loader from text, with --set overrides.
// Input: YAML text, then optionally '\0' and overrides separated by '\0' (`key.path=value`).
// Only ConfigError may come out; a config that loads must pass the derived bounds the programs
// rely on and survive the to_yaml round trip.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "teleop/config/config_limits.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/delay/delay_line.hpp"

namespace {

void require(bool ok) {
  if (!ok) std::abort();  // a property of a loaded config failed: libFuzzer reports the input
}

void check_loaded(const teleop::ExperimentConfig& c) {
  namespace limits = teleop::config_limits;
  require(c.run.rate_hz >= limits::kMinRateHz && c.run.rate_hz <= limits::kMaxRateHz);
  require(c.run.duration_s > 0.0 && c.run.duration_s * c.run.rate_hz <= limits::kMaxTicks);
  require(c.run.window_s <= c.run.duration_s && c.run.telemetry_rate_hz <= c.run.rate_hz);
  for (const auto* d : {&c.channel.forward, &c.channel.backward}) {
    const auto p = teleop::make_delay_process(*d, 1);
    require(std::isfinite(p->max_delay()));
    require(teleop::delay_line_capacity(c.run.rate_hz, p->max_delay()) <= teleop::kMaxDelayLineSamples);
  }
  const teleop::ExperimentConfig back = teleop::parse_experiment_config(teleop::to_yaml(c), c.source_file);
  require(back.run.seed == c.run.seed && back.run.rate_hz == c.run.rate_hz && back.run.name == c.run.name);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string text = input.substr(0, nul);
  std::vector<std::string> overrides;
  for (std::size_t pos = nul; pos != std::string::npos && pos < input.size();) {
    const std::size_t next = input.find('\0', pos + 1);
    overrides.push_back(input.substr(pos + 1, next == std::string::npos ? std::string::npos : next - pos - 1));
    pos = next;
  }
  try {
    check_loaded(teleop::parse_experiment_config(text, "fuzz.yaml", overrides));
  } catch (const teleop::ConfigError&) {
    // refused with a message: the expected outcome for bad input
  }
  return 0;
}
