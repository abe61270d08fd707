// merge_summaries' library: the merged summary has every key of the simulator's summary, the
// message accounting catches each kind of mismatch, and delays.csv bounds what must have arrived.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "merge.hpp"
#include "scratch_dir.hpp"
#include "release_log.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/sim/closed_loop_sim.hpp"
#include "teleop/sim/result_table.hpp"

namespace teleop::merge {
namespace {

using nlohmann::json;

json shaper_dir(std::int64_t received, std::int64_t released, std::int64_t lost, std::int64_t in_flight) {
  return {{"received", received}, {"released", released},     {"lost", lost},
          {"overflow", 0},        {"in_flight_at_end", in_flight}, {"malformed", 0},
          {"process_errors", 0},  {"dropped", {{"foreign_writer", 0}, {"bad_time", 0}}},
          {"requested_delay_s", {{"mean", 0.25}, {"max", 0.49}}},
          {"release_error_us", {{"median", 40.0}, {"p99", 500.0}, {"max", 6000.0}}}};
}

json node_messages(std::int64_t sent, std::int64_t arrived) {
  return {{"sent", sent},        {"arrived", arrived},    {"dropped_stale", 0},
          {"dropped_duplicate", 0}, {"dropped_invalid", 0}};
}

// Node summaries cut from a short simulator run, so they carry the real report keys.
struct Inputs {
  json master, slave, shaper, sim;
};
Inputs make_inputs() {
  const ExperimentConfig cfg = load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml",
                                                      {"run.duration_s=2", "run.window_s=1"});
  ClosedLoopSim sim(cfg);
  sim.run(nullptr);
  Inputs in;
  in.sim = sim.summary();
  json run = {{"duration_s", 2.0}, {"rate_hz", 1000.0}, {"seed", 1}, {"window_s", 1.0}, {"diverged", false},
              {"t_end_s", 2.0},    {"steps", 2000},     {"wall_s", 2.001}};
  in.master = run;
  in.slave = run;
  for (const char* k : {"e_pm_rms", "e_pm_max_abs", "e_pm_settle_s", "q_d_range", "theta_m_final",
                        "theta_ext_rx_final", "tau_m_peak", "delay_bwd"})
    in.master[k] = in.sim[k];
  for (const char* k : {"e_ps_rms", "e_ps_max_abs", "e_ps_settle_s", "q_s_range", "theta_ext_final",
                        "theta_s_final", "tau_s_peak", "delay_fwd", "theta_ext_true"})
    in.slave[k] = in.sim[k];
  in.master["messages"] = node_messages(2000, 1990);
  in.slave["messages"] = node_messages(2000, 1980);
  in.master["start"] = {{"first_tick_realtime_ns", 1000000000100000LL}, {"reader_closed_t_s", 2.0105}};
  in.slave["start"] = {{"first_tick_realtime_ns", 1000000000000000LL}, {"reader_closed_t_s", 2.0105}};
  in.shaper = {{"fwd", shaper_dir(2000, 2000, 0, 0)}, {"bwd", shaper_dir(2000, 2000, 0, 0)}};
  return in;
}

TEST(MergeSummaries, HasEveryKeyOfTheSimulatorSummary) {
  const Inputs in = make_inputs();
  MergeInputs mi;
  mi.master = in.master;
  mi.slave = in.slave;
  mi.shaper = in.shaper;
  const json m = merge_summaries(mi);
  for (const auto& [key, value] : in.sim.items()) EXPECT_TRUE(m.contains(key)) << "missing " << key;
  for (const char* k : {"requested_mean_s", "requested_max_s", "effective_mean_s", "effective_max_s", "lost",
                        "dropped_stale"}) {
    EXPECT_TRUE(m["delay_fwd"].contains(k)) << k;
    EXPECT_TRUE(m["delay_bwd"].contains(k)) << k;
  }
  EXPECT_EQ(m["e_ps_rms"], in.sim["e_ps_rms"]);
  EXPECT_EQ(m["e_pm_rms"], in.sim["e_pm_rms"]);
  EXPECT_DOUBLE_EQ(m["delay_fwd"]["requested_mean_s"].get<double>(), 0.25);  // from the shaper
  EXPECT_NEAR(m["start_skew_us"].get<double>(), 100.0, 1e-6);
  EXPECT_NEAR(m["realtime_factor"].get<double>(), 2.0 / 2.001, 1e-12);
  EXPECT_TRUE(m["counts_check"]["ok"].get<bool>());
  const std::string table = teleop::format_result_table(m);
  EXPECT_NE(table.find("e_ps rms"), std::string::npos);
  EXPECT_NE(format_runtime_lines(m).find("messages fwd"), std::string::npos);
}

TEST(MergeSummaries, LossModelComesFromTheShaper) {
  Inputs in = make_inputs();
  for (const char* k : {"loss_model", "lost_in_outage", "bad_state_fraction"}) in.slave["delay_fwd"].erase(k);
  in.shaper["fwd"]["loss_model"] = "gilbert_elliott";
  in.shaper["fwd"]["lost_in_outage"] = 300;
  in.shaper["fwd"]["bad_state_fraction"] = 0.1875;
  in.shaper["bwd"]["loss_model"] = "bernoulli";
  in.shaper["bwd"]["lost_in_outage"] = 0;
  MergeInputs mi;
  mi.master = in.master;
  mi.slave = in.slave;
  mi.shaper = in.shaper;
  const json m = merge_summaries(mi);
  EXPECT_EQ(m["delay_fwd"]["loss_model"], "gilbert_elliott");
  EXPECT_EQ(m["delay_fwd"]["lost_in_outage"], 300);
  EXPECT_EQ(m["delay_fwd"]["bad_state_fraction"], 0.1875);
  EXPECT_EQ(m["delay_bwd"]["loss_model"], "bernoulli");
  EXPECT_FALSE(m["delay_bwd"].contains("bad_state_fraction"));
  const std::string table = teleop::format_result_table(m);
  EXPECT_NE(table.find("(gilbert_elliott, bad state 0.188)  in outage 300"), std::string::npos) << table;
}

// A merge by hand (no exit codes, no launch wall time) says what the merged summary lacks; run_hosts.sh's
// hosts report (clock offsets) is kept and printed.
TEST(MergeSummaries, OptionalInputsAreListedWhenMissingAndHostsArePrinted) {
  const Inputs in = make_inputs();
  MergeInputs mi;
  mi.master = in.master;
  mi.slave = in.slave;
  mi.shaper = in.shaper;
  const json bare = merge_summaries(mi);
  EXPECT_EQ(bare["missing"], json({"exit_codes", "launch_wall_s"}));
  EXPECT_FALSE(bare.contains("exit_codes"));
  EXPECT_FALSE(bare.contains("hosts"));
  mi.exit_codes = {{"master", 0}, {"slave", 0}, {"shaper", 4}};
  mi.launch_wall_s = 12.5;
  mi.hosts = {{"max_clock_offset_ms", 1.0},
              {"hosts", {{"lab-b", {{"roles", {"slave"}}, {"offset_ms", -0.25}, {"uncertainty_ms", 0.05},
                                    {"rtt_ms", 0.1}}}}}};
  const json full = merge_summaries(mi);
  EXPECT_EQ(full["missing"], json::array());
  EXPECT_FALSE(full["all_exited_ok"].get<bool>());
  EXPECT_EQ(full["hosts"]["hosts"]["lab-b"]["offset_ms"], -0.25);
  const std::string lines = format_runtime_lines(full);
  EXPECT_NE(lines.find("clock lab-b (slave)"), std::string::npos) << lines;
  EXPECT_NE(lines.find("-0.250 ms +- 0.050"), std::string::npos) << lines;
}

TEST(MergeSummaries, MissingKeysAreNamed) {
  Inputs in = make_inputs();
  in.slave.erase("e_ps_rms");
  MergeInputs mi;
  mi.master = in.master;
  mi.slave = in.slave;
  mi.shaper = in.shaper;
  try {
    merge_summaries(mi);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("e_ps_rms"), std::string::npos) << e.what();
  }
}

TEST(CheckCounts, EachKindOfMismatchFails) {
  const Inputs in = make_inputs();
  auto check = [&](json sender, json receiver, json shaper) {
    return check_counts("fwd", sender, receiver, shaper, nullptr)["ok"].get<bool>();
  };
  EXPECT_TRUE(check(in.master, in.slave, in.shaper));
  json sh = in.shaper;
  sh["fwd"]["received"] = 1999;  // one sample never reached the shaper
  sh["fwd"]["released"] = 1999;
  EXPECT_FALSE(check(in.master, in.slave, sh));
  sh = in.shaper;
  sh["fwd"]["released"] = 1990;  // the shaper's own balance is off by 10
  EXPECT_FALSE(check(in.master, in.slave, sh));
  sh["fwd"]["lost"] = 7;
  sh["fwd"]["in_flight_at_end"] = 3;  // ... until lost + in flight account for them
  EXPECT_TRUE(check(in.master, in.slave, sh));
  sh = in.shaper;
  sh["fwd"]["released"] = 1999;  // one sample received with a t_exp it could not key, dropped:
  EXPECT_FALSE(check(in.master, in.slave, sh));
  sh["fwd"]["dropped"]["bad_time"] = 1;  // counted in the balance (the audit's case: it was not)
  EXPECT_TRUE(check(in.master, in.slave, sh));
  sh["fwd"]["dropped"]["foreign_writer"] = 5;  // another writer's samples are never received
  EXPECT_TRUE(check(in.master, in.slave, sh));
  json slave = in.slave;
  slave["messages"]["arrived"] = 2001;  // more arrived than were released
  EXPECT_FALSE(check(in.master, slave, in.shaper));
}

TEST(CheckCounts, SamplesSentAfterTheShaperStoppedListeningMayBeMissing) {
  // An interrupt stops every process at once: the sender's last ticks may come after the
  // shaper's raw reader closed. Those (and only those, within the 0.1 s margin) may be missing.
  const Inputs in = make_inputs();
  json master = in.master;
  master["t_end_s"] = 2.0;
  master["rate_hz"] = 1000.0;
  json sh = in.shaper;
  sh["fwd"]["received"] = 1990;  // the last 10 samples (t_exp 1.990 .. 1.999 s) never reached it
  sh["fwd"]["released"] = 1990;
  sh["fwd"]["reader_closed_t_s"] = 1.995;  // closed 5 ms before the sender's end
  json c = check_counts("fwd", master, in.slave, sh, nullptr);
  EXPECT_TRUE(c["ok"].get<bool>());
  EXPECT_EQ(c["sent_after_shaper_closed_max"].get<std::int64_t>(), 105);  // (2.0 - (1.995 - 0.1)) * 1000
  sh["fwd"]["reader_closed_t_s"] = 3.0;  // closed after the end (the normal case): none may miss
  c = check_counts("fwd", master, in.slave, sh, nullptr);
  EXPECT_FALSE(c["ok"].get<bool>());
  EXPECT_EQ(c["sent_after_shaper_closed_max"].get<std::int64_t>(), 0);
  sh["fwd"]["reader_closed_t_s"] = 1.0;  // closed 1 s early: 1100 may miss, 10 did
  sh["fwd"]["received"] = 2001;          // but never more received than sent
  sh["fwd"]["released"] = 2001;
  EXPECT_FALSE(check_counts("fwd", master, in.slave, sh, nullptr)["ok"].get<bool>());
}

// delays.csv's release times are numbers as the inputs take them (decimal_number.hpp): std::stod
// read "1.5abc" as 1.5 and took 0x1p3, inf and nan; each is refused with the line, column and text.
TEST(CheckCounts, DelaysCsvReleaseTimesAreDecimalNumbers) {
  const teleop::test::ScratchDir dir("teleop_delays");
  const std::filesystem::path path = dir.file("delays.csv");
  for (const char* bad : {"1.5abc", "0x1p3", "inf", "nan", " 1.5"}) {
    SCOPED_TRACE(bad);
    {
      std::ofstream f(path);
      f << "direction,seq,send_stamp,arrival,due,release,requested_delay,t_exp\n";
      f << "fwd,0,0,0,0,0.25,0.1,0\n";
      f << "fwd,1,0,0,0," << bad << ",0.1,0\n";
    }
    try {
      read_release_log(path.string());
      FAIL() << "read as a release time";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path.string() + ":3: column 6 (release): expected a finite decimal number, got '" +
                                           bad + "'"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(CheckCounts, DelaysCsvBoundsWhatMustHaveArrived) {
  const Inputs in = make_inputs();
  const teleop::test::ScratchDir dir("teleop_delays");
  const std::filesystem::path path = dir.file("delays.csv");
  {
    std::ofstream f(path);
    f << "direction,seq,send_stamp,arrival,due,release,requested_delay,t_exp\n";
    for (int i = 0; i < 2000; ++i) f << "fwd," << i << ",0,0,0," << 0.001 * i << ",0.1,0\n";
    f << "fwd,2000,0,0,0,,0.1,0\n";  // lost: no release
  }
  const ReleaseLog log = read_release_log(path.string());
  EXPECT_EQ(log.fwd.size(), 2000u);
  EXPECT_EQ(log.released_by("fwd", 0.0995), 100u);
  // Receiver closed at 2.0105 s: everything released by 1.9105 s (1911 samples) must have arrived.
  json slave = in.slave;
  slave["messages"]["arrived"] = 1980;
  EXPECT_TRUE(check_counts("fwd", in.master, slave, in.shaper, &log)["ok"].get<bool>());
  slave["messages"]["arrived"] = 1900;
  const json c = check_counts("fwd", in.master, slave, in.shaper, &log);
  EXPECT_FALSE(c["ok"].get<bool>());
  EXPECT_EQ(c["released_before_close_minus_margin"].get<std::int64_t>(), 1911);
}

// A node that stopped short of its planned steps fails the counts verdict (a run cut short, e.g.
// by the watchdog, is no complete run), unless it diverged (reported as such) or the launcher was
// interrupted and the node stopped on that signal.
TEST(MergeSummaries, StepsShortOfThePlanFailTheCounts) {
  Inputs in = make_inputs();
  for (json* n : {&in.master, &in.slave}) {
    (*n)["steps_planned"] = 2000;
    (*n)["stopped_by"] = "completed";
  }
  MergeInputs mi;
  mi.master = in.master;
  mi.slave = in.slave;
  mi.shaper = in.shaper;
  json m = merge_summaries(mi);
  EXPECT_TRUE(m["counts_check"]["ok"].get<bool>());
  EXPECT_TRUE(m["counts_check"]["steps"]["slave"]["complete"].get<bool>());
  mi.slave["steps"] = 1635;  // stopped by SIGTERM at 1.635 s of a 2 s run
  mi.slave["stopped_by"] = "SIGTERM";
  m = merge_summaries(mi);
  EXPECT_FALSE(m["counts_check"]["ok"].get<bool>());
  EXPECT_FALSE(m["counts_check"]["steps"]["slave"]["ok"].get<bool>());
  EXPECT_TRUE(m["counts_check"]["steps"]["master"]["ok"].get<bool>());
  EXPECT_TRUE(m["counts_check"]["fwd"]["ok"].get<bool>());  // the messages do add up
  const std::string lines = format_runtime_lines(m);
  EXPECT_NE(lines.find("steps slave"), std::string::npos) << lines;
  EXPECT_NE(lines.find("1635 of 2000 planned (stopped_by SIGTERM): SHORT"), std::string::npos) << lines;
  mi.interrupted = true;  // Ctrl-C / SIGTERM to the launcher: stopping early was asked for
  m = merge_summaries(mi);
  EXPECT_TRUE(m["counts_check"]["ok"].get<bool>());
  EXPECT_NE(format_runtime_lines(m).find("short, accepted"), std::string::npos);
  mi.slave["stopped_by"] = "stopped";  // ... but only a stop on that signal
  EXPECT_FALSE(merge_summaries(mi)["counts_check"]["ok"].get<bool>());
  mi.interrupted = false;
  mi.slave["stopped_by"] = "diverged";
  EXPECT_TRUE(merge_summaries(mi)["counts_check"]["ok"].get<bool>());
}

// The three summaries must be of one run: the same common start, and the launcher's when given.
TEST(MergeSummaries, SummariesOfDifferentRunsAreRefused) {
  Inputs in = make_inputs();
  in.master["start"]["start_at_ns"] = 1000000000000000LL;
  in.slave["start"]["start_at_ns"] = 1000000000000000LL;
  in.shaper["start_ns"] = 1000000000000000LL;
  MergeInputs mi;
  mi.master = in.master;
  mi.slave = in.slave;
  mi.shaper = in.shaper;
  EXPECT_NO_THROW(merge_summaries(mi));
  mi.start_at_ns = 1000000000000000LL;
  EXPECT_NO_THROW(merge_summaries(mi));
  mi.start_at_ns = 2000000000000000LL;  // a previous run's summaries in this run's folder
  EXPECT_THROW(merge_summaries(mi), MismatchedInputs);
  mi.start_at_ns = 0;
  mi.slave["start"]["start_at_ns"] = 1000000000000001LL;
  try {
    merge_summaries(mi);
    FAIL() << "no error";
  } catch (const MismatchedInputs& e) {
    EXPECT_NE(std::string(e.what()).find("slave start.start_at_ns 1000000000000001"), std::string::npos) << e.what();
  }
  mi.slave = in.slave;
  mi.shaper.erase("start_ns");  // a summary without its start: compared where known, refused against the launcher's
  EXPECT_NO_THROW(merge_summaries(mi));
  mi.start_at_ns = 1000000000000000LL;
  EXPECT_THROW(merge_summaries(mi), MismatchedInputs);
}

}  // namespace
}  // namespace teleop::merge
