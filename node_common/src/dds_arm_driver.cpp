#include "teleop/node/dds_arm_driver.hpp"

#include <algorithm>
#include <cmath>

#include "teleop/node/node_qos.hpp"
#include "teleop/util/array_eigen.hpp"
#include "teleop/node/plausibility.hpp"
#include "teleop/node/topics.hpp"
#include "teleop/report/side_report.hpp"

namespace teleop::node {

DdsArmDriver::DdsArmDriver(const dds::Participant& participant, const ExperimentConfig& cfg, const std::string& side,
                           const runtime::ExperimentClock& clock, const runtime::SampleLimits& limits,
                           runtime::DropLog::Sink drop_sink)
    : state_topic_name_(arm_topic_name(cfg.dds.topic_prefix, side, kArmState)),
      command_topic_name_(arm_topic_name(cfg.dds.topic_prefix, side, kArmCommand)),
      slave_(side == "slave"),
      env_(cfg.environment),
      clock_(clock),
      limits_(limits),  // allow_before_start is set below: the initial state is sent before the start
      dt_(1.0 / cfg.run.rate_hz),
      state_topic_(participant, state_topic_name_, teleop_msgs_ArmStateMsg_desc),
      command_topic_(participant, command_topic_name_, teleop_msgs_ArmCommand_desc),
      command_writer_(participant, command_topic_, arm_command_writer_qos()),
      command_pub_(command_writer_, 256),
      n_(arm_joint_count(cfg.arm)),
      rx_values_(static_cast<std::size_t>(arm_state_width(n_)), 0.0),
      names_(arm_state_names(n_)),
      inbox_(4096, static_cast<std::uint32_t>(arm_state_width(n_))),
      gate_(inbox_, arm_state_bounds(cfg, side), clock, state_topic_name_, names_.data(), std::move(drop_sink)),
      latest_(ReceiverPolicy::kNewestByStamp),
      deadline_periods_(cfg.safety.driver_deadline_periods) {
  limits_.allow_before_start = true;
  if (side != "master" && side != "slave")
    throw std::invalid_argument("DdsArmDriver: side must be 'master' or 'slave', got '" + side + "'");
  const ArmControllerConfig& c = slave_ ? static_cast<const ArmControllerConfig&>(cfg.slave) : cfg.master;
  initial_ = ArmState(n_);
  initial_.q = to_joint_vec(c.q0);
  initial_.qdot = to_joint_vec(c.qdot0);
  state_reader_.emplace(participant, state_topic_, arm_state_reader_qos(),
                        [this](const teleop_msgs_ArmStateMsg& m, const dds_sample_info_t& si) {
                          // Cyclone's receive thread: validate, stamp, queue. No lock, no allocation.
                          const std::int64_t now_rt = runtime::stamp_ns();
                          runtime::FaultDetail d;
                          const auto fault = unpack_arm_state(m, n_, now_rt, limits_, rx_values_.data(), d);
                          runtime::Arrival a;
                          a.t_exp = m.t_exp;
                          a.t_send = clock_.t_of_realtime(m.source_stamp_ns);
                          a.t_arrival = clock_.now();
                          a.seq = m.seq;
                          a.width = static_cast<std::uint32_t>(rx_values_.size());
                          a.values = rx_values_.data();
                          gate_.receive(fault, si.publication_handle, a, d);
                        },
                        // A driver writer lost (deleted, killed: its lease) leaves the writer lock,
                        // so a restarted driver, whose writer has a new handle, is accepted (its
                        // states are checked afresh: seq, jump bound from the last accepted state).
                        [this](const dds::WriterStatus& st) {
                          if (!st.alive) gate_.writer_lock().release_if(st.publication);
                        });
}

DdsArmDriver::~DdsArmDriver() {
  state_reader_.reset();
  command_pub_.stop();
}

bool DdsArmDriver::ready() const {
  return command_writer_.matched_count() > 0 && state_reader_->matched_count() > 0 &&
         (latest_.has_value() || inbox_.pending() > 0);
}

void DdsArmDriver::begin_tick(std::uint64_t k, double t) {
  k_ = k;
  t_ = t;
  // The driver's initial state (t_exp = 0) arrives before the start, so tick 0 finds it.
  drain(t);
}

void DdsArmDriver::drain_arrived() { drain(clock_.now()); }

void DdsArmDriver::drain(double t) {
  inbox_.drain_until(t, [this](const runtime::Arrival& a) {
    JointStateValues v{JointVec(n_), JointVec(n_), JointVec(n_)};
    for (int j = 0; j < n_; ++j) {  // q, qdot, tau_ext at j, n + j, 2n + j (arm_messages.cpp)
      v.q(j) = a.values[j];
      v.qdot(j) = a.values[n_ + j];
      v.tau_ext(j) = a.values[2 * n_ + j];
    }
    latest_.offer(a.t_exp, v);
  });
}

void DdsArmDriver::count_deadline(std::uint64_t periods) {
  max_periods_since_update_ = std::max(max_periods_since_update_, periods);
  const bool past = periods >= deadline_periods_;
  if (past) {
    ++deadline_ticks_;
    if (!past_deadline_) {
      ++deadline_events_;
      if (std::isnan(first_deadline_t_)) first_deadline_t_ = t_;
    }
  }
  past_deadline_ = past;
}

ArmState DdsArmDriver::read() {
  ++ticks_;
  if (!latest_.has_value()) {
    ++no_state_ticks_;
    ArmState s = initial_;
    s.t = t_;
    s.in_contact = slave_ ? env_.in_contact(s.q) : s.in_contact;
    s.periods_since_update = k_ + 1;  // no state since the start: the initial state is announced for t = 0
    count_deadline(s.periods_since_update);
    return s;
  }
  const JointStateValues& v = latest_.value();
  ArmState s(n_);
  s.t = latest_.stamp();
  s.q = v.q;
  s.qdot = v.qdot;
  s.tau_interaction = v.tau_ext;
  if (slave_) s.in_contact = env_.in_contact(s.q);
  const double age = t_ - s.t;
  state_age_.add(age);
  if (age > 0.5 * dt_) ++stale_ticks_;  // this tick's state had not arrived: an older one is used
  // The state of t_k is fresh for tick k; each period it is not renewed adds one.
  s.periods_since_update = periods_since_update_of(age, dt_);
  count_deadline(s.periods_since_update);
  return s;
}

void DdsArmDriver::write(const JVec& tau_actuator) {
  teleop_msgs_ArmCommand m;
  const std::int64_t stamp = runtime::stamp_ns();
  fill_arm_command(m, k_, stamp, t_, tau_actuator);
  command_pub_.publish(m);
}

nlohmann::json DdsArmDriver::stats_json() const {
  return {{"state_topic", state_topic_name_},
          {"command_topic", command_topic_name_},
          {"states_received", inbox_.received()},
          {"states_invalid", inbox_.invalid_total()},
          {"states_invalid_by_kind", runtime::invalid_by_kind(inbox_.invalid_counts())},
          {"writer_locks", gate_.writer_lock().locks()},
          {"writer_releases", gate_.writer_lock().releases()},
          {"seq_reanchors", gate_.seq_reanchors()},
          {"states_overflow", inbox_.overflow()},
          {"ticks", ticks_},
          {"ticks_with_older_state", stale_ticks_},
          {"ticks_without_state", no_state_ticks_},
          {"state_age_mean_s", json_number(state_age_.mean())},
          {"state_age_max_s", json_number(state_age_.max())},
          {"deadline_periods", deadline_periods_},
          {"ticks_past_deadline", deadline_ticks_},
          {"deadline_events", deadline_events_},
          {"first_deadline_t_s", json_number(first_deadline_t_)},
          {"max_periods_since_update", max_periods_since_update_},
          {"commands_sent", command_pub_.sent()},
          {"command_send_errors", command_pub_.send_errors()},
          {"command_publish_overflow", command_pub_.overflow()}};
}

}  // namespace teleop::node
