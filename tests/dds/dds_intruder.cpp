// dds_intruder: publishes plausible MasterState samples (q_m a slow sine of a given amplitude) on
// one topic, with or without DDS Security credentials; the secure-profile test uses it both as
// the legitimate master (identity master on <prefix>/master_state) and as the intruders on
// <prefix>/master_state_delayed. Prints one JSON line: what was created, matched and written.
// Exit: 0 wrote the samples (whether anyone took them or not), 1 usage, 4 the participant or the
// writer was refused (e.g. "Not Allowed By Security"), with the reason in the JSON.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "secure_probe_common.hpp"
#include "teleop/dds/error.hpp"
#include "teleop/dds/topic.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/node/node_options.hpp"
#include "teleop/node/node_qos.hpp"
#include "teleop/runtime/experiment_clock.hpp"
#include "teleop_msgs.h"

namespace {

using namespace teleop;

struct Options {
  int domain = 0;
  std::string topic;
  double rate_hz = 1000.0;
  long count = 1000;
  double amplitude = 0.2;  // rad: plausible, and twenty times the task's q_m (issue 6)
  double match_wait_s = 2.0;
  std::int64_t start_ns = 0;
  probe::SecurityOptions sec;
};

void sleep_until_rt(std::int64_t stamp) {  // a stamp-clock instant, slept to on CLOCK_MONOTONIC
  const std::int64_t t_ns = runtime::monotonic_of_stamp(stamp);
  timespec ts{static_cast<time_t>(t_ns / 1000000000), static_cast<long>(t_ns % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

int run(const Options& o) {
  nlohmann::json out = {{"topic", o.topic}, {"secure", !o.sec.dir.empty()}, {"identity", o.sec.identity},
                        {"created", false}, {"matched_max", 0}, {"written", 0}, {"write_errors", 0}};
  return probe::run_and_report(out, [&] {
    const dds::Participant pp = probe::open_probe_participant(o.domain, o.sec);
    dds_guid_t guid;
    dds::check(dds_get_guid(pp.handle(), &guid), "dds_get_guid");
    out["guid"] = probe::guid_hex(guid);
    const dds::Topic<teleop_msgs_MasterState> topic(pp, o.topic, teleop_msgs_MasterState_desc);
    dds::Writer<teleop_msgs_MasterState> writer(pp, topic, node::raw_writer_qos());
    out["created"] = true;
    // Wait (bounded) for a reader to match, as a real intruder would, then write regardless.
    const std::int64_t start = o.start_ns > 0 ? o.start_ns : runtime::stamp_ns();
    const std::int64_t match_deadline = runtime::stamp_ns() + static_cast<std::int64_t>(o.match_wait_s * 1e9);
    std::uint32_t matched_max = 0;
    while (runtime::stamp_ns() < std::max(match_deadline, start) && matched_max == 0) {
      matched_max = std::max(matched_max, writer.matched_count());
      sleep_until_rt(runtime::stamp_ns() + 10000000);
    }
    sleep_until_rt(std::max(start, runtime::stamp_ns()));
    const double dt = 1.0 / o.rate_hz;
    long written = 0, errors = 0;
    for (long k = 0; k < o.count; ++k) {
      sleep_until_rt(start + static_cast<std::int64_t>(std::llround(k * dt * 1e9)));
      const std::int64_t now = runtime::stamp_ns();
      teleop_msgs_MasterState m{};
      m.seq = static_cast<unsigned long long>(k + 1);
      m.source_stamp_ns = now;
      m.t_exp = (now - start) * 1e-9;
      m.n_joints = 2;
      m.q[0] = o.amplitude * std::sin(0.1 * M_PI * m.t_exp);  // the shape of tau_hum (4.1)
      m.q[1] = o.amplitude * std::sin(0.2 * M_PI * m.t_exp);
      if (writer.write(m, now) == DDS_RETCODE_OK) ++written; else ++errors;
      if ((k & 63) == 0) matched_max = std::max(matched_max, writer.matched_count());
    }
    matched_max = std::max(matched_max, writer.matched_count());
    out["matched_max"] = matched_max;
    out["written"] = written;
    out["write_errors"] = errors;
    sleep_until_rt(runtime::stamp_ns() + 300000000);  // let reliable retransmissions finish
  });
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"dds_intruder: publishes plausible MasterState samples on one topic (secure-profile test)"};
  probe::add_common_options(app, o.domain, o.topic, o.sec);
  app.add_option("--rate", o.rate_hz, "samples per second")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--count", o.count, "samples to write")->check(CLI::Range(1L, 10000000L));
  app.add_option("--amplitude", o.amplitude, "q_m amplitude, rad")->check(CLI::Range(0.0, 10.0));
  app.add_option("--match-wait", o.match_wait_s, "wait this long for a reader before writing, s")
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--start-at-ns", o.start_ns, "CLOCK_REALTIME ns of the first sample (default now)");
  if (const int rc = probe::parse_or_exit(app, argc, argv); rc >= 0) return rc;
  return run(o);
}
