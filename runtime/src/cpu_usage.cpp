#include "teleop/runtime/cpu_usage.hpp"

#include <sys/resource.h>
#include <time.h>

#include "teleop/runtime/experiment_clock.hpp"

namespace teleop::runtime {

namespace {
std::int64_t clock_ns(clockid_t id) {
  timespec ts;
  if (clock_gettime(id, &ts) != 0) return 0;
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
double seconds(const timeval& tv) { return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec); }
}  // namespace

CpuSample cpu_sample() {
  CpuSample s;
  s.wall_ns = monotonic_ns();
  s.process_cpu_ns = clock_ns(CLOCK_PROCESS_CPUTIME_ID);
  s.thread_cpu_ns = clock_ns(CLOCK_THREAD_CPUTIME_ID);
  rusage ru;
  if (getrusage(RUSAGE_SELF, &ru) == 0) {
    s.user_s = seconds(ru.ru_utime);
    s.system_s = seconds(ru.ru_stime);
    s.voluntary_switches = ru.ru_nvcsw;
    s.involuntary_switches = ru.ru_nivcsw;
  }
  return s;
}

CpuUse cpu_use(const CpuSample& a, const CpuSample& b) {
  CpuUse u;
  u.wall_s = 1e-9 * static_cast<double>(b.wall_ns - a.wall_ns);
  u.process_cpu_s = 1e-9 * static_cast<double>(b.process_cpu_ns - a.process_cpu_ns);
  u.thread_cpu_s = 1e-9 * static_cast<double>(b.thread_cpu_ns - a.thread_cpu_ns);
  u.user_s = b.user_s - a.user_s;
  u.system_s = b.system_s - a.system_s;
  u.voluntary_switches = b.voluntary_switches - a.voluntary_switches;
  u.involuntary_switches = b.involuntary_switches - a.involuntary_switches;
  if (u.wall_s > 0.0) {
    u.process_percent = 100.0 * u.process_cpu_s / u.wall_s;
    u.thread_percent = 100.0 * u.thread_cpu_s / u.wall_s;
  }
  return u;
}

nlohmann::json CpuUse::to_json() const {
  return {{"wall_s", wall_s},
          {"process_cpu_s", process_cpu_s},
          {"loop_thread_cpu_s", thread_cpu_s},
          {"user_s", user_s},
          {"system_s", system_s},
          {"cpu_percent", process_percent},
          {"loop_thread_cpu_percent", thread_percent},
          {"voluntary_switches", voluntary_switches},
          {"involuntary_switches", involuntary_switches}};
}

}  // namespace teleop::runtime
