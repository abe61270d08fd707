#include "driver_run.hpp"

#include <sys/prctl.h>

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
#include "teleop/node/topics.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/report/side_report.hpp"
#include "teleop/runtime/cpu_usage.hpp"
#include "teleop/runtime/experiment_clock.hpp"
#include "teleop/runtime/fixed_rate_loop.hpp"
#include "teleop/runtime/inbox.hpp"
#include "teleop/runtime/stop_signal.hpp"
#include "teleop/util/running_stats.hpp"

namespace teleop::fake_arm {

namespace {

constexpr const char* kName = "fake_arm_driver";

struct Counters {
  std::uint64_t ticks = 0, states_sent = 0, state_send_errors = 0;
  std::uint64_t on_time = 0;   ///< the command of this tick's time (t_exp = t_k) was applied
  std::uint64_t older = 0;     ///< an older command was applied (this tick's had not arrived)
  std::uint64_t none = 0;      ///< no command yet: zero torque
  RunningStats command_age;    ///< t_k - t_exp of the applied command (s)
};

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
  Counters c;
  nlohmann::json timing;
  std::string stopped_by = "completed";
  {
    dds::Participant participant(cfg.dds.domain);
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
        });

    teleop_msgs_ArmStateMsg msg;
    std::int64_t stamp = runtime::realtime_ns();
    node::fill_arm_state(msg, 0, stamp, 0.0, arm->read());  // the initial state, t_exp = 0
    if (state_writer.write(msg, stamp) != DDS_RETCODE_OK) ++c.state_send_errors;
    std::fprintf(stderr, "%s: %s arm on %s / %s, %llu ticks at %g Hz, phase %.2f period, start in %.3f s\n", kName,
                 opt.side.c_str(), state_topic.name().c_str(), command_topic.name().c_str(),
                 static_cast<unsigned long long>(steps), cfg.run.rate_hz, opt.phase, -clock.now());

    prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);
    const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 * dt));
    runtime::FixedRateLoop loop(clock.start_monotonic_ns() + static_cast<std::int64_t>(std::llround(opt.phase * period_ns)),
                                cfg.run.rate_hz, runtime::MissedTickPolicy::kRunBackToBack, &runtime::stop_flag());
    LatestSampleReceiver<node::ArmCommandValues> latest(ReceiverPolicy::kNewestByStamp);
    auto offer = [&](const runtime::Arrival<kArmJoints>& a) { latest.offer(a.t_exp, a.values); };
    const runtime::CpuSample cpu0 = runtime::cpu_sample();
    runtime::LoopTick tk;
    while (c.ticks < steps && loop.wait_next(tk)) {
      const double t = static_cast<double>(tk.k) * dt;
      inbox.drain_until(t + opt.phase * dt, offer);
      Vec<kArmJoints> tau = Vec<kArmJoints>::Zero();
      if (latest.has_value()) {
        tau << latest.value()[0], latest.value()[1];
        const double age = t - latest.stamp();
        c.command_age.add(age);
        if (std::fabs(age) < 0.25 * dt) ++c.on_time;
        else ++c.older;
      } else {
        ++c.none;
      }
      arm->write(tau);
      arm->advance(dt);
      stamp = runtime::realtime_ns();
      node::fill_arm_state(msg, tk.k + 1, stamp, static_cast<double>(tk.k + 1) * dt, arm->read());
      if (state_writer.write(msg, stamp) == DDS_RETCODE_OK) ++c.states_sent;
      else ++c.state_send_errors;
      ++c.ticks;
      loop.end_tick();
    }
    if (c.ticks < steps && runtime::stop_requested()) stopped_by = runtime::stop_signal_name();
    timing = loop.timing_json();
    const runtime::CpuUse cpu = runtime::cpu_use(cpu0, runtime::cpu_sample());
    timing["cpu_percent"] = cpu.process_percent;
    timing["loop_thread_cpu_percent"] = cpu.thread_percent;
  }  // reader (listener) first, then writer, topics, participant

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
        {"phase", opt.phase},
        {"states_sent", c.states_sent},
        {"state_send_errors", c.state_send_errors},
        {"commands",
         {{"received", inbox.received()},
          {"invalid", inbox.invalid_total()},
          {"applied_on_time", c.on_time},
          {"applied_older", c.older},
          {"none_yet", c.none},
          {"age_mean_s", json_number(c.command_age.mean())},
          {"age_max_s", json_number(c.command_age.max())}}},
        {"timing", timing}};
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
