#include "driver_run.hpp"

#include <sched.h>
#include <semaphore.h>
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "teleop/config/config_loader.hpp"
#include "teleop/dds/error.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/topic.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/delay/receiver.hpp"
#include "teleop/node/arm_messages.hpp"
#include "teleop/node/node_options.hpp"
#include "teleop/node/node_qos.hpp"
#include "teleop/node/secure_participant.hpp"
#include "teleop/node/topics.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/report/side_report.hpp"
#include "teleop/runtime/cpu_usage.hpp"
#include "teleop/runtime/experiment_clock.hpp"
#include "teleop/runtime/period_stats.hpp"
#include "teleop/runtime/us_histogram.hpp"
#include "teleop/runtime/inbox.hpp"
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
  std::uint64_t none = 0;      ///< no command yet: zero torque
  std::uint64_t behind = 0;    ///< ticks started after their deadline (the driver itself was late)
  RunningStats command_age;    ///< t_k - t_exp of the applied command (s)
};

/// Sleeps until the listener posts `sem` or CLOCK_MONOTONIC reaches deadline_ns.
void wait_until(sem_t& sem, std::int64_t deadline_ns) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1000000000LL);
  sem_clockwait(&sem, CLOCK_MONOTONIC, &ts);  // EINTR / ETIMEDOUT: the caller re-checks
}

int run(const DriverOptions& opt, const ExperimentConfig& cfg) {
  namespace fs = std::filesystem;
  node::use_dds_config(opt.dds_config);
  runtime::install_stop_handlers();
  const runtime::ExperimentClock clock(opt.start_at_ns);
  if (clock.now() > 2.0)
    throw std::invalid_argument("--start-at-ns lies " + std::to_string(clock.now()) + " s in the past");
  runtime::SampleLimits limits;
  limits.start_realtime_ns = opt.start_at_ns;
  const double dt = 1.0 / cfg.run.rate_hz;
  const auto steps = static_cast<std::uint64_t>(std::llround(cfg.run.duration_s * cfg.run.rate_hz));
  auto arm = opt.side == "master" ? SimulatedArm::make_master(cfg) : SimulatedArm::make_slave(cfg);

  runtime::Inbox<kArmJoints> inbox(4096);
  sem_t arrived;
  if (sem_init(&arrived, 0, 0) != 0) throw std::runtime_error("sem_init failed");
  Counters c;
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
    dds::Reader<teleop_msgs_ArmCommand> command_reader(
        participant, command_topic, node::arm_command_reader_qos(),
        [&](const teleop_msgs_ArmCommand& m, const dds_sample_info_t&) {
          const std::int64_t now_rt = runtime::realtime_ns();
          runtime::Arrival<kArmJoints> a;
          const auto fault = node::unpack_arm_command(m, now_rt, limits, a.values);
          if (fault != runtime::SampleFault::kNone) {
            inbox.reject(fault);
            return;
          }
          a.t_exp = m.t_exp;
          a.t_send = clock.t_of_realtime(m.source_stamp_ns);
          a.t_arrival = clock.now();
          a.seq = m.seq;
          inbox.accept(a);
          sem_post(&arrived);
        });

    teleop_msgs_ArmStateMsg msg;
    std::int64_t stamp = runtime::realtime_ns();
    node::fill_arm_state(msg, 0, stamp, 0.0, arm->read());  // the initial state, t_exp = 0
    if (state_writer.write(msg, stamp) != DDS_RETCODE_OK) ++c.state_send_errors;
    std::fprintf(stderr, "%s: %s arm on %s / %s, %llu ticks at %g Hz, command deadline %.2f period, start in %.3f s\n",
                 kName, opt.side.c_str(), state_topic.name().c_str(), command_topic.name().c_str(),
                 static_cast<unsigned long long>(steps), cfg.run.rate_hz, opt.command_deadline, -clock.now());

    prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);
    if (opt.rt_priority > 0) {
      sched_param sp{};
      sp.sched_priority = opt.rt_priority;
      if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
        std::fprintf(stderr, "%s: SCHED_FIFO priority %d not granted; running with normal priority\n", kName,
                     opt.rt_priority);
    }
    LatestSampleReceiver<node::ArmCommandValues> latest(ReceiverPolicy::kNewestByStamp);
    auto offer = [&](const runtime::Arrival<kArmJoints>& a) { latest.offer(a.t_exp, a.values); };
    auto has_command_of = [&](double t) { return latest.has_value() && latest.stamp() >= t - 0.25 * dt; };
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
      Vec<kArmJoints> tau = Vec<kArmJoints>::Zero();
      if (latest.has_value()) {
        tau << latest.value()[0], latest.value()[1];
        const double age = t - latest.stamp();
        c.command_age.add(age);
        if (age > 0.25 * dt) ++c.older;
        else if (age < -0.25 * dt) ++c.newer;
        else ++c.on_time;
      } else {
        ++c.none;
      }
      arm->write(tau);
      arm->advance(dt);
      stamp = runtime::realtime_ns();
      node::fill_arm_state(msg, k + 1, stamp, static_cast<double>(k + 1) * dt, arm->read());
      if (state_writer.write(msg, stamp) == DDS_RETCODE_OK) ++c.states_sent;
      else ++c.state_send_errors;
      ++c.ticks;
    }
    cpu = runtime::cpu_use(cpu0, runtime::cpu_sample());
  }  // reader (listener) first, then writer, topics, participant
  sem_destroy(&arrived);

  std::fprintf(stderr, "%s: %s: %llu ticks (%s), commands on time %llu, older %llu, none %llu, invalid %llu\n", kName,
               opt.side.c_str(), static_cast<unsigned long long>(c.ticks), stopped_by.c_str(),
               static_cast<unsigned long long>(c.on_time), static_cast<unsigned long long>(c.older),
               static_cast<unsigned long long>(c.none), static_cast<unsigned long long>(inbox.invalid_total()));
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
          {"applied_on_time", c.on_time},
          {"applied_older", c.older},
          {"applied_newer", c.newer},
          {"none_yet", c.none},
          {"age_mean_s", json_number(c.command_age.mean())},
          {"age_max_s", json_number(c.command_age.max())}}},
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
  std::vector<std::string> sets = opt.sets;
  if (opt.duration_s > 0.0) sets.push_back("run.duration_s=" + std::to_string(opt.duration_s));
  ExperimentConfig cfg;
  try {
    cfg = load_experiment_config(opt.config_path, sets);
    check_security_identity(cfg, "arm_" + opt.side);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s: config error: %s\n", kName, e.what());
    return 1;
  }
  try {
    return run(opt, cfg);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", kName, e.what());
    return 1;
  } catch (const dds::DdsError& e) {
    std::fprintf(stderr, "%s: DDS error: %s\n", kName, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", kName, e.what());
    return 2;
  }
}

}  // namespace teleop::fake_arm
