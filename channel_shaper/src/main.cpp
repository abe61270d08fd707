// channel_shaper: the communication channel of the DDS runtime (thesis 2.8). Relays
// <prefix>/master_state -> <prefix>/master_state_delayed (T1) and <prefix>/env_estimate ->
// <prefix>/env_estimate_delayed (T2), holding every sample until t_send + T(t_send), with loss.
// Exit codes (teleop/exit_codes.hpp): 0 done, 1 bad command line or config, 2 runtime error,
// 4 DDS error.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <stdexcept>

#include <limits>

#include "raw_history.hpp"
#include "shaper.hpp"
#include "teleop/config/config_limits.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/dds/error.hpp"
#include "teleop/exit_codes.hpp"
#include "teleop/util/cli.hpp"

namespace {

std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "signal handler needs a lock-free atomic");

extern "C" void on_stop_signal(int sig) { g_stop_signal.store(sig); }

void install_stop_handlers() {
  // Explicit handlers for both: background jobs of a script start with SIGINT ignored.
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  teleop::shaper::ShaperOptions opt;
  CLI::App app{"channel_shaper: delays (and loses) the master->slave and slave->master DDS streams"};
  app.add_option("--config", opt.config_path, "experiment YAML")->required();
  app.add_option("--set", opt.overrides, "override key.path=value (repeatable)");
  app.add_option("--out", opt.out_dir, "output directory (delays.csv, summary.json)")->required();
  app.add_option("--start-at-ns", opt.start_ns, "CLOCK_REALTIME ns of the common experiment start (default: now)")
      ->transform(teleop::cli::integer_in(1, std::numeric_limits<std::int64_t>::max()));
  app.add_option("--duration", opt.duration_s, "experiment duration in s (default: run.duration_s)")
      ->check(teleop::cli::number_in(0.0, teleop::config_limits::kMaxDurationS, true));
  app.add_option("--grace", opt.grace_s, "keep running this long after start + duration (s)")
      ->check(teleop::cli::number_in(0.0, 3600.0))
      ->capture_default_str();
  app.add_option("--rt-priority", opt.rt_priority, "SCHED_FIFO priority of the release thread (0: normal)")
      ->transform(teleop::cli::integer_in(0, 98))
      ->capture_default_str();
  app.add_option("--raw-keep-last", opt.raw_keep_last,
                 "raw readers KEEP_LAST N instead of KEEP_ALL (0), so that Cyclone's shared memory can carry "
                 "them (run.sh --shm: 256); a stall longer than N periods loses samples, counted as raw_reader.missing")
      ->transform(teleop::cli::integer_in(0, teleop::shaper::kMaxRawKeepLast))
      ->capture_default_str();
  app.add_option("--release-spin-us", opt.release_spin_us,
                 "wake this many us before each due time and spin on the clock until it, so the host's wake-up "
                 "latency is paid before the release, not after (costs up to that much CPU per release; 0: sleep)")
      ->transform(teleop::cli::integer_in(0, teleop::shaper::kMaxReleaseSpinUs))
      ->capture_default_str();
  app.add_option("--future-tolerance-ms", opt.future_tolerance_ms,
                 "a sample whose t_exp lies further ahead of this shaper's clock is dropped and counted "
                 "(dropped.bad_time): the clock offset between hosts it allows, as the nodes' option of that name")
      ->check(teleop::cli::number_in(0.0, 10000.0))
      ->capture_default_str();
  app.add_option("--dds-config", opt.dds_config, "Cyclone DDS XML file (default: CYCLONEDDS_URI)");
  app.add_flag("--join", opt.join,
               "join a running experiment (a restart): --start-at-ns may lie in the past; the channel relays "
               "from now on and locks the running nodes' writers");
  if (const int rc = teleop::cli::parse(app, "channel_shaper", argc, argv); rc >= 0) return rc;
  if (const std::string conflict =
          opt.duration_s ? teleop::option_conflict("--duration", "run.duration_s", opt.overrides) : "";
      !conflict.empty()) {  // the shaper would relay for --duration, the config saying otherwise
    teleop::cli::print_usage_error("channel_shaper", conflict);
    return teleop::kExitUsage;
  }

  install_stop_handlers();
  try {
    // --duration is checked as run.duration_s is (the no-effect checks of delays, outages and traces).
    const teleop::ExperimentConfig cfg = teleop::load_experiment_config(
        opt.config_path, teleop::overrides_with_duration(opt.overrides, opt.duration_s.value_or(0.0)),
        [](const teleop::ExperimentConfig& c) {
          teleop::check_rate_at_most(c, teleop::config_limits::kMaxNodeRateHz, "the shaper's release loop");
        });
    teleop::shaper::run_shaper(opt, cfg, g_stop_signal);
  } catch (const teleop::ConfigError& e) {
    std::fprintf(stderr, "channel_shaper: config error: %s\n", e.what());
    return teleop::kExitUsage;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "channel_shaper: %s\n", e.what());
    return teleop::kExitUsage;
  } catch (const teleop::dds::DdsError& e) {
    std::fprintf(stderr, "channel_shaper: DDS error: %s\n", e.what());
    return teleop::kExitPeer;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "channel_shaper: error: %s\n", e.what());
    return teleop::kExitRuntime;
  }
  return teleop::kExitOk;
}
