#include "teleop/runtime/fixed_rate_loop.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <stdexcept>

#include "teleop/runtime/experiment_clock.hpp"

namespace teleop::runtime {

const char* to_string(MissedTickPolicy p) {
  switch (p) {
    case MissedTickPolicy::kRunBackToBack: return "run_back_to_back";
    case MissedTickPolicy::kSkip: return "skip";
  }
  return "unknown";
}

FixedRateLoop::FixedRateLoop(std::int64_t start_mono_ns, double rate_hz, MissedTickPolicy policy,
                             const std::atomic<bool>* stop, std::uint64_t first_k)
    : start_ns_(start_mono_ns), rate_hz_(rate_hz), policy_(policy), stop_(stop), next_k_(first_k) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz) || rate_hz > 1e6)
    throw std::invalid_argument("FixedRateLoop: rate_hz must be in (0, 1e6], got " + std::to_string(rate_hz));
  period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
  stats_.set_nominal_ns(period_ns_);
}

std::int64_t FixedRateLoop::deadline_of(std::uint64_t k) const {
  return start_ns_ + static_cast<std::int64_t>(std::llround(static_cast<double>(k) * 1e9 / rate_hz_));
}

bool FixedRateLoop::wait_next(LoopTick& tick) {
  if (in_tick_) end_tick();
  std::int64_t deadline = deadline_of(next_k_);
  if (policy_ == MissedTickPolicy::kSkip) {
    const std::int64_t now = monotonic_ns();
    if (now - deadline > period_ns_) {  // resume at the newest deadline that has passed
      const auto newest = static_cast<std::uint64_t>((now - start_ns_) / period_ns_);
      if (newest > next_k_) {
        skipped_ += newest - next_k_;
        next_k_ = newest;
        deadline = deadline_of(next_k_);
      }
    }
  }
  // Sleep to the absolute deadline; a far deadline (e.g. the start, seconds ahead) in slices of
  // kStopPollNs so that `stop` is seen even when the signal was delivered to another thread.
  for (;;) {
    if (stop_ && stop_->load(std::memory_order_relaxed)) return false;
    const std::int64_t target = stop_ ? std::min(deadline, monotonic_ns() + kStopPollNs) : deadline;
    timespec ts;
    ts.tv_sec = static_cast<time_t>(target / 1000000000LL);
    ts.tv_nsec = static_cast<long>(target % 1000000000LL);
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc == 0 && target == deadline) break;
    if (rc != 0 && rc != EINTR)
      throw std::runtime_error("FixedRateLoop: clock_nanosleep failed (" + std::to_string(rc) + ")");
  }
  if (stop_ && stop_->load(std::memory_order_relaxed)) return false;
  current_.k = next_k_;
  current_.deadline_ns = deadline;
  current_.wake_ns = monotonic_ns();
  current_.late = current_.wake_ns - deadline > period_ns_;
  stats_.add_wake(deadline, current_.wake_ns);
  if (current_.late) {
    ++late_;
    if (++burst_ > max_burst_) max_burst_ = burst_;
  } else {
    burst_ = 0;
  }
  ++ticks_;
  ++next_k_;
  in_tick_ = true;
  tick = current_;
  return true;
}

void FixedRateLoop::end_tick() {
  if (!in_tick_) return;
  in_tick_ = false;
  const std::int64_t end = monotonic_ns();
  stats_.add_work(current_.wake_ns, end);
  if (end > deadline_of(current_.k + 1)) ++overruns_;
}

nlohmann::json FixedRateLoop::period_error_json() const {
  nlohmann::json j = PeriodStats::summary_json(stats_.period_error(), true);
  j["late_ticks"] = late_;  // ticks started more than one period after their deadline
  j["late_fraction"] = ticks_ ? static_cast<double>(late_) / static_cast<double>(ticks_) : 0.0;
  return j;
}

nlohmann::json FixedRateLoop::timing_json() const {
  return {{"rate_hz", rate_hz_},
          {"policy", to_string(policy_)},
          {"ticks", ticks_},
          {"overruns", overruns_},
          {"late_wakeups", late_},
          {"max_late_burst", max_burst_},
          {"skipped", skipped_},
          {"stalls_over_10ms", stats_.stalls()},
          {"period_us", PeriodStats::summary_json(stats_.period())},
          {"period_error_us", period_error_json()},
          {"lateness_us", PeriodStats::summary_json(stats_.lateness())},
          {"work_us", PeriodStats::summary_json(stats_.work())}};
}

}  // namespace teleop::runtime
