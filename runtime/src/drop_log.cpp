#include "teleop/runtime/drop_log.hpp"

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace teleop::runtime {

DropLog::DropLog(std::string stream, const FaultCounts& counts, const ExperimentClock& clock,
                 const char* const* value_names, Sink sink, double window_s)
    : stream_(std::move(stream)), counts_(counts), clock_(clock), names_(value_names), sink_(std::move(sink)),
      window_s_(window_s) {
  if (sem_init(&wake_, 0, 0) != 0) throw std::runtime_error("DropLog: sem_init failed");
  const Snapshot before = snapshot();  // here, not in the thread: drops may come before it runs
  thread_ = std::thread([this, before] { run(before); });
}

DropLog::~DropLog() {
  stop_.store(true, std::memory_order_release);
  sem_post(&wake_);
  thread_.join();
  sem_destroy(&wake_);
}

void DropLog::note(SampleFault f, const FaultDetail& d) {
  last_drop_ns_.store(monotonic_ns(), std::memory_order_relaxed);
  if (!armed_.load(std::memory_order_acquire)) return;  // a burst is being reported
  first_ = f;
  first_detail_ = d;
  first_t_ = clock_.now();
  armed_.store(false, std::memory_order_release);
  sem_post(&wake_);
}

DropLog::Snapshot DropLog::snapshot() const {
  Snapshot s{};
  for (int i = 1; i < kSampleFaultKinds; ++i) s[static_cast<std::size_t>(i)] = counts_.get(static_cast<SampleFault>(i));
  return s;
}

std::string DropLog::by_reason(const Snapshot& from, const Snapshot& to) const {
  std::string out;
  for (int i = 1; i < kSampleFaultKinds; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (to[k] == from[k]) continue;
    if (!out.empty()) out += ", ";
    out += std::string(to_string(static_cast<SampleFault>(i))) + " " + std::to_string(to[k] - from[k]);
  }
  return out;
}

bool DropLog::sleep_until(std::int64_t mono_ns) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(mono_ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(mono_ns % 1000000000LL);
  while (!stop_.load(std::memory_order_acquire) && monotonic_ns() < mono_ns)
    sem_clockwait(&wake_, CLOCK_MONOTONIC, &ts);  // only a stop posts while a burst is reported
  return !stop_.load(std::memory_order_acquire);
}

void DropLog::run(Snapshot before) {
  const auto total = [](const Snapshot& s) {
    std::uint64_t n = 0;
    for (auto v : s) n += v;
    return n;
  };
  char b[512];  // `before`: the counts before the current burst
  for (;;) {
    sem_wait(&wake_);
    if (armed_.load(std::memory_order_acquire)) {  // a stop (no drop pending)
      if (stop_.load(std::memory_order_acquire)) return;
      continue;
    }
    bursts_.fetch_add(1, std::memory_order_relaxed);
    const double t0 = first_t_;
    std::snprintf(b, sizeof b, "invalid samples on %s: first dropped at t=%.3f s: ", stream_.c_str(), t0);
    sink_(b + describe(first_, first_detail_, names_));
    const auto window_ns = static_cast<std::int64_t>(window_s_ * 1e9);
    Snapshot window = before;
    std::int64_t line_due = clock_.monotonic_of(t0) + window_ns;
    for (;;) {  // a summary line per window while drops continue; the end after a quiet window
      const bool stopping = !sleep_until(std::min(line_due, last_drop_ns_.load(std::memory_order_relaxed) + window_ns));
      const std::int64_t now_ns = monotonic_ns();
      const std::int64_t last = last_drop_ns_.load(std::memory_order_relaxed);
      const Snapshot now = snapshot();
      if (stopping || now_ns >= last + window_ns) {
        std::snprintf(b, sizeof b, "invalid samples on %s: %s, the last at t=%.3f s: %llu in this burst since t=%.3f s (",
                      stream_.c_str(), stopping ? "reader closed" : "drops stopped", clock_.t_of_monotonic(last),
                      static_cast<unsigned long long>(total(now) - total(before)), t0);
        sink_(b + by_reason(before, now) + "); " + std::to_string(total(now)) + " so far");
        before = now;
        if (stopping) return;
        break;
      }
      if (now_ns < line_due) continue;
      if (total(now) > total(window)) {
        std::snprintf(b, sizeof b, "invalid samples on %s: %llu dropped in the last %.1f s (", stream_.c_str(),
                      static_cast<unsigned long long>(total(now) - total(window)), window_s_);
        sink_(b + by_reason(window, now) + "); " + std::to_string(total(now)) + " so far");
      }
      window = now;
      line_due += window_ns;
    }
    armed_.store(true, std::memory_order_release);
  }
}

}  // namespace teleop::runtime
