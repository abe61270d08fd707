// channel_shaper: the communication channel of the DDS runtime (thesis 2.8). Relays
// <prefix>/master_state -> <prefix>/master_state_delayed (T1) and <prefix>/env_estimate ->
// <prefix>/env_estimate_delayed (T2), holding every sample until t_send + T(t_send), with loss.
// Exit codes: 0 done, 1 runtime error, 2 bad command line or config, 3 DDS error.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "shaper.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/dds/error.hpp"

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
  app.add_option("--start-at-ns", opt.start_ns, "CLOCK_REALTIME ns of the common experiment start (default: now)");
  app.add_option("--duration", opt.duration_s, "experiment duration in s (default: run.duration_s)");
  app.add_option("--grace", opt.grace_s, "keep running this long after start + duration (s)")->capture_default_str();
  app.add_option("--dds-config", opt.dds_config, "Cyclone DDS XML file (default: CYCLONEDDS_URI)");
  app.add_flag("--join", opt.join,
               "join a running experiment (a restart): --start-at-ns may lie in the past; the channel relays "
               "from now on and locks the running nodes' writers");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  install_stop_handlers();
  try {
    const teleop::ExperimentConfig cfg = teleop::load_experiment_config(opt.config_path, opt.overrides);
    teleop::shaper::run_shaper(opt, cfg, g_stop_signal);
  } catch (const teleop::ConfigError& e) {
    std::fprintf(stderr, "channel_shaper: config error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "channel_shaper: %s\n", e.what());
    return 2;
  } catch (const teleop::dds::DdsError& e) {
    std::fprintf(stderr, "channel_shaper: DDS error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "channel_shaper: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
