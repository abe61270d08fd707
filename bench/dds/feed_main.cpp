// dds_feed: publishes <prefix>/master_state (q_m, 2 joints) and, unless --forward-only,
// <prefix>/env_estimate (theta_ext_hat) at --rate Hz with CLOCK_REALTIME source stamps, the
// way the nodes feed channel_shaper. Waits until every writer is matched before sending.
// Writer QoS: reliable, KEEP_ALL, or KEEP_LAST N with --keep-last N (the nodes' raw writers keep the
// last 500; Cyclone's shared-memory transport takes only KEEP_LAST writers). A KEEP_ALL write blocks
// while the writer's history is full of samples a reliable reader has not acknowledged, for at most
// --max-blocking-ms (default 10 ms), then fails and counts as a write failure; the longest write is reported.
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <thread>

#include "bench_clock.hpp"
#include "teleop/dds/dds.hpp"
#include "teleop/exit_codes.hpp"
#include "teleop/util/cli.hpp"
#include "teleop_msgs.h"

namespace {
std::atomic<int> g_stop{0};
extern "C" void on_signal(int sig) { g_stop.store(sig); }
}  // namespace

int main(int argc, char** argv) {
  int domain = 0;
  std::string prefix = "teleop", dds_config;
  double rate = 1000.0, seconds = 10.0, match_timeout = 10.0;
  std::uint64_t count = 0;
  std::optional<std::int64_t> start_ns;
  bool forward_only = false;
  int keep_last = 0;
  double max_blocking_ms = 10.0;
  CLI::App app{"dds_feed: publish master_state/env_estimate at a fixed rate"};
  app.add_option("--domain", domain, "DDS domain")->capture_default_str()->transform(teleop::cli::integer_in(0, 232));
  app.add_option("--prefix", prefix, "topic prefix")->capture_default_str();
  app.add_option("--rate", rate, "samples per second per topic")
      ->capture_default_str()
      ->check(teleop::cli::number_in(0.0, 100000.0, true));
  app.add_option("--seconds", seconds, "how long to publish")
      ->capture_default_str()
      ->check(teleop::cli::number_in(0.0, 1e6, true));
  app.add_option("--count", count, "number of samples per topic (overrides --seconds)")
      ->transform(teleop::cli::integer_in(1, 1'000'000'000));
  app.add_option("--start-at-ns", start_ns, "experiment start for t_exp (default: now)")
      ->transform(teleop::cli::integer_in(1, std::numeric_limits<std::int64_t>::max()));
  app.add_option("--match-timeout", match_timeout, "s to wait for readers")
      ->capture_default_str()
      ->check(teleop::cli::number_in(0.0, 3600.0, true));
  app.add_option("--dds-config", dds_config, "Cyclone XML file (default: CYCLONEDDS_URI)");
  app.add_flag("--forward-only", forward_only, "publish master_state only");
  app.add_option("--keep-last", keep_last, "writer history KEEP_LAST N (0: KEEP_ALL, which keeps it off shared memory)")
      ->capture_default_str()
      ->transform(teleop::cli::integer_in(0, 100000));
  app.add_option("--max-blocking-ms", max_blocking_ms,
                 "longest a write may block on a full history (reliability max_blocking_time, ms; the DDS layer bounds it at 1 s)")
      ->capture_default_str()
      ->check(teleop::cli::number_in(0.0, 1000.0));
  if (const int rc = teleop::cli::parse(app, "dds_feed", argc, argv); rc >= 0) return rc;
  if (!dds_config.empty()) setenv("CYCLONEDDS_URI", ("file://" + dds_config).c_str(), 1);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  namespace tdds = teleop::dds;
  try {
    tdds::Participant pp(domain);
    tdds::Topic<teleop_msgs_MasterState> tf(pp, prefix + "/master_state", teleop_msgs_MasterState_desc);
    tdds::Topic<teleop_msgs_EnvEstimate> tb(pp, prefix + "/env_estimate", teleop_msgs_EnvEstimate_desc);
    tdds::Qos q;
    q.reliable(static_cast<dds_duration_t>(std::llround(max_blocking_ms * 1e6)));
    if (keep_last > 0)
      q.keep_last(keep_last);
    else
      q.keep_all();
    tdds::Writer<teleop_msgs_MasterState> wf(pp, tf, q);
    std::optional<tdds::Writer<teleop_msgs_EnvEstimate>> wb;
    if (!forward_only) wb.emplace(pp, tb, q);
    const auto to = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(match_timeout));
    if (!wf.wait_for_match(1, to) || (wb && !wb->wait_for_match(1, to))) {
      std::fprintf(stderr, "dds_feed: no reader matched within %.1f s\n", match_timeout);
      return teleop::kExitPeer;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the reverse discovery settle
    const std::uint64_t n = count ? count : static_cast<std::uint64_t>(std::llround(seconds * rate));
    const std::int64_t t0 = start_ns ? *start_ns : teleop::bench::stamp_ns();
    teleop::bench::Ticker tick(static_cast<std::int64_t>(std::llround(1e9 / rate)));
    std::uint64_t failures = 0, i = 0;
    std::int64_t longest_write_ns = 0;
    // write_timed: one write, its failure counted, its duration kept if the longest so far.
    auto write_timed = [&](auto& writer, const auto& sample, std::int64_t stamp) {
      const std::int64_t w0 = teleop::bench::stamp_ns();
      if (writer.write(sample, stamp) != DDS_RETCODE_OK) ++failures;
      longest_write_ns = std::max(longest_write_ns, teleop::bench::stamp_ns() - w0);
    };
    for (; i < n && !g_stop.load(); ++i) {
      const std::int64_t stamp = teleop::bench::stamp_ns();
      const double t = (stamp - t0) * 1e-9;
      teleop_msgs_MasterState m{};
      m.seq = i;
      m.source_stamp_ns = stamp;
      m.t_exp = t;
      m.n_joints = 2;
      m.q[0] = std::sin(t);
      m.q[1] = std::cos(t);
      write_timed(wf, m, stamp);
      if (wb) {
        teleop_msgs_EnvEstimate e{};
        e.seq = i;
        e.source_stamp_ns = stamp;
        e.t_exp = t;
        e.theta_ext[0] = 4.5;
        e.theta_ext[1] = 100.0;
        e.theta_ext[2] = -0.2;
        write_timed(*wb, e, stamp);
      }
      tick.wait();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // retransmissions before leaving
    std::fprintf(stderr, "dds_feed: published %llu samples per topic, %llu write failures, longest write %.3f ms\n",
                 static_cast<unsigned long long>(i), static_cast<unsigned long long>(failures),
                 longest_write_ns * 1e-6);
    return failures ? teleop::kExitPeer : teleop::kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_feed: %s\n", e.what());
    return teleop::kExitRuntime;
  }
}
