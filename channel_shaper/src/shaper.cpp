#include "shaper.hpp"

#include <signal.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "delay_log.hpp"
#include "direction_channel.hpp"
#include "process_usage.hpp"
#include "raw_history.hpp"
#include "release_thread.hpp"
#include "teleop/util/seed.hpp"
#include "shaper_clock.hpp"
#include "summary.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/topic.hpp"
#include "teleop/node/link_wire.hpp"
#include "teleop/node/secure_participant.hpp"
#include "teleop/node/udp_buffers.hpp"

namespace teleop::shaper {

namespace fs = std::filesystem;


namespace {

void use_dds_config(const std::string& path) {
  if (path.empty()) return;
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  if (ec || !fs::is_regular_file(abs)) throw std::invalid_argument("--dds-config '" + path + "' is not a readable file");
  setenv("CYCLONEDDS_URI", ("file://" + abs.string()).c_str(), 1);
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "signal";
  }
}

/// Both directions with the wire codecs Fwd and Bwd, until the deadline or a signal; then the summary.
template <class Fwd, class Bwd>
void relay(const ShaperOptions& opt, const ExperimentConfig& cfg, std::int64_t start_ns, double duration_s,
           double t_now, const std::atomic<int>& stop_signal, std::chrono::steady_clock::time_point wall0) {
  RunInfo run;
  run.config_file = cfg.source_file;
  run.out_dir = opt.out_dir;
  run.domain = cfg.dds.domain;
  run.start_ns = start_ns;
  run.duration_s = duration_s;
  run.grace_s = opt.grace_s;
  run.joined = opt.join;
  run.joined_at_s = t_now;
  run.raw_fwd = topic_name(cfg.dds.topic_prefix, Fwd::kRawSuffix);
  run.delayed_fwd = topic_name(cfg.dds.topic_prefix, Fwd::kDelayedSuffix);
  run.raw_bwd = topic_name(cfg.dds.topic_prefix, Bwd::kRawSuffix);
  run.delayed_bwd = topic_name(cfg.dds.topic_prefix, Bwd::kDelayedSuffix);

  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  if (ec) throw std::runtime_error("cannot create --out directory '" + opt.out_dir + "': " + ec.message());
  use_dds_config(opt.dds_config);

  DelayLog log((fs::path(opt.out_dir) / "delays.csv").string());

  DirectionParams fwd;
  fwd.dir = Direction::kForward;
  fwd.raw_topic = run.raw_fwd;
  fwd.delayed_topic = run.delayed_fwd;
  fwd.process = cfg.channel.forward;
  fwd.delay_seed = derive_seed(cfg.run.seed, SeedStream::kForwardDelay);
  fwd.loss_seed = derive_seed(cfg.run.seed, SeedStream::kForwardLoss);
  fwd.rate_hz = cfg.run.rate_hz;
  fwd.width = Fwd::count_for(node::wire_joints(cfg));  // the arm model's n (EnvEstimate: 3)
  fwd.start_ns = start_ns;
  fwd.raw_keep_last = opt.raw_keep_last;
  fwd.future_tolerance_s = 1e-3 * opt.future_tolerance_ms;
  DirectionParams bwd = fwd;
  bwd.dir = Direction::kBackward;
  bwd.raw_topic = run.raw_bwd;
  bwd.delayed_topic = run.delayed_bwd;
  bwd.process = cfg.channel.backward;
  bwd.delay_seed = derive_seed(cfg.run.seed, SeedStream::kBackwardDelay);
  bwd.loss_seed = derive_seed(cfg.run.seed, SeedStream::kBackwardLoss);
  bwd.width = Bwd::count_for(node::wire_joints(cfg));

  DirectionStats fwd_stats, bwd_stats;
  nlohmann::ordered_json release_json;
  {
    const dds::Participant participant = node::open_participant(cfg, "shaper");
    bool buffers_short = false;  // two raw streams in at run.rate_hz each
    const std::string buffers = node::udp_buffer_line(node::udp_receive_buffers(), 2.0 * cfg.run.rate_hz, buffers_short);
    std::fprintf(stderr, "channel_shaper: %s%s\n", buffers_short ? "warning: " : "", buffers.c_str());
    ReleaseThread release(start_ns);  // one thread releases both directions
    DirectionChannel<Fwd> forward(participant, fwd, log, release);
    DirectionChannel<Bwd> backward(participant, bwd, log, release);
    release.set_spin_ns(1000 * static_cast<std::int64_t>(opt.release_spin_us));
    release.start(opt.rt_priority);
    struct StopFirst {  // on any exit from this scope the thread stops before the channels it calls go
      ReleaseThread& r;
      ~StopFirst() { r.stop(); }
    } stop_first{release};
    if (opt.rt_priority > 0 && !release.rt_granted())
      std::fprintf(stderr, "channel_shaper: warning: SCHED_FIFO priority %d not granted to the release thread (%s); "
                   "running with normal priority\n", opt.rt_priority, release.rt_error().c_str());

    const std::int64_t deadline_ns =
        start_ns + static_cast<std::int64_t>(std::llround((duration_s + opt.grace_s) * 1e9));
    std::fprintf(stderr,
                 "channel_shaper: domain %d, raw readers %s, %s -> %s (%s, capacity %zu), %s -> %s (%s, capacity %zu); "
                 "stops %.3f s from now\n",
                 cfg.dds.domain, raw_history_name(opt.raw_keep_last).c_str(), run.raw_fwd.c_str(), run.delayed_fwd.c_str(), to_string(fwd.process.kind),
                 forward.stats().capacity, run.raw_bwd.c_str(), run.delayed_bwd.c_str(),
                 to_string(bwd.process.kind), backward.stats().capacity, (deadline_ns - stamp_ns()) * 1e-9);
    if (opt.join) std::fprintf(stderr, "channel_shaper: joined the running experiment at t=%.3f s\n", t_now);
    run.exit_reason = "deadline";
    for (;;) {
      if (const int sig = stop_signal.load()) {
        run.exit_reason = signal_name(sig);
        break;
      }
      const std::int64_t left = deadline_ns - stamp_ns();
      if (left <= 0) break;
      forward.poll_matches();
      backward.poll_matches();
      std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<std::int64_t>(left, 20'000'000)));
    }
    forward.stop_receiving();
    backward.stop_receiving();
    release.stop();
    forward.finish();
    backward.finish();
    release_json = release.to_json();
    fwd_stats = forward.stats();
    bwd_stats = backward.stats();
  }  // channels, then the participant, are deleted here: peers see us leave at once

  log.close();
  run.csv_records = log.written();
  run.csv_dropped = log.dropped();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  write_json_file((fs::path(opt.out_dir) / "summary.json").string(),
                  summary_json(run, fwd_stats, bwd_stats, read_process_usage(), release_json));
}

}  // namespace

void run_shaper(const ShaperOptions& opt, const ExperimentConfig& cfg, const std::atomic<int>& stop_signal) {
  const auto wall0 = std::chrono::steady_clock::now();
  const std::int64_t start_ns = opt.start_ns ? *opt.start_ns : stamp_ns();
  const double duration_s = cfg.run.duration_s;  // --duration's, applied and checked by the loader
  if (start_ns <= 0) throw std::invalid_argument("--start-at-ns must be a positive CLOCK_REALTIME ns value");
  runtime::check_start_ahead(start_ns);
  if (!(opt.grace_s >= 0.0) || !std::isfinite(opt.grace_s))
    throw std::invalid_argument("--grace must be finite and >= 0");
  const double t_now = exp_time(stamp_ns(), start_ns);
  if (t_now > kMaxLateStartS && !opt.join)
    throw std::invalid_argument("--start-at-ns lies " + std::to_string(t_now) + " s in the past (limit " +
                                std::to_string(kMaxLateStartS) +
                                " s): give a start time in the future, or --join to join a running experiment");
  if (opt.join && t_now >= duration_s + opt.grace_s)
    throw std::invalid_argument("--join: the experiment started at --start-at-ns ended " +
                                std::to_string(t_now - duration_s) + " s ago (duration " + std::to_string(duration_s) +
                                " s)");

  // The wire types of controller.type (node_common's link_wire.hpp), one relay per direction.
  node::with_links(cfg.controller.type, [&](auto links) {
    using L = decltype(links);
    relay<typename L::Forward, typename L::Backward>(opt, cfg, start_ns, duration_s, t_now, stop_signal, wall0);
  });
}

}  // namespace teleop::shaper
