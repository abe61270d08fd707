#pragma once
// ReleaseThread: the one thread that releases the samples of both shaper directions (issue 9: at
// 10 kHz two release threads, each woken per due time, could not keep up on 2 vCPUs). It sleeps
// until the earliest due time of all its sources, then lets each source publish every sample due
// by now in one batch, so samples of both directions due in the same tick cost one wake-up. A
// source's listener calls wake() only when it queued a new earliest sample (no wake-up per sample).
// Optional SCHED_FIFO priority for the thread (start()). Counters for the summary's
// "release_thread" section (per-stage timing: the profile of the release path).
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "shaper_clock.hpp"
#include "teleop/runtime/us_histogram.hpp"

namespace teleop::shaper {

class ReleaseThread {
 public:
  struct Source {
    std::function<std::optional<double>()> next_due;  ///< earliest due time held (experiment s), locks its own mutex
    std::function<std::size_t(double now)> release;   ///< publish every sample due by `now`; returns the count
  };

  explicit ReleaseThread(std::int64_t start_ns) : start_ns_(start_ns) {}
  ~ReleaseThread() { stop(); }
  ReleaseThread(const ReleaseThread&) = delete;
  ReleaseThread& operator=(const ReleaseThread&) = delete;

  /// Before start() only.
  void add(Source s) { sources_.push_back(std::move(s)); }

  /// Starts the thread; rt_priority > 0 asks for SCHED_FIFO (the answer is in rt_granted()).
  /// Wake this long before a due time and spin on the clock until it (0: sleep to the due time). The
  /// host's wake-up latency (~40 us here, a bare loop's median lateness) is then paid before the due time
  /// instead of after it, for up to spin_ns of busy CPU per release. Call before start().
  void set_spin_ns(std::int64_t spin_ns) { spin_ns_ = spin_ns; }

  void start(int rt_priority) {
    rt_requested_ = rt_priority;
    thread_ = std::thread([this] { loop(); });
    pthread_setname_np(thread_.native_handle(), "release");  // per-thread CPU in /proc/PID/task/*/comm
    if (rt_priority > 0) {
      sched_param sp{};
      sp.sched_priority = rt_priority;
      const int rc = pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &sp);
      rt_granted_ = rc == 0;
      if (rc != 0) rt_error_ = std::strerror(rc);
    }
  }

  /// A source queued a new earliest sample: re-evaluate the sleep. Cheap when nobody sleeps.
  void wake() {
    {
      std::lock_guard<std::mutex> lk(mu_);
      pending_ = true;
      if (!sleeping_) return;
    }
    cv_.notify_one();
  }

  void stop() {
    {
      std::lock_guard<std::mutex> lk(mu_);
      stop_ = true;
    }
    cv_.notify_one();
    if (thread_.joinable()) thread_.join();
  }

  bool rt_granted() const { return rt_granted_; }
  const std::string& rt_error() const { return rt_error_; }

  /// Valid after stop(): wake-ups, batches, samples per batch, time spent publishing.
  nlohmann::json to_json() const {
    return {{"threads", 1},
            {"sources", sources_.size()},
            {"rt_priority_requested", rt_requested_},
            {"rt_granted", rt_granted_},
            {"spin_us", 1e-3 * static_cast<double>(spin_ns_)},
            {"spins", spins_},
            {"wakeups", wakeups_},
            {"woken_early", woken_early_},
            {"batches", batches_},
            {"released", released_},
            {"mean_batch", batches_ ? static_cast<double>(released_) / static_cast<double>(batches_) : 0.0},
            {"max_batch", max_batch_},
            {"busy_s", 1e-9 * static_cast<double>(busy_ns_)},
            {"batch_work_us",
             {{"median", batch_work_.quantile_us(0.5)}, {"p99", batch_work_.quantile_us(0.99)}, {"max", batch_work_.max_us()}}}};
  }

 private:
  void loop() {
    prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);  // wake within ~us of the deadline, not 50 us later
    for (;;) {
      std::optional<double> next;
      for (const Source& s : sources_) {
        const std::optional<double> d = s.next_due();
        if (d && (!next || *d < *next)) next = d;
      }
      const std::int64_t t0 = stamp_ns();
      const double now = exp_time(t0, start_ns_);
      if (next && *next <= now) {  // one batch per source: everything due by now
        std::size_t n = 0;
        for (const Source& s : sources_) n += s.release(now);
        const std::int64_t t1 = stamp_ns();
        busy_ns_ += t1 - t0;
        batch_work_.add_ns(t1 - t0);
        ++batches_;
        released_ += n;
        if (n > max_batch_) max_batch_ = n;
        continue;
      }
      std::unique_lock<std::mutex> lk(mu_);
      if (stop_) return;
      if (pending_) {  // a new earliest sample arrived since the scan: scan again
        pending_ = false;
        continue;
      }
      if (next && spin_ns_ > 0 && stamp_of(*next, start_ns_) - t0 <= spin_ns_) {
        lk.unlock();  // within the spin window: a sample arriving meanwhile is seen by the next scan
        const std::int64_t due_ns = stamp_of(*next, start_ns_);
        while (stamp_ns() < due_ns) {
        }
        ++spins_;
        continue;
      }
      sleeping_ = true;
      if (next) {
        // steady_clock is CLOCK_MONOTONIC: the due time's stamp, mapped back (no realtime step moves it).
        const auto deadline = std::chrono::steady_clock::time_point(
            std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                std::chrono::nanoseconds(runtime::monotonic_of_stamp(stamp_of(*next, start_ns_) - spin_ns_))));
        cv_.wait_until(lk, deadline, [this] { return stop_ || pending_; });
      } else {
        cv_.wait(lk, [this] { return stop_ || pending_; });
      }
      sleeping_ = false;
      ++wakeups_;
      if (pending_) ++woken_early_;
      pending_ = false;
      if (stop_) return;
    }
  }

  const std::int64_t start_ns_;
  std::vector<Source> sources_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false, pending_ = false, sleeping_ = false;  // under mu_
  int rt_requested_ = 0;
  bool rt_granted_ = false;
  std::string rt_error_;
  std::int64_t spin_ns_ = 0;
  std::uint64_t spins_ = 0;  // the thread's
  std::uint64_t wakeups_ = 0, woken_early_ = 0, batches_ = 0, released_ = 0, max_batch_ = 0;  // the thread's
  std::int64_t busy_ns_ = 0;
  runtime::UsHistogram batch_work_;
  std::thread thread_;
};

}  // namespace teleop::shaper
