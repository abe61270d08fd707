#pragma once
// DdsArmDriver: the node's side of an external arm driver process (ArmDriver over DDS).
// The driver publishes ArmStateMsg on <prefix>/<side>/arm_state at the control rate; a
// listener validates each state and queues it (Inbox, no lock, no allocation); begin_tick(t)
// takes the states that had arrived by t and keeps the newest (by t_exp), read() returns it,
// and write(tau) queues ArmCommand{t_exp = t, tau} for <prefix>/<side>/arm_command, which a
// publisher thread writes at once (publisher.hpp: no DDS call in the control loop).
// Each state passes runtime::SampleGate first (one driver writer, seq, plausible values:
// plausibility.hpp); read() sets ArmState::periods_since_update, the periods since the newest
// state's own time, and counts the ticks at or past safety.driver_deadline_periods (the core
// stops safely there).
// The torque is the actuator torque (for the master the node sends -tau_m, 2.15).
// The IDL has no contact flag: on the slave the contact mask comes from the configured
// environment boundary (environment.contact), as the simulated environment computes it.
// Sized by the arm model's n joints (experiment_joints) at construction: a state of another
// n_joints is refused (wrong_count).
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "teleop/config/experiment_config.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/topic.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/delay/receiver.hpp"
#include "teleop/node/arm_messages.hpp"
#include "teleop/node/publisher.hpp"
#include "teleop/node/value_names.hpp"
#include "teleop/plant/arm_driver.hpp"
#include "teleop/plant/environment.hpp"
#include "teleop/runtime/experiment_clock.hpp"
#include "teleop/runtime/inbox.hpp"
#include "teleop/runtime/sample_gate.hpp"
#include "teleop/util/running_stats.hpp"
#include "teleop_msgs.h"

namespace teleop::node {

/// One arm state as the loop keeps it: q, qdot, tau_ext of n joints (fixed capacity, no heap).
struct JointStateValues {
  JointVec q, qdot, tau_ext;
};

class DdsArmDriver final : public ArmDriver {
 public:
  using JVec = JointVec;
  /// side: "master" or "slave". `clock` must outlive this object. drop_sink: the drop log's lines.
  DdsArmDriver(const dds::Participant& participant, const ExperimentConfig& cfg, const std::string& side,
               const runtime::ExperimentClock& clock, const runtime::SampleLimits& limits,
               runtime::DropLog::Sink drop_sink);
  ~DdsArmDriver() override;

  /// The driver is there: command reader and state writer matched, and a first state arrived.
  bool ready() const;
  /// Start of tick k at experiment time t: take the states that arrived by t.
  void begin_tick(std::uint64_t k, double t);
  /// Before the start, on the thread that runs the loop: take the states that arrived so far (the
  /// newest is kept, as begin_tick(0, 0) would). A driver that streams its state at the loop rate
  /// before the start would otherwise fill the inbox (4096 states: 4.1 s at 1 kHz), the newer states
  /// would be dropped, and tick 0 would find one seconds old: a stale_state safe stop at t = 0.
  void drain_arrived();
  ArmState read() override;
  void write(const JVec& tau_actuator) override;
  /// Writes the queued commands and stops the publisher thread (before stats_json()).
  void stop() { command_pub_.stop(); }
  /// SCHED_FIFO priority of the command publisher thread; false if not permitted.
  bool set_realtime(int priority) { return command_pub_.set_realtime(priority); }

  const std::string& state_topic() const { return state_topic_name_; }
  const std::string& command_topic() const { return command_topic_name_; }
  /// Counters: states received/invalid (by kind), ticks without this tick's state, state age,
  /// deadline ticks, commands.
  nlohmann::json stats_json() const;

 private:
  void count_deadline(std::uint64_t periods);
  void drain(double t);

  std::string state_topic_name_, command_topic_name_;
  bool slave_;
  Environment env_;
  ArmState initial_;
  const runtime::ExperimentClock& clock_;
  runtime::SampleLimits limits_;
  double dt_;
  dds::Topic<teleop_msgs_ArmStateMsg> state_topic_;
  dds::Topic<teleop_msgs_ArmCommand> command_topic_;
  dds::Writer<teleop_msgs_ArmCommand> command_writer_;
  Publisher<teleop_msgs_ArmCommand> command_pub_;
  const int n_;                   // joints: the states' n_joints
  std::vector<double> rx_values_;  // the listener's unpack buffer (arm_state_width(n_))
  const ValueNames names_;         // for gate_'s drop log
  runtime::Inbox inbox_;
  runtime::SampleGate gate_;
  LatestSampleReceiver<JointStateValues> latest_;
  std::uint64_t k_ = 0;
  double t_ = 0.0;
  std::uint64_t deadline_periods_;
  std::uint64_t ticks_ = 0, stale_ticks_ = 0, no_state_ticks_ = 0;
  std::uint64_t deadline_ticks_ = 0, deadline_events_ = 0, max_periods_since_update_ = 0;
  double first_deadline_t_ = std::numeric_limits<double>::quiet_NaN();
  bool past_deadline_ = false;
  RunningStats state_age_;
  std::optional<dds::Reader<teleop_msgs_ArmStateMsg>> state_reader_;  // last: its listener goes first
};

}  // namespace teleop::node
