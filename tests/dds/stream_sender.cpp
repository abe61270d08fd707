// stream_sender: a stand-in for master_node's raw writer in the shaper's stream tests, as a
// separate process so that it can be killed (kill -9) or stopped.
//   stream_sender DOMAIN PREFIX START_NS COUNT SEQ0 MODE DONE_FILE
// Waits (10 s at most) for a reader of PREFIX/master_state (+0.3 s), writes COUNT MasterState samples at
// 1 kHz (seq SEQ0.., t_exp from START_NS, q = [seq / 1000, -1]), then by MODE: "end" writes the
// END_OF_STREAM message, waits for its acknowledgement and exits 0; "hold" stays (to be killed).
// DONE_FILE is created when the samples (and the marker) are written. CYCLONEDDS_URI as set.
#include <time.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "teleop/dds/dds.hpp"
#include "teleop/runtime/experiment_clock.hpp"
#include "teleop_msgs.h"

using teleop::runtime::stamp_ns;  // the stamp clock the nodes and the shaper read

int main(int argc, char** argv) {
  if (argc != 8) {
    std::fprintf(stderr, "usage: stream_sender DOMAIN PREFIX START_NS COUNT SEQ0 end|hold DONE_FILE\n");
    return 1;
  }
  namespace tdds = teleop::dds;
  const int domain = std::stoi(argv[1]);
  const std::string prefix = argv[2], mode = argv[6], done = argv[7];
  const std::int64_t start_ns = std::stoll(argv[3]);
  const long count = std::stol(argv[4]);
  const std::uint64_t seq0 = std::stoull(argv[5]);
  if (mode != "end" && mode != "hold") {
    std::fprintf(stderr, "stream_sender: MODE must be end or hold, got '%s'\n", mode.c_str());
    return 1;
  }
  tdds::Participant pp(domain);
  tdds::Topic<teleop_msgs_MasterState> topic(pp, prefix + "/master_state", teleop_msgs_MasterState_desc);
  tdds::Qos q;
  q.reliable(DDS_MSECS(10)).keep_all();
  tdds::Writer<teleop_msgs_MasterState> w(pp, topic, q);
  if (!w.wait_for_match(1, std::chrono::seconds(10))) {
    std::fprintf(stderr, "stream_sender: no reader of %s/master_state within 10 s\n", prefix.c_str());
    return 2;
  }
  // The reader's side of a match can lag the writer's: a volatile reader misses what is written
  // before it knows the writer (seen here: the first sample of 500 lost, 1 run in 4).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  teleop_msgs_MasterState m{};
  for (long i = 0; i < count; ++i) {
    m = teleop_msgs_MasterState{};
    m.seq = seq0 + static_cast<std::uint64_t>(i);
    m.source_stamp_ns = stamp_ns();
    m.t_exp = static_cast<double>(m.source_stamp_ns - start_ns) * 1e-9;
    m.n_joints = 2;
    m.q[0] = static_cast<double>(m.seq) * 1e-3;
    m.q[1] = -1.0;
    if (w.write(m, m.source_stamp_ns) != DDS_RETCODE_OK) std::fprintf(stderr, "stream_sender: write failed\n");
    next.tv_nsec += 1'000'000;
    if (next.tv_nsec >= 1'000'000'000) {
      next.tv_nsec -= 1'000'000'000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }
  if (mode == "end") {
    teleop_msgs_MasterState e{};
    e.seq = m.seq + 1;
    e.source_stamp_ns = stamp_ns();
    e.t_exp = m.t_exp;
    e.flags = teleop_msgs_FLAG_END_OF_STREAM;
    if (w.write(e, e.source_stamp_ns) != DDS_RETCODE_OK || w.wait_for_acks(std::chrono::seconds(2)) != DDS_RETCODE_OK)
      std::fprintf(stderr, "stream_sender: end-of-stream marker not acknowledged\n");
  }
  std::ofstream(done) << stamp_ns() << "\n";
  std::fprintf(stderr, "stream_sender: %ld samples written%s\n", count, mode == "end" ? " and the end marker" : "");
  if (mode == "hold")
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  return 0;
}
