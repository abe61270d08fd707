#include "process_usage.hpp"

#include <sys/resource.h>

#include <fstream>
#include <sstream>
#include <string>

namespace teleop::shaper {

ProcessUsage read_process_usage() {
  ProcessUsage u;
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream is(line);
    std::string key;
    std::int64_t kb = -1;
    is >> key >> kb;
    if (key == "VmHWM:") u.vm_hwm_kb = kb;
    if (key == "VmRSS:") u.vm_rss_kb = kb;
  }
  rusage ru{};
  if (getrusage(RUSAGE_SELF, &ru) == 0) {
    u.cpu_user_s = static_cast<double>(ru.ru_utime.tv_sec) + ru.ru_utime.tv_usec * 1e-6;
    u.cpu_system_s = static_cast<double>(ru.ru_stime.tv_sec) + ru.ru_stime.tv_usec * 1e-6;
  }
  return u;
}

}  // namespace teleop::shaper
