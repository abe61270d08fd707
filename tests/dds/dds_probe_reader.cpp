// dds_probe_reader: a reader in the slave's place (same QoS as slave_node's delayed reader) that
// counts the MasterState samples it receives per writing participant (GUID from the matched
// publication), for a fixed time. Prints one JSON object: total, by_participant {guid: {count,
// q_abs_max}}, matched_max. Exit: 0 ran, 1 usage, 4 the participant or the reader was refused.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "secure_probe_common.hpp"
#include "teleop/dds/error.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/topic.hpp"
#include "teleop/node/node_options.hpp"
#include "teleop/node/node_qos.hpp"
#include "teleop/runtime/experiment_clock.hpp"
#include "teleop_msgs.h"

namespace {

using namespace teleop;

struct Options {
  int domain = 0;
  std::string topic;
  double duration_s = 10.0;
  probe::SecurityOptions sec;
};

struct PerWriter {
  std::string participant;
  std::uint64_t count = 0;
  double q_abs_max = 0.0;
};

int run(const Options& o) {
  nlohmann::json out = {{"topic", o.topic}, {"secure", !o.sec.dir.empty()}, {"identity", o.sec.identity}};
  return probe::run_and_report(out, [&] {
    const dds::Participant pp = probe::open_probe_participant(o.domain, o.sec);
    const dds::Topic<teleop_msgs_MasterState> topic(pp, o.topic, teleop_msgs_MasterState_desc);
    std::mutex mu;
    std::map<dds_instance_handle_t, PerWriter> writers;
    std::uint64_t total = 0, end_markers = 0;
    dds_entity_t rd = 0;
    dds::Reader<teleop_msgs_MasterState> reader(pp, topic, node::delayed_reader_qos());
    rd = reader.handle();
    reader.on_data([&](const teleop_msgs_MasterState& m, const dds_sample_info_t& info) {
      const std::lock_guard<std::mutex> lock(mu);
      if (m.flags & teleop_msgs_FLAG_END_OF_STREAM) {  // the in-band end marker carries no sample
        ++end_markers;
        return;
      }
      ++total;
      PerWriter& w = writers[info.publication_handle];
      if (w.participant.empty()) {  // first sample of this writer: who is it?
        dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(rd, info.publication_handle);
        w.participant = ep ? probe::guid_hex(ep->participant_key) : "unknown";
        if (ep) dds_builtintopic_free_endpoint(ep);
      }
      ++w.count;
      for (std::uint32_t j = 0; j < std::min<std::uint32_t>(m.n_joints, teleop_msgs_MAX_JOINTS); ++j)
        w.q_abs_max = std::max(w.q_abs_max, std::fabs(m.q[j]));
    });
    out["created"] = true;
    std::uint32_t matched_max = 0;
    const std::int64_t end = runtime::stamp_ns() + static_cast<std::int64_t>(o.duration_s * 1e9);
    while (runtime::stamp_ns() < end) {
      matched_max = std::max(matched_max, reader.matched_count());
      const timespec ts{0, 20000000};
      nanosleep(&ts, nullptr);
    }
    reader.on_data(nullptr);  // waits for a running callback
    const std::lock_guard<std::mutex> lock(mu);
    nlohmann::json by = nlohmann::json::object();
    for (const auto& [ih, w] : writers) {
      if (!by.contains(w.participant)) by[w.participant] = {{"count", 0}, {"q_abs_max", 0.0}};
      nlohmann::json& e = by[w.participant];  // a participant may have had several writers
      e["count"] = e["count"].get<std::uint64_t>() + w.count;
      e["q_abs_max"] = std::max(e["q_abs_max"].get<double>(), w.q_abs_max);
    }
    out["total"] = total;
    out["end_markers"] = end_markers;  // END_OF_STREAM messages (not samples)
    out["by_participant"] = by;
    out["matched_max"] = matched_max;
  });
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"dds_probe_reader: counts MasterState samples per writing participant (secure-profile test)"};
  probe::add_common_options(app, o.domain, o.topic, o.sec);
  app.add_option("--duration", o.duration_s, "how long to listen, s")->check(CLI::Range(0.1, 600.0));
  if (const int rc = probe::parse_or_exit(app, argc, argv); rc >= 0) return rc;
  return run(o);
}
