// bare_loop: this host's own timing jitter, the baseline the nodes' loop timing is compared with.
// The nodes' loop (runtime::FixedRateLoop: clock_nanosleep TIMER_ABSTIME on CLOCK_MONOTONIC,
// missed ticks run back to back, 1 us timer slack) with no work in it, at --rate for --duration.
// Prints the period error |period - 1/rate| (median, p99, max), the lateness (wake - deadline),
// late ticks (started more than one period after their deadline: FixedRateLoop::late_wakeups, the
// nodes' `late_wakeups`) as a count and a fraction, and stalls (periods over 10 ms). --json prints
// the same as one JSON object. --rt-priority N: SCHED_FIFO N (refused: exit 2, nothing measured).
#include <sched.h>
#include <sys/prctl.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "teleop/exit_codes.hpp"
#include "teleop/runtime/experiment_clock.hpp"
#include "teleop/runtime/fixed_rate_loop.hpp"
#include "teleop/runtime/period_stats.hpp"
#include "teleop/runtime/stop_signal.hpp"
#include "teleop/runtime/us_histogram.hpp"
#include "teleop/util/cli.hpp"

namespace {

using teleop::runtime::FixedRateLoop;
using teleop::runtime::PeriodStats;
using teleop::runtime::UsHistogram;

struct Result {
  double rate_hz = 0.0, duration_s = 0.0;
  int rt_priority = 0;
  std::uint64_t ticks = 0, late = 0, stalls = 0, max_burst = 0;
  PeriodStats stats;             // the loop's own: period error and lateness, as in the nodes' summaries
  nlohmann::json period_error;   // FixedRateLoop::period_error_json()
};

Result run(double rate_hz, double duration_s, int rt_priority) {
  Result r;
  r.rate_hz = rate_hz;
  r.duration_s = duration_s;
  r.rt_priority = rt_priority;
  prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);  // as the nodes: wake within ~1 us of the deadline
  teleop::runtime::install_stop_handlers();
  const std::int64_t start = teleop::runtime::monotonic_ns() + 100'000'000;  // 0.1 s to settle
  FixedRateLoop loop(start, rate_hz, teleop::runtime::MissedTickPolicy::kRunBackToBack,
                     &teleop::runtime::stop_flag());
  const auto n_ticks = static_cast<std::uint64_t>(std::llround(duration_s * rate_hz));
  teleop::runtime::LoopTick tick;
  for (std::uint64_t i = 0; i < n_ticks && loop.wait_next(tick); ++i) loop.end_tick();
  r.ticks = loop.ticks();
  r.late = loop.late_wakeups();
  r.stalls = loop.stats().stalls();
  r.max_burst = loop.max_burst();
  r.stats = loop.stats();
  r.period_error = loop.period_error_json();
  return r;
}

nlohmann::json to_json(const Result& r) {
  const double frac = r.ticks ? static_cast<double>(r.late) / static_cast<double>(r.ticks) : 0.0;
  return {{"rate_hz", r.rate_hz},
          {"duration_s", r.duration_s},
          {"rt_priority", r.rt_priority},
          {"ticks", r.ticks},
          {"period_error_us", r.period_error},
          {"lateness_us", PeriodStats::summary_json(r.stats.lateness())},
          {"late_ticks", r.late},
          {"late_fraction", frac},
          {"max_burst", r.max_burst},
          {"stalls_over_10ms", r.stalls}};
}

void print_table(const Result& r) {
  const double frac = r.ticks ? static_cast<double>(r.late) / static_cast<double>(r.ticks) : 0.0;
  std::printf("bare_loop: %.0f Hz for %.1f s (%s), %llu ticks\n", r.rate_hz, r.duration_s,
              r.rt_priority > 0 ? ("SCHED_FIFO " + std::to_string(r.rt_priority)).c_str() : "normal priority",
              static_cast<unsigned long long>(r.ticks));
  std::printf("  period error |period - %.1f us|: median %.1f us, p99 %.1f us, max %.1f us\n", 1e6 / r.rate_hz,
              r.stats.period_error().quantile_us(0.5), r.stats.period_error().quantile_us(0.99),
              r.stats.period_error().max_us());
  const UsHistogram& late = r.stats.lateness();
  std::printf("  lateness (wake - deadline): median %.1f us, p99 %.1f us, max %.1f us\n", late.quantile_us(0.5),
              late.quantile_us(0.99), late.max_us());
  std::printf("  late ticks (> 1 period late): %llu (%.3f %%), longest burst %llu\n",
              static_cast<unsigned long long>(r.late), 100.0 * frac, static_cast<unsigned long long>(r.max_burst));
  std::printf("  stalls > 10 ms: %llu\n", static_cast<unsigned long long>(r.stalls));
}

}  // namespace

int main(int argc, char** argv) {
  double rate_hz = 1000.0, duration_s = 30.0;
  int rt_priority = 0;
  bool json = false;
  CLI::App app{"bare_loop: the nodes' fixed-rate loop with no work, as this host's timing baseline"};
  app.add_option("--rate", rate_hz, "loop rate in Hz")->capture_default_str()->check(teleop::cli::number_in(1.0, 100000.0));
  app.add_option("--duration", duration_s, "seconds")->capture_default_str()->check(teleop::cli::number_in(0.0, 86400.0, true));
  app.add_option("--rt-priority", rt_priority, "SCHED_FIFO priority (0: normal scheduling)")
      ->capture_default_str()
      ->transform(teleop::cli::integer_in(0, 99));
  app.add_flag("--json", json, "print one JSON object instead of the table");
  if (const int rc = teleop::cli::parse(app, "bare_loop", argc, argv); rc >= 0) return rc;
  try {
    if (rt_priority > 0) {
      sched_param sp{};
      sp.sched_priority = rt_priority;
      if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
        std::fprintf(stderr, "bare_loop: error: --rt-priority %d: SCHED_FIFO refused (%s)\n", rt_priority,
                     std::strerror(errno));
        return teleop::kExitRuntime;
      }
    }
    const Result r = run(rate_hz, duration_s, rt_priority);
    if (json)
      std::printf("%s\n", to_json(r).dump().c_str());
    else
      print_table(r);
    return teleop::kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bare_loop: error: %s\n", e.what());
    return teleop::kExitRuntime;
  }
}
