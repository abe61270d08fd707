#pragma once
// Resource use of this process: peak resident memory (VmHWM) and CPU time.
#include <cstdint>

namespace teleop::shaper {

struct ProcessUsage {
  std::int64_t vm_hwm_kb = -1;  ///< from /proc/self/status; -1 if unavailable
  std::int64_t vm_rss_kb = -1;
  double cpu_user_s = 0.0, cpu_system_s = 0.0;  ///< getrusage(RUSAGE_SELF)
};

ProcessUsage read_process_usage();

}  // namespace teleop::shaper
