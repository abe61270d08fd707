// LD_PRELOAD shim for the end-to-end clock test (e2e_faults.py realtime_step): CLOCK_REALTIME as a
// host whose clock is being corrected shows it, the same for every process of the test (the
// instants are real CLOCK_REALTIME ns):
//   TELEOP_TEST_RT_RAMP_FROM_NS, TELEOP_TEST_RT_RAMP_RATE: from that instant on, realtime gains
//     RATE s per s (0.005: the 5 ms/s a CI run of stop 17 saw on this VM);
//   TELEOP_TEST_RT_STEPS="AT_NS:STEP_NS,...": at each instant AT_NS, realtime steps by STEP_NS.
// Every other clock, and realtime before the instants, passes through unchanged.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdint.h>
#include <stdlib.h>
#include <time.h>

typedef int (*clock_gettime_fn)(clockid_t, struct timespec*);

enum { kMaxSteps = 8 };
static clock_gettime_fn real_clock_gettime;
static int64_t ramp_from = -1;
static double ramp_rate;
static int64_t step_at[kMaxSteps], step_ns[kMaxSteps];
static int steps;

__attribute__((constructor)) static void init(void) {
  real_clock_gettime = (clock_gettime_fn)dlsym(RTLD_NEXT, "clock_gettime");
  const char* v = getenv("TELEOP_TEST_RT_RAMP_FROM_NS");
  if (v && *v) ramp_from = strtoll(v, NULL, 10);
  v = getenv("TELEOP_TEST_RT_RAMP_RATE");
  if (v && *v) ramp_rate = strtod(v, NULL);
  v = getenv("TELEOP_TEST_RT_STEPS");
  char* p = (char*)v;
  while (p && *p && steps < kMaxSteps) {
    step_at[steps] = strtoll(p, &p, 10);
    if (*p++ != ':') break;
    step_ns[steps++] = strtoll(p, &p, 10);
    if (*p == ',') ++p;
  }
}

int clock_gettime(clockid_t id, struct timespec* ts) {
  if (!real_clock_gettime) init();
  const int rc = real_clock_gettime(id, ts);
  if (rc != 0 || (id != CLOCK_REALTIME && id != CLOCK_REALTIME_COARSE)) return rc;
  const int64_t real = (int64_t)ts->tv_sec * 1000000000LL + ts->tv_nsec;
  int64_t t = real;
  if (ramp_from >= 0 && real > ramp_from) t += (int64_t)(ramp_rate * (double)(real - ramp_from));
  for (int i = 0; i < steps; ++i)
    if (real >= step_at[i]) t += step_ns[i];
  ts->tv_sec = (time_t)(t / 1000000000LL);
  ts->tv_nsec = (long)(t % 1000000000LL);
  return rc;
}
