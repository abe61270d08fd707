// dds_latency_bench: one-way latency at a fixed rate (default 1 kHz) of
//   (a) a direct DDS hop: dds_feed process -> this process, and
//   (b) the hop through a running channel_shaper at zero delay (constant 0, no loss):
//       dds_feed -> channel_shaper -> this process (two DDS hops plus the delay line),
// measured as receive CLOCK_REALTIME minus the sample's source timestamp (one host, one clock).
// Prints median/p99/p99.9/max and lost counts for both, and the shaper's own release error.
// Transport: whatever --dds-config selects (bench/shm_latency.sh: loopback UDP vs. shared memory).
// Each row also counts the samples Cyclone handed over on one of its network receive threads
// ("recv*"): with shared memory they come from the iceoryx listener thread instead, so the count
// shows which transport really carried them. --keep-last N: reader and feed KEEP_LAST N instead of
// the shaper's KEEP_ALL, the shaper's raw reader too (shared memory takes KEEP_LAST only; at most
// 256, iceoryx's queue). --json FILE: the rows as JSON.
#include <pthread.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_clock.hpp"
#include "teleop/dds/dds.hpp"
#include "teleop/exit_codes.hpp"
#include "teleop/util/cli.hpp"
#include "teleop_msgs.h"

extern char** environ;
namespace fs = std::filesystem;
namespace tdds = teleop::dds;
using namespace std::chrono_literals;

namespace {

pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
  return pid;
}

int wait_exit(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

/// True on Cyclone's network receive threads ("recv", "recvUC", "recvMC"): the sample came by UDP.
bool on_network_receive_thread() {
  char name[16] = {};
  pthread_getname_np(pthread_self(), name, sizeof name);
  return std::strncmp(name, "recv", 4) == 0;
}

/// Collects one-way latencies of samples with seq in [warmup, warmup + n).
class LatencySink {
 public:
  LatencySink(std::uint64_t warmup, std::uint64_t n) : warmup_(warmup), n_(n), lat_us_(n, NAN) {}
  void on_sample(const teleop_msgs_MasterState& m, const dds_sample_info_t& si) {
    const std::int64_t now = teleop::bench::stamp_ns();
    if (m.seq < warmup_ || m.seq >= warmup_ + n_) return;
    const bool net = on_network_receive_thread();
    std::lock_guard<std::mutex> lk(mu_);
    lat_us_[m.seq - warmup_] = (now - si.source_timestamp) * 1e-3;
    if (net) ++on_net_thread_;
  }
  struct Result {
    std::uint64_t received = 0, lost = 0, on_net_thread = 0;
    double median = NAN, p99 = NAN, p999 = NAN, max = NAN;
  };
  Result result() const {
    std::lock_guard<std::mutex> lk(mu_);
    std::vector<double> v;
    for (double x : lat_us_)
      if (!std::isnan(x)) v.push_back(x);
    Result r;
    r.on_net_thread = on_net_thread_;
    r.received = v.size();
    r.lost = n_ - v.size();
    if (v.empty()) return r;
    std::sort(v.begin(), v.end());
    auto q = [&](double p) { return v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p * v.size())) - 1)]; };
    r.median = q(0.5);
    r.p99 = q(0.99);
    r.p999 = q(0.999);
    r.max = v.back();
    return r;
  }

 private:
  std::uint64_t warmup_, n_;
  mutable std::mutex mu_;
  std::vector<double> lat_us_;
  std::uint64_t on_net_thread_ = 0;
};

tdds::Qos reader_qos(int keep_last) {  // default: the shaper's own receive mode (reliable, keep-all, listener)
  tdds::Qos q;
  q.reliable();
  if (keep_last > 0)
    q.keep_last(keep_last);
  else
    q.keep_all();
  return q;
}

nlohmann::json to_json(const LatencySink::Result& r) {
  return {{"received", r.received}, {"lost", r.lost},  {"on_network_thread", r.on_net_thread},
          {"median_us", r.median},  {"p99_us", r.p99}, {"p99_9_us", r.p999}, {"max_us", r.max}};
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void print_row(const char* name, const LatencySink::Result& r) {
  std::printf("%-28s %8llu %6llu %10.1f %10.1f %10.1f %10.1f %10llu\n", name, static_cast<unsigned long long>(r.received),
              static_cast<unsigned long long>(r.lost), r.median, r.p99, r.p999, r.max,
              static_cast<unsigned long long>(r.on_net_thread));
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t samples = 5000, warmup = 300;
  double rate = 1000.0;
  int domain = 210;
  std::string dds_config = std::string(TELEOP_SOURCE_DIR) + "/config/cyclonedds/loopback.xml";
  std::string out_dir = "/tmp/dds_latency_bench";
  std::string shaper_exe = CHANNEL_SHAPER_EXE, feed_exe = DDS_FEED_EXE, json_out;
  int keep_last = 0;
  CLI::App app{"dds_latency_bench: one-way latency, direct DDS hop vs. through channel_shaper at zero delay"};
  app.add_option("--samples", samples, "measured samples per hop")
      ->capture_default_str()
      ->transform(teleop::cli::integer_in(1, 100'000'000));
  app.add_option("--warmup", warmup, "samples discarded first")
      ->capture_default_str()
      ->transform(teleop::cli::integer_in(0, 100'000'000));
  app.add_option("--rate", rate, "Hz")->capture_default_str()->check(teleop::cli::number_in(0.0, 100000.0, true));
  app.add_option("--domain", domain, "DDS domain (keep it private)")
      ->capture_default_str()
      ->transform(teleop::cli::integer_in(0, 232));
  app.add_option("--dds-config", dds_config, "Cyclone XML for all processes")->capture_default_str();
  app.add_option("--out", out_dir, "work directory (shaper output, logs)")->capture_default_str();
  app.add_option("--shaper", shaper_exe, "channel_shaper binary")->capture_default_str();
  app.add_option("--feed", feed_exe, "dds_feed binary")->capture_default_str();
  app.add_option("--keep-last", keep_last, "reader, feed and the shaper's raw reader KEEP_LAST N (0: KEEP_ALL)")
      ->capture_default_str()
      ->transform(teleop::cli::integer_in(0, 256));
  app.add_option("--json", json_out, "also write the results to this JSON file");
  if (const int rc = teleop::cli::parse(app, "dds_latency_bench", argc, argv); rc >= 0) return rc;

  try {
    fs::create_directories(out_dir);
    const std::string dds_abs = fs::absolute(dds_config).string();
    if (!fs::is_regular_file(dds_abs)) throw std::runtime_error("--dds-config " + dds_abs + " not found");
    setenv("CYCLONEDDS_URI", ("file://" + dds_abs).c_str(), 1);  // children inherit it
    const std::uint64_t total = warmup + samples;
    const std::vector<std::string> feed_common = {feed_exe, "--domain", std::to_string(domain), "--rate",
                                                  std::to_string(rate), "--count", std::to_string(total),
                                                  "--forward-only", "--keep-last", std::to_string(keep_last)};
    tdds::Participant pp(domain);

    // (a) direct hop
    LatencySink direct(warmup, samples);
    {
      tdds::Topic<teleop_msgs_MasterState> t(pp, "bench_direct/master_state", teleop_msgs_MasterState_desc);
      tdds::Reader<teleop_msgs_MasterState> r(pp, t, reader_qos(keep_last), [&](const auto& m, const auto& si) { direct.on_sample(m, si); });
      auto args = feed_common;
      args.insert(args.end(), {"--prefix", "bench_direct"});
      const int rc = wait_exit(spawn(args, out_dir + "/feed_direct.log"));
      if (rc != 0) throw std::runtime_error("dds_feed (direct) failed: " + slurp(out_dir + "/feed_direct.log"));
      std::this_thread::sleep_for(200ms);
    }

    // (b) through channel_shaper, constant zero delay, no loss
    LatencySink shaped(warmup, samples);
    nlohmann::json shaper_summary;
    {
      const std::string yaml = out_dir + "/shaper.yaml";
      std::ofstream(yaml) << "run:\n  name: dds_latency_bench\n  rate_hz: " << rate << "\n"
                          << "channel:\n  forward: {process: constant, value_s: 0.0, loss: 0.0}\n"
                          << "  backward: {process: constant, value_s: 0.0, loss: 0.0}\n"
                          << "dds:\n  domain: " << domain << "\n  topic_prefix: bench_shaped\n";
      const double run_s = static_cast<double>(total) / rate + 60.0;  // stopped by SIGTERM when done
      // --keep-last N: the shaper's raw reader too (channel_shaper --raw-keep-last), so that
      // shared memory can carry both hops, as run.sh --shm runs it.
      std::vector<std::string> shaper_args = {shaper_exe, "--config", yaml, "--out", out_dir + "/shaper", "--duration",
                                              std::to_string(run_s), "--dds-config", dds_abs};
      if (keep_last > 0) shaper_args.insert(shaper_args.end(), {"--raw-keep-last", std::to_string(keep_last)});
      const pid_t shaper = spawn(shaper_args, out_dir + "/shaper.log");
      tdds::Topic<teleop_msgs_MasterState> t(pp, "bench_shaped/master_state_delayed", teleop_msgs_MasterState_desc);
      tdds::Reader<teleop_msgs_MasterState> r(pp, t, reader_qos(keep_last), [&](const auto& m, const auto& si) { shaped.on_sample(m, si); });
      if (!r.wait_for_match(1, 10s)) {
        kill(shaper, SIGKILL);
        wait_exit(shaper);
        throw std::runtime_error("channel_shaper did not come up: " + slurp(out_dir + "/shaper.log"));
      }
      auto args = feed_common;
      args.insert(args.end(), {"--prefix", "bench_shaped"});
      const int rc = wait_exit(spawn(args, out_dir + "/feed_shaped.log"));
      std::this_thread::sleep_for(200ms);
      kill(shaper, SIGTERM);
      const int src = wait_exit(shaper);
      if (rc != 0) throw std::runtime_error("dds_feed (shaped) failed: " + slurp(out_dir + "/feed_shaped.log"));
      if (src != 0) throw std::runtime_error("channel_shaper failed: " + slurp(out_dir + "/shaper.log"));
      shaper_summary = nlohmann::json::parse(slurp(out_dir + "/shaper/summary.json"));
    }

    std::printf("one-way latency at %.0f Hz, %llu samples after %llu warm-up (us)\n", rate,
                static_cast<unsigned long long>(samples), static_cast<unsigned long long>(warmup));
    std::printf("%-28s %8s %6s %10s %10s %10s %10s %10s\n", "hop", "received", "lost", "median", "p99", "p99.9", "max",
                "net thread");
    print_row("direct", direct.result());
    print_row("via channel_shaper (T=0)", shaped.result());
    std::printf("(net thread: samples handed over on Cyclone's network receive threads, i.e. carried by UDP)\n");
    if (!json_out.empty()) {
      const nlohmann::json j = {{"rate_hz", rate},
                                {"keep_last", keep_last},
                                {"dds_config", dds_abs},
                                {"direct", to_json(direct.result())},
                                {"via_shaper", to_json(shaped.result())},
                                {"shaper_release_error_us", shaper_summary["fwd"]["release_error_us"]},
                                {"shaper_raw_reader", shaper_summary["fwd"]["raw_reader"]}};
      std::ofstream jf(json_out);
      jf << j.dump(2) << "\n";
      if (!jf) throw std::runtime_error("cannot write --json " + json_out);
    }
    const auto& f = shaper_summary["fwd"];
    const auto& re = f["release_error_us"];
    std::printf("shaper fwd: received %llu, released %llu, lost %llu, in flight at end %llu\n",
                f["received"].get<unsigned long long>(), f["released"].get<unsigned long long>(),
                f["lost"].get<unsigned long long>(), f["in_flight_at_end"].get<unsigned long long>());
    std::printf("shaper release error (release - due, us): median %.1f  p99 %.1f  max %.1f  mean %.1f\n",
                re["median"].get<double>(), re["p99"].get<double>(), re["max"].get<double>(), re["mean"].get<double>());
    std::printf("shaper process: VmHWM %lld kB, CPU %.2f s user + %.2f s system over %.1f s\n",
                shaper_summary["process"]["vm_hwm_kb"].get<long long>(),
                shaper_summary["process"]["cpu_user_s"].get<double>(),
                shaper_summary["process"]["cpu_system_s"].get<double>(), shaper_summary["process"]["wall_s"].get<double>());
    return teleop::kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_latency_bench: %s\n", e.what());
    return teleop::kExitRuntime;
  }
}
