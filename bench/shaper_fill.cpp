// shaper_fill: the channel shaper's memory at full occupancy, measured in-process without waiting
// for the delay (issue 9: 10 kHz with 200 s delays both ways, 4 million samples in flight).
// For the config's controller.type, rate and channel it allocates both directions' held samples as
// channel_shaper does (allocate_held_samples: the capacity rule, the same DelayLine and SlotPool),
// pushes rate x max delay samples into each (the in-flight count of a full line; nothing is due
// yet), and reads VmRSS before, after the allocation and after the fill.
// Usage: shaper_fill --config FILE [--set key=value ...] [--json]
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "held_sample_memory.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/config/experiment_config.hpp"
#include "teleop/exit_codes.hpp"
#include "teleop/node/link_wire.hpp"
#include "teleop/util/cli.hpp"

namespace {

using teleop::shaper::HeldSampleMemory;
using teleop::shaper::HeldSamples;

long rss_kb(const char* key = "VmRSS:") {
  std::ifstream f("/proc/self/status");
  std::string k;
  long v = -1;
  while (f >> k) {
    if (k == key) {
      f >> v;
      return v;
    }
    f.ignore(4096, '\n');
  }
  return -1;
}

/// Allocates and fills one direction; returns its record. `held` stays alive (the caller keeps it).
nlohmann::json fill(const char* dir, const teleop::DelayProcessConfig& pc, double rate_hz, std::uint32_t width,
                    std::vector<HeldSamples>& keep) {
  auto process = teleop::make_delay_process(pc, 1);
  const double max_delay = process->max_delay();
  const HeldSampleMemory plan = HeldSampleMemory::plan(rate_hz, max_delay, width);
  const long rss0 = rss_kb();
  keep.push_back(teleop::shaper::allocate_held_samples(plan, std::move(process), teleop::make_loss_model(pc, 2), dir,
                                                       rate_hz, max_delay));
  HeldSamples& h = keep.back();
  const long rss_alloc = rss_kb();
  const auto n = static_cast<std::uint64_t>(rate_hz * max_delay);  // in flight when the first becomes due
  std::uint64_t held = 0;
  for (std::uint64_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    const std::uint32_t slot = h.pool->acquire();
    if (slot == teleop::shaper::SlotPool::kNoSlot) break;
    h.pool->stamp(slot) = static_cast<std::int64_t>(k) * 100000;
    h.pool->t_exp(slot) = t;
    h.pool->flags(slot) = 0;
    h.pool->count(slot) = static_cast<std::uint8_t>(width);
    for (std::uint32_t i = 0; i < width; ++i) h.pool->values(slot)[i] = t + i;
    if (h.line->push(t, t, k, slot) == teleop::DelayLine<std::uint32_t>::PushResult::kQueued) ++held;
  }
  const long rss_fill = rss_kb();
  const double measured = held ? 1024.0 * static_cast<double>(rss_fill - rss0) / static_cast<double>(held) : 0.0;
  nlohmann::json j = plan.to_json();
  j["direction"] = dir;
  j["held"] = held;
  j["in_flight"] = h.line->in_flight();
  j["rss_before_kb"] = rss0;
  j["rss_allocated_kb"] = rss_alloc;
  j["rss_full_kb"] = rss_fill;
  j["measured_bytes_per_held_sample"] = measured;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config;
  std::vector<std::string> overrides;
  bool json = false;
  CLI::App app{"shaper_fill: the channel shaper's resident memory with full delay lines, in-process"};
  app.add_option("--config", config, "experiment YAML")->required();
  app.add_option("--set", overrides, "override key.path=value (repeatable)");
  app.add_flag("--json", json, "print one JSON object instead of the table");
  if (const int rc = teleop::cli::parse(app, "shaper_fill", argc, argv); rc >= 0) return rc;
  try {
    const teleop::ExperimentConfig cfg = teleop::load_experiment_config(config, overrides);
    std::vector<HeldSamples> keep;
    keep.reserve(2);
    nlohmann::json out = {{"rate_hz", cfg.run.rate_hz}, {"rss_start_kb", rss_kb()}};
    teleop::node::with_links(cfg.controller.type, [&](auto links) {
      using L = decltype(links);
      out["fwd"] = fill("fwd", cfg.channel.forward, cfg.run.rate_hz, L::Forward::width(teleop::node::wire_joints(cfg)), keep);
      out["bwd"] = fill("bwd", cfg.channel.backward, cfg.run.rate_hz, L::Backward::width(teleop::node::wire_joints(cfg)), keep);
    });
    out["rss_end_kb"] = rss_kb();
    out["vm_hwm_kb"] = rss_kb("VmHWM:");
    if (json) {
      std::printf("%s\n", out.dump().c_str());
      return teleop::kExitOk;
    }
    std::printf("shaper_fill: %s at %.0f Hz\n", config.c_str(), cfg.run.rate_hz);
    for (const char* d : {"fwd", "bwd"}) {
      const auto& j = out[d];
      std::printf("  %s: capacity %zu, held %llu; %zu B per held sample counted (line %zu + pool %zu), %.1f B "
                  "measured; reserved %.0f MB; RSS %ld -> %ld (allocated) -> %ld kB (full)\n",
                  d, j["capacity"].get<std::size_t>(), j["held"].get<unsigned long long>(),
                  j["bytes_per_held_sample"].get<std::size_t>(), j["line_bytes_per_sample"].get<std::size_t>(),
                  j["pool_bytes_per_slot"].get<std::size_t>(), j["measured_bytes_per_held_sample"].get<double>(),
                  j["reserved_mb"].get<double>(), j["rss_before_kb"].get<long>(), j["rss_allocated_kb"].get<long>(),
                  j["rss_full_kb"].get<long>());
    }
    std::printf("  process: VmRSS %ld kB (%.0f MiB) with both lines full, VmHWM %ld kB\n", out["rss_end_kb"].get<long>(),
                out["rss_end_kb"].get<long>() / 1024.0, out["vm_hwm_kb"].get<long>());
    return teleop::kExitOk;
  } catch (const teleop::ConfigError& e) {
    std::fprintf(stderr, "shaper_fill: config error: %s\n", e.what());
    return teleop::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shaper_fill: error: %s\n", e.what());
    return teleop::kExitRuntime;
  }
}
