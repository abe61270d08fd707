// dds_latency_bench: one-way latency at a fixed rate (default 1 kHz) of
//   (a) a direct DDS hop: dds_feed process -> this process, and
//   (b) the hop through a running channel_shaper at zero delay (constant 0, no loss):
//       dds_feed -> channel_shaper -> this process (two DDS hops plus the delay line),
// measured as receive CLOCK_REALTIME minus the sample's source timestamp (one host, one clock).
// Prints median/p99/p99.9/max and lost counts for both, and the shaper's own release error.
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

/// Collects one-way latencies of samples with seq in [warmup, warmup + n).
class LatencySink {
 public:
  LatencySink(std::uint64_t warmup, std::uint64_t n) : warmup_(warmup), n_(n), lat_us_(n, NAN) {}
  void on_sample(const teleop_msgs_MasterState& m, const dds_sample_info_t& si) {
    const std::int64_t now = teleop::bench::realtime_ns();
    if (m.seq < warmup_ || m.seq >= warmup_ + n_) return;
    std::lock_guard<std::mutex> lk(mu_);
    lat_us_[m.seq - warmup_] = (now - si.source_timestamp) * 1e-3;
  }
  struct Result {
    std::uint64_t received = 0, lost = 0;
    double median = NAN, p99 = NAN, p999 = NAN, max = NAN;
  };
  Result result() const {
    std::lock_guard<std::mutex> lk(mu_);
    std::vector<double> v;
    for (double x : lat_us_)
      if (!std::isnan(x)) v.push_back(x);
    Result r;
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
};

tdds::Qos reader_qos() {  // the shaper's own receive mode: reliable, keep-all, listener
  tdds::Qos q;
  q.reliable().keep_all();
  return q;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void print_row(const char* name, const LatencySink::Result& r) {
  std::printf("%-28s %8llu %6llu %10.1f %10.1f %10.1f %10.1f\n", name, static_cast<unsigned long long>(r.received),
              static_cast<unsigned long long>(r.lost), r.median, r.p99, r.p999, r.max);
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t samples = 5000, warmup = 300;
  double rate = 1000.0;
  int domain = 210;
  std::string dds_config = std::string(TELEOP_SOURCE_DIR) + "/config/cyclonedds/loopback.xml";
  std::string out_dir = "/tmp/dds_latency_bench";
  std::string shaper_exe = CHANNEL_SHAPER_EXE, feed_exe = DDS_FEED_EXE;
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
  if (const int rc = teleop::cli::parse(app, "dds_latency_bench", argc, argv); rc >= 0) return rc;

  try {
    fs::create_directories(out_dir);
    const std::string dds_abs = fs::absolute(dds_config).string();
    if (!fs::is_regular_file(dds_abs)) throw std::runtime_error("--dds-config " + dds_abs + " not found");
    setenv("CYCLONEDDS_URI", ("file://" + dds_abs).c_str(), 1);  // children inherit it
    const std::uint64_t total = warmup + samples;
    const std::vector<std::string> feed_common = {feed_exe, "--domain", std::to_string(domain), "--rate",
                                                  std::to_string(rate), "--count", std::to_string(total),
                                                  "--forward-only"};
    tdds::Participant pp(domain);

    // (a) direct hop
    LatencySink direct(warmup, samples);
    {
      tdds::Topic<teleop_msgs_MasterState> t(pp, "bench_direct/master_state", teleop_msgs_MasterState_desc);
      tdds::Reader<teleop_msgs_MasterState> r(pp, t, reader_qos(), [&](const auto& m, const auto& si) { direct.on_sample(m, si); });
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
      const pid_t shaper = spawn({shaper_exe, "--config", yaml, "--out", out_dir + "/shaper", "--duration",
                                  std::to_string(run_s), "--dds-config", dds_abs},
                                 out_dir + "/shaper.log");
      tdds::Topic<teleop_msgs_MasterState> t(pp, "bench_shaped/master_state_delayed", teleop_msgs_MasterState_desc);
      tdds::Reader<teleop_msgs_MasterState> r(pp, t, reader_qos(), [&](const auto& m, const auto& si) { shaped.on_sample(m, si); });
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
    std::printf("%-28s %8s %6s %10s %10s %10s %10s\n", "hop", "received", "lost", "median", "p99", "p99.9", "max");
    print_row("direct", direct.result());
    print_row("via channel_shaper (T=0)", shaped.result());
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
