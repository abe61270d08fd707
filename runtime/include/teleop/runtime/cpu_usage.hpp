#pragma once
// CPU use of this process and of the calling thread, from clock_gettime(CLOCK_PROCESS_CPUTIME_ID /
// CLOCK_THREAD_CPUTIME_ID) and getrusage (user/system split, context switches).
#include <cstdint>

#include <nlohmann/json.hpp>

namespace teleop::runtime {

struct CpuSample {
  std::int64_t wall_ns = 0;         ///< CLOCK_MONOTONIC
  std::int64_t process_cpu_ns = 0;  ///< all threads
  std::int64_t thread_cpu_ns = 0;   ///< the thread that took the sample
  double user_s = 0.0, system_s = 0.0;
  std::int64_t voluntary_switches = 0, involuntary_switches = 0;  ///< whole process
};

CpuSample cpu_sample();

/// CPU use between two samples: process and thread CPU time as % of one CPU over the wall time.
struct CpuUse {
  double wall_s = 0.0, process_cpu_s = 0.0, thread_cpu_s = 0.0, user_s = 0.0, system_s = 0.0;
  double process_percent = 0.0, thread_percent = 0.0;
  std::int64_t voluntary_switches = 0, involuntary_switches = 0;
  nlohmann::json to_json() const;
};

/// `a` and `b` must come from the same thread for thread_percent to mean anything.
CpuUse cpu_use(const CpuSample& a, const CpuSample& b);

}  // namespace teleop::runtime
