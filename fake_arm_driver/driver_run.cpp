#include "driver_run.hpp"

#include <sched.h>
#include <semaphore.h>
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "teleop/config/config_limits.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/dds/error.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/topic.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/delay/receiver.hpp"
#include "teleop/exit_codes.hpp"
#include "teleop/node/arm_messages.hpp"
#include "teleop/node/command_deadline.hpp"
#include "teleop/node/driver_safe_action.hpp"
#include "teleop/node/node_options.hpp"
#include "teleop/node/node_qos.hpp"
#include "teleop/node/plausibility.hpp"
#include "teleop/node/secure_participant.hpp"
#include "teleop/node/topics.hpp"
#include "teleop/node/value_names.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/report/side_report.hpp"
#include "teleop/runtime/cpu_usage.hpp"
#include "teleop/runtime/experiment_clock.hpp"
#include "teleop/runtime/period_stats.hpp"
#include "teleop/runtime/us_histogram.hpp"
#include "teleop/runtime/inbox.hpp"
#include "teleop/runtime/sample_gate.hpp"
#include "teleop/runtime/stop_signal.hpp"
#include "teleop/util/running_stats.hpp"

namespace teleop::fake_arm {

namespace {

constexpr const char* kName = "fake_arm_driver";

struct Counters {
  std::uint64_t ticks = 0, states_sent = 0, state_send_errors = 0;
  std::uint64_t on_time = 0;   ///< the command of this tick's time (t_exp = t_k) was applied
  std::uint64_t older = 0;     ///< the deadline passed first: an older command was applied
  std::uint64_t newer = 0;     ///< the driver was behind: a command of a later tick was applied
  std::uint64_t none = 0;      ///< no command yet: the safe action
  std::uint64_t deadline = 0;  ///< no fresh command for driver_deadline_periods: the safe action
  std::uint64_t refused = 0;   ///< the node's newest command was refused: the safe action
  std::uint64_t resumes = 0, writer_releases = 0;
  std::uint64_t behind = 0;    ///< ticks started after their deadline (the driver itself was late)
  RunningStats command_age;    ///< t_k - t_exp of the applied command (s)
};

/// The largest |tau_k - tau_k-1| per joint between node commands of consecutive ticks as applied:
/// what the arm saw of the node's rate bound (safety.<side>.limit_rate), measured on this side.
struct CommandSteps {
  explicit CommandSteps(int n) : max(JointVec::Zero(n)), last(JointVec::Zero(n)) {}
  void applied(double stamp, const JointVec& tau, double dt) {
    if (std::fabs(stamp - last_stamp - dt) < 0.25 * dt) {
      max = max.cwiseMax((tau - last).cwiseAbs());
      ++counted;
    }
    last = tau;
    last_stamp = stamp;
  }
  void safe_action() { last_stamp = std::numeric_limits<double>::quiet_NaN(); }
  JointVec max, last;
  double last_stamp = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t counted = 0;  ///< pairs of applied commands of consecutive node ticks
};

/// One entry into the safe action (the first kMaxEntries are kept for the summary).
struct SafeEntry {
  double t = 0.0, clock_t = 0.0, command_t = 0.0;  ///< tick time, experiment clock then, newest command's t_exp
  node::CommandDeadline::Reason reason = node::CommandDeadline::Reason::kNone;
};
constexpr std::size_t kMaxEntries = 16;

/// True if the publication `handle` is still matched by `reader` (a DDS call: not in a hot path).
bool still_matched(dds_entity_t reader, std::uint64_t handle) {
  dds_instance_handle_t hs[16];
  const dds_return_t n = dds_get_matched_publications(reader, hs, 16);
  if (n < 0 || n > 16) return true;  // unknown: keep the lock
  for (dds_return_t i = 0; i < n; ++i)
    if (hs[i] == handle) return true;
  return false;
}

/// Sleeps until the listener posts `sem` or CLOCK_MONOTONIC reaches deadline_ns.
void wait_until(sem_t& sem, std::int64_t deadline_ns) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1000000000LL);
  sem_clockwait(&sem, CLOCK_MONOTONIC, &ts);  // EINTR / ETIMEDOUT: the caller re-checks
}

nlohmann::json entries_json(const std::vector<SafeEntry>& entries) {
  nlohmann::json a = nlohmann::json::array();
  for (const SafeEntry& e : entries)
    a.push_back({{"t_s", e.t},
                 {"clock_t_s", e.clock_t},
                 {"newest_command_t_s", json_number(e.command_t)},
                 {"reason", node::CommandDeadline::to_string(e.reason)}});
  return a;
}

int run(const DriverOptions& opt, const ExperimentConfig& cfg) {
  namespace fs = std::filesystem;
  node::use_dds_config(opt.dds_config);
  runtime::install_stop_handlers();
  runtime::check_start_ahead(opt.start_at_ns);
  const runtime::ExperimentClock clock(opt.start_at_ns);
  if (clock.now() > 2.0)
    throw std::invalid_argument("--start-at-ns lies " + std::to_string(clock.now()) + " s in the past");
  runtime::SampleLimits limits;
  limits.start_realtime_ns = opt.start_at_ns;
  const double dt = 1.0 / cfg.run.rate_hz;
  const auto steps = static_cast<std::uint64_t>(std::llround(cfg.run.duration_s * cfg.run.rate_hz));
  auto arm = opt.side == "master" ? SimulatedArm::make_master(cfg) : SimulatedArm::make_slave(cfg);

  const int n = node::wire_joints(cfg);  // the plant is the config's arm model: commands of n torques
  runtime::Inbox inbox(4096, static_cast<std::uint32_t>(n));
  std::vector<double> rx_values(static_cast<std::size_t>(n), 0.0);  // the listener's unpack buffer
  const node::ValueNames command_names = node::arm_command_names(n);
  std::atomic<double> refused_t{std::numeric_limits<double>::quiet_NaN()};  // arrival of the newest refused command
  std::vector<SafeEntry> entries;
  entries.reserve(kMaxEntries);
  sem_t arrived;
  if (sem_init(&arrived, 0, 0) != 0) throw std::runtime_error("sem_init failed");
  Counters c;
  CommandSteps steps_seen(n);
  runtime::UsHistogram tick_offset, lateness;  // tick time after t_k; after the deadline when behind
  runtime::CpuUse cpu;
  std::string stopped_by = "completed";
  {
    const dds::Participant participant = node::open_participant(cfg, "arm_" + opt.side);
    const dds::Topic<teleop_msgs_ArmStateMsg> state_topic(
        participant, node::arm_topic_name(cfg.dds.topic_prefix, opt.side, node::kArmState), teleop_msgs_ArmStateMsg_desc);
    const dds::Topic<teleop_msgs_ArmCommand> command_topic(
        participant, node::arm_topic_name(cfg.dds.topic_prefix, opt.side, node::kArmCommand), teleop_msgs_ArmCommand_desc);
    dds::Writer<teleop_msgs_ArmStateMsg> state_writer(participant, state_topic, node::arm_state_writer_qos());
    // Commands: one node writer, seq order, |tau| <= safety.<side>.tau_max (plausibility.hpp).
    runtime::SampleGate gate(inbox, node::arm_command_bounds(cfg, opt.side), clock, command_topic.name(),
                             command_names.data(), [](const std::string& line) {
                                           std::fprintf(stderr, "%s: %s\n", kName, line.c_str());
                                         });
    dds::Reader<teleop_msgs_ArmCommand> command_reader(
        participant, command_topic, node::arm_command_reader_qos(),
        [&](const teleop_msgs_ArmCommand& m, const dds_sample_info_t& si) {
          const std::int64_t now_rt = runtime::stamp_ns();
          runtime::FaultDetail d;
          const auto fault = node::unpack_arm_command(m, n, now_rt, limits, rx_values.data(), d);
          runtime::Arrival a;
          a.t_exp = m.t_exp;
          a.t_send = clock.t_of_realtime(m.source_stamp_ns);
          a.t_arrival = clock.now();
          a.seq = m.seq;
          a.width = static_cast<std::uint32_t>(n);
          a.values = rx_values.data();
          const auto f = gate.receive(fault, si.publication_handle, a, d);
          // A refused command of the node (anything but another writer's) means the safe action.
          if (f != runtime::SampleFault::kNone && f != runtime::SampleFault::kForeignWriter)
            refused_t.store(a.t_arrival, std::memory_order_release);
          if (f != runtime::SampleFault::kForeignWriter) sem_post(&arrived);
        });

    teleop_msgs_ArmStateMsg msg;
    std::int64_t stamp = runtime::stamp_ns();
    node::fill_arm_state(msg, 0, stamp, 0.0, arm->read());  // the initial state, t_exp = 0
    if (state_writer.write(msg, stamp) != DDS_RETCODE_OK) ++c.state_send_errors;
    std::fprintf(stderr,
                 "%s: %s arm on %s / %s, %llu ticks at %g Hz, command deadline %.2f period, safe action %s after "
                 "%llu periods without a fresh command, start in %.3f s\n",
                 kName, opt.side.c_str(), state_topic.name().c_str(), command_topic.name().c_str(),
                 static_cast<unsigned long long>(steps), cfg.run.rate_hz, opt.command_deadline,
                 node::to_string(cfg.safety.driver_safe_action),
                 static_cast<unsigned long long>(cfg.safety.driver_deadline_periods), -clock.now());

    prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);
    if (opt.rt_priority > 0) {
      sched_param sp{};
      sp.sched_priority = opt.rt_priority;
      if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
        std::fprintf(stderr, "%s: SCHED_FIFO priority %d not granted; running with normal priority\n", kName,
                     opt.rt_priority);
    }
    LatestSampleReceiver<JointVec> latest(ReceiverPolicy::kNewestByStamp);
    auto offer = [&](const runtime::Arrival& a) { latest.offer(a.t_exp, Eigen::Map<const JointVec>(a.values, n)); };
    auto has_command_of = [&](double t) {
      return (latest.has_value() && latest.stamp() >= t - 0.25 * dt) ||
             refused_t.load(std::memory_order_acquire) >= t - 0.25 * dt;  // refused: no point waiting
    };
    node::CommandDeadline watch(cfg.safety.driver_deadline_periods, dt);
    const double kNaN = std::numeric_limits<double>::quiet_NaN();
    runtime::CpuSample cpu0 = runtime::cpu_sample();
    for (std::uint64_t k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) * dt;
      const std::int64_t t_k_ns = clock.monotonic_of(t);
      const std::int64_t deadline = clock.monotonic_of(t + opt.command_deadline * dt);
      if (k == 0) {  // sleep to the start in slices, watching for a stop signal
        while (!runtime::stop_requested() && runtime::monotonic_ns() < t_k_ns)
          wait_until(arrived, std::min(t_k_ns, runtime::monotonic_ns() + 50'000'000));
        cpu0 = runtime::cpu_sample();
      }
      const std::int64_t entered = runtime::monotonic_ns();
      if (entered > deadline) {
        ++c.behind;
        lateness.add_ns(entered - deadline);
      }
      for (;;) {  // the command of t_k, or the deadline
        inbox.drain_until(1e300, offer);
        if (runtime::stop_requested() || has_command_of(t) || runtime::monotonic_ns() >= deadline) break;
        wait_until(arrived, deadline);
      }
      if (runtime::stop_requested()) {
        stopped_by = runtime::stop_signal_name();
        break;
      }
      tick_offset.add_ns(runtime::monotonic_ns() - t_k_ns);
      JointVec tau = JointVec::Zero(n);
      const double command_t = latest.has_value() ? latest.stamp() : kNaN;
      using Reason = node::CommandDeadline::Reason;
      const Reason why = watch.decide(t, command_t, refused_t.load(std::memory_order_acquire));
      if (why == Reason::kNone) {
        tau = latest.value();
        steps_seen.applied(latest.stamp(), tau, dt);
        const double age = t - latest.stamp();
        c.command_age.add(age);
        if (age > 0.25 * dt) ++c.older;
        else if (age < -0.25 * dt) ++c.newer;
        else ++c.on_time;
      } else {
        tau = node::driver_safe_torque(cfg.safety, opt.side == "master" ? cfg.safety.master : cfg.safety.slave,
                                        arm->read().qdot);
        steps_seen.safe_action();
        if (why == Reason::kNoCommandYet) ++c.none;
        else if (why == Reason::kDeadline) ++c.deadline;
        else ++c.refused;
      }
      if (watch.entered()) {
        const SafeEntry e{t, clock.now(), command_t, why};
        if (entries.size() < kMaxEntries) entries.push_back(e);
        std::fprintf(stderr, "%s: %s: safe action %s at t=%.3f s (clock %.4f s): %s (newest valid command t_exp=%.3f s)\n",
                     kName, opt.side.c_str(), node::to_string(cfg.safety.driver_safe_action), t, e.clock_t,
                     why == Reason::kDeadline ? "no fresh command for the deadline periods" : "command refused",
                     command_t);
      }
      if (watch.resumed()) {
        ++c.resumes;
        std::fprintf(stderr, "%s: %s: commands resumed at t=%.3f s (command t_exp=%.3f s)\n", kName,
                     opt.side.c_str(), t, command_t);
      }
      // The node is gone (its writer unmatched): let the next node's writer lock the stream, whether
      // its last command timed out or was refused (the refusal holds until then: the safe action).
      if (why != Reason::kNone && gate.writer_lock().locked() != runtime::WriterLock::kNone &&
          !still_matched(command_reader.handle(), gate.writer_lock().locked()) && gate.writer_lock().release()) {
        ++c.writer_releases;
        std::fprintf(stderr, "%s: %s: the node's command writer is gone at t=%.3f s: the next writer may lock\n",
                     kName, opt.side.c_str(), t);
      }
      arm->write(tau);
      arm->advance(dt);
      stamp = runtime::stamp_ns();
      node::fill_arm_state(msg, k + 1, stamp, static_cast<double>(k + 1) * dt, arm->read());
      if (state_writer.write(msg, stamp) == DDS_RETCODE_OK) ++c.states_sent;
      else ++c.state_send_errors;
      ++c.ticks;
    }
    cpu = runtime::cpu_use(cpu0, runtime::cpu_sample());
  }  // reader (listener) first, then writer, topics, participant
  sem_destroy(&arrived);

  std::fprintf(stderr,
               "%s: %s: %llu ticks (%s), commands on time %llu, older %llu, none %llu, invalid %llu; safe action "
               "ticks: deadline %llu, refused %llu\n",
               kName, opt.side.c_str(), static_cast<unsigned long long>(c.ticks), stopped_by.c_str(),
               static_cast<unsigned long long>(c.on_time), static_cast<unsigned long long>(c.older),
               static_cast<unsigned long long>(c.none), static_cast<unsigned long long>(inbox.invalid_total()),
               static_cast<unsigned long long>(c.deadline), static_cast<unsigned long long>(c.refused));
  if (!opt.out_dir.empty()) {
    fs::create_directories(opt.out_dir);
    const nlohmann::json j = {
        {"side", opt.side},
        {"stopped_by", stopped_by},
        {"ticks", c.ticks},
        {"steps_planned", steps},
        {"command_deadline", opt.command_deadline},
        {"states_sent", c.states_sent},
        {"state_send_errors", c.state_send_errors},
        {"commands",
         {{"received", inbox.received()},
          {"invalid", inbox.invalid_total()},
          {"invalid_by_kind", runtime::invalid_by_kind(inbox.invalid_counts())},
          {"writer_releases", c.writer_releases},
          {"applied_on_time", c.on_time},
          {"applied_older", c.older},
          {"applied_newer", c.newer},
          {"none_yet", c.none},
          {"age_mean_s", json_number(c.command_age.mean())},
          {"age_max_s", json_number(c.command_age.max())},
          {"consecutive_steps", steps_seen.counted},
          {"step_max", std::vector<double>(steps_seen.max.data(), steps_seen.max.data() + n)}}},
        {"safe_action",
         {{"action", node::to_string(cfg.safety.driver_safe_action)},
          {"deadline_periods", cfg.safety.driver_deadline_periods},
          {"ticks_no_command_yet", c.none},
          {"ticks_deadline", c.deadline},
          {"ticks_refused", c.refused},
          {"resumes", c.resumes},
          {"entries", entries_json(entries)}}},
        {"timing",
         {{"tick_after_t_k_us", runtime::PeriodStats::summary_json(tick_offset)},
          {"ticks_behind", c.behind},
          {"behind_us", runtime::PeriodStats::summary_json(lateness)},
          {"cpu_percent", cpu.process_percent},
          {"cpu", cpu.to_json()}}}};
    std::ofstream(fs::path(opt.out_dir) / "summary.json") << j.dump(2) << "\n";
  }
  return 0;
}

}  // namespace

int run_driver(const DriverOptions& opt) {
  ExperimentConfig cfg;
  try {
    cfg = load_experiment_config(opt.config_path, overrides_with_duration(opt.sets, opt.duration_s),
                                 [](const ExperimentConfig& c) {
                                   check_rate_at_most(c, config_limits::kMaxNodeRateHz, "the driver's loop");
                                 });
    check_security_identity(cfg, "arm_" + opt.side);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s: config error: %s\n", kName, e.what());
    return kExitUsage;
  }
  try {
    return run(opt, cfg);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", kName, e.what());
    return kExitUsage;
  } catch (const dds::DdsError& e) {
    std::fprintf(stderr, "%s: DDS error: %s\n", kName, e.what());
    return kExitPeer;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", kName, e.what());
    return kExitRuntime;
  }
}

}  // namespace teleop::fake_arm
