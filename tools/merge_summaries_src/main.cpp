// merge_summaries: one distributed run's summaries -> DIR/summary.json in the simulator's layout,
// and the simulator's result table on stdout.
//   merge_summaries --master M.json --slave S.json --shaper SH.json [--delays SH/delays.csv]
//                   --out OUT.json [--exit-code name=code ...] [--launch-wall-s W] [--hosts HOSTS.json]
//                   [--start-at-ns N] [--interrupted]
// Without --exit-code / --launch-wall-s (a merge by hand) it says on stderr which keys the merged
// summary lacks, and lists them in its "missing". --exit-code names each process once (master,
// slave, shaper, arm_master, arm_slave). The three summaries must carry one common start (and
// --start-at-ns's, when given: the launcher's run); summaries of different runs are refused.
// Exit codes (teleop/exit_codes.hpp): 0 merged and the counts add up, 1 bad command line (also
// summaries of different runs), 2 unreadable or malformed input, 3 merged but the counts do not add
// up (messages, or a node's steps short of its plan: a fault of the run).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "merge.hpp"
#include "teleop/exit_codes.hpp"
#include "teleop/sim/result_table.hpp"
#include "teleop/util/cli.hpp"

namespace {
nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  try {
    return nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"merge_summaries: merges master_node, slave_node and channel_shaper summaries"};
  std::string master, slave, shaper, delays, out, hosts;
  std::vector<std::string> codes;
  double launch_wall = -1.0;
  app.add_option("--master", master, "master_node summary.json")->required();
  app.add_option("--slave", slave, "slave_node summary.json")->required();
  app.add_option("--shaper", shaper, "channel_shaper summary.json")->required();
  app.add_option("--delays", delays, "channel_shaper delays.csv (checks what must have been delivered)");
  app.add_option("--out", out, "merged summary.json")->required();
  app.add_option("--exit-code", codes, "name=code of a process, repeatable");
  app.add_option("--launch-wall-s", launch_wall, "wall time of the whole launch (s)")
      ->check(teleop::cli::number_in(0.0, 1e9));
  app.add_option("--hosts", hosts, "run_hosts.sh's HOSTS.json (hosts, roles, measured clock offsets)");
  std::int64_t start_at_ns = 0;
  bool interrupted = false;
  app.add_option("--start-at-ns", start_at_ns,
                 "the run's common start (CLOCK_REALTIME ns): every summary must carry it (a launcher's check)")
      ->transform(teleop::cli::integer_in(1, std::numeric_limits<std::int64_t>::max()));
  app.add_flag("--interrupted", interrupted,
               "the launcher was interrupted: a node stopped by SIGINT/SIGTERM before its planned steps is no count failure");
  if (const int rc = teleop::cli::parse(app, "merge_summaries", argc, argv); rc >= 0) return rc;
  // name=code with a known process name, each once, and a decimal code in [0, 255] (an exit status).
  const std::set<std::string> known = {"master", "slave", "shaper", "arm_master", "arm_slave"};
  std::map<std::string, int> exit_codes;
  for (const std::string& c : codes) {
    const auto eq = c.find('=');
    const std::string code = eq == std::string::npos ? "" : c.substr(eq + 1);
    bool digits = !code.empty() && code.size() <= 3;
    for (char ch : code) digits = digits && ch >= '0' && ch <= '9';
    std::string problem;
    if (eq == std::string::npos || eq == 0 || !digits || std::stoi(code) > 255) {
      problem = "expected name=code with code in [0, 255] (got '" + c + "')";
    } else if (!known.count(c.substr(0, eq))) {
      problem = "unknown process '" + c.substr(0, eq) + "' (got '" + c +
                "'; the names are master, slave, shaper, arm_master, arm_slave)";
    } else if (exit_codes.count(c.substr(0, eq))) {
      problem = c.substr(0, eq) + " given twice (" + c.substr(0, eq) + "=" +
                std::to_string(exit_codes[c.substr(0, eq)]) + " and '" + c + "'): give each process once";
    }
    if (!problem.empty()) {
      teleop::cli::print_usage_error("merge_summaries", "--exit-code: " + problem);
      return teleop::kExitUsage;
    }
    exit_codes[c.substr(0, eq)] = std::stoi(code);
  }
  try {
    teleop::merge::MergeInputs in;
    in.master = read_json(master);
    in.slave = read_json(slave);
    in.shaper = read_json(shaper);
    std::optional<teleop::merge::ReleaseLog> log;
    if (!delays.empty()) {
      log = teleop::merge::read_release_log(delays);
      in.releases = &*log;
    }
    in.exit_codes = exit_codes;
    in.launch_wall_s = launch_wall;
    in.start_at_ns = start_at_ns;
    in.interrupted = interrupted;
    if (!hosts.empty()) in.hosts = read_json(hosts);
    const nlohmann::json merged = teleop::merge::merge_summaries(in);
    for (const auto& key : merged["missing"])
      std::fprintf(stderr, "merge_summaries: note: %s is missing from %s (%s)\n", key.get<std::string>().c_str(),
                   out.c_str(), key == "exit_codes" ? "give --exit-code name=code for each process"
                                                    : "give --launch-wall-s with the launch's wall time");
    std::ofstream f(out);
    f << merged.dump(2) << "\n";
    if (!f) throw std::runtime_error("cannot write " + out);
    std::cout << teleop::format_result_table(merged) << teleop::merge::format_runtime_lines(merged);
    return merged["counts_check"]["ok"].get<bool>() ? teleop::kExitOk : teleop::kExitFault;
  } catch (const teleop::merge::MismatchedInputs& e) {
    teleop::cli::print_usage_error("merge_summaries", e.what());
    return teleop::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "merge_summaries: %s\n", e.what());
    return teleop::kExitRuntime;
  }
}
