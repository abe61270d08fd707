#pragma once
// The bilateral controller of one side, as the loop cores see it (issue 7). MasterLoopCore and
// SlaveLoopCore own everything around it for every controller.type: reading the arm, the safety
// supervisor and its checks, the received-sample checks, safe hold and fault hold, saturation,
// writing the arm, telemetry, the summary. A controller only computes the torque of a normal
// period from the measured state and the sample in use, and says what it sends.
//
// Implementations: ArcMaster/ArcSlave (§3.3-§3.5), WaveMaster/WaveSlave (§6.1),
// HashemzadehMaster/HashemzadehSlave (§6.2), TdpaMaster/TdpaSlave (time-domain passivity);
// made by make_master_controller / make_slave_controller (controller_factory.hpp).
#include <limits>

#include "teleop/config/arm_size.hpp"
#include "teleop/config/experiment_config.hpp"
#include "teleop/plant/arm_driver.hpp"
#include "teleop/plant/arm_from_config.hpp"
#include "teleop/report/telemetry.hpp"
#include "teleop/system/link_sample.hpp"
#include "teleop/system/peer_epoch.hpp"
#include "teleop/system/safety_supervisor.hpp"

namespace teleop {

/// n of an experiment: the arm model's joints (every per-joint vector of a side has n entries).
inline int experiment_joints(const ExperimentConfig& cfg) { return arm_joint_count(cfg.arm); }  // n (config/arm_size.hpp)

/// The supervisor's finite/bound check on what a controller computed in the period at t.
class TickChecks {
 public:
  TickChecks(SafetySupervisor& s, double t, double bound) : s_(s), t_(t), bound_(bound) {}
  /// True (and the fault latched) if v has a non-finite element or one above run.divergence_bound.
  /// `what` names the value in the thesis's terms (tau_m, theta_m_hat, u_m, ...).
  template <class V>
  bool bad(const char* what, const V& v) {
    return s_.check_finite_bound(t_, what, v, bound_);
  }
  /// True (and the fault latched) if the gain matrix G (the estimator's Gamma, 3.43) has a
  /// non-finite element or one above `bound` in magnitude (a divergence), or a diagonal element
  /// that is not > 0 (G is no longer positive definite: a limit fault).
  template <class M>
  bool bad_gain(const char* what, const M& G, double bound) {
    using Flat = Eigen::Matrix<double, M::SizeAtCompileTime, 1>;
    if (s_.check_finite_bound(t_, what, Eigen::Map<const Flat>(G.data(), G.size()), bound)) return true;
    using Diag = Eigen::Matrix<double, M::RowsAtCompileTime, 1>;
    const Diag lo = Diag::Constant(G.rows(), std::numeric_limits<double>::min());
    const Diag hi = Diag::Constant(G.rows(), bound);
    return s_.check_range(t_, what, G.diagonal(), lo, hi);
  }
  double t() const { return t_; }

 private:
  SafetySupervisor& s_;
  double t_, bound_;
};

class MasterController {
 public:
  using JVec = JointVec;
  MasterController() = default;
  MasterController(const MasterController&) = delete;
  MasterController& operator=(const MasterController&) = delete;
  virtual ~MasterController() = default;

  /// One normal period: the actuator torque on the master arm (before saturation) from the
  /// measured state and the backward sample in use (nullptr before the first arrives). Writes the
  /// scheme's own telemetry columns into rec: q_d, e_pm, theta_ext_rx, theta_m_hat, tau_fb (the
  /// environment torque the operator is made to feel); columns the scheme has no meaning for are
  /// left NaN. Everything it computed goes through checks.bad(...) before it returns; if one
  /// latches a fault it returns zero (the core then holds).
  virtual JVec step(const ArmState& arm, const BackwardSample* rx, TickChecks& checks, TelemetryRecord& rec) = 0;
  /// What the master sends this period (called every period after step, also in a fault hold),
  /// with out.q already set by the core to the last finite measured q_m.
  virtual void fill(const ArmState& arm, ForwardSample& out) const = 0;
  /// G_hat(q) for the hold torque, from the last estimate that passed the checks (zero if the
  /// scheme's plant has no gravity or it does not compensate it).
  virtual JVec gravity_hat(const JVec& q) const = 0;
  /// A restart into a running experiment (--join), before the first period's step: what stands
  /// for the arm's start position (arc: the target impedance, started at master.q0; hashemzadeh:
  /// the reference before the first q_s, slave.q0) starts at the measured position `arm`, at rest
  /// (arc also fades its environment torque in over safety.ramp_s: MasterSideT::start_from).
  /// Default: nothing of the scheme depends on where the arm starts.
  virtual void start_from(const ArmState& /*arm*/) {}
  /// After a fault: the columns of a frozen target (default: unchanged).
  virtual void record_frozen(const ArmState& /*arm*/, TelemetryRecord& /*rec*/) const {}
  /// The received stream's incarnation ends (system/peer_epoch.hpp): the slave's end marker arrived
  /// (a restarted slave follows), or this master joined a running experiment. Cumulative values
  /// the slave sends (tdpa's E_s^in) stop counting until peer_epoch_begins (control/energy_epoch.hpp).
  /// Default: the scheme sends nothing cumulative.
  virtual void peer_epoch_ended() {}
  /// The sample in use begins the new incarnation, before this period's step. kPeerRestarted: it
  /// comes from a new slave (arc: its estimator starts again from estimator.theta0, and the target
  /// blends from the estimate it used over safety.ramp_s: MasterSideT::blend_estimate).
  virtual void peer_epoch_begins(const BackwardSample& /*rx*/, EpochCause /*cause*/) {}
};

class SlaveController {
 public:
  using JVec = JointVec;
  SlaveController() = default;
  SlaveController(const SlaveController&) = delete;
  SlaveController& operator=(const SlaveController&) = delete;
  virtual ~SlaveController() = default;

  /// One normal period: the actuator torque on the slave arm (before saturation). rx is the
  /// forward sample in use with rx->q replaced by the reference the core uses (the received q_m,
  /// or the ramp towards it after a safe hold), nullptr before the first arrives. Writes
  /// tau_ext_hat, theta_ext_hat, theta_s_hat into rec (NaN where the scheme has none); e_ps and
  /// q_m_rx are written by the core. Checks as MasterController::step.
  virtual JVec step(const ArmState& arm, const ForwardSample* rx, TickChecks& checks, TelemetryRecord& rec) = 0;
  /// A period in safe hold at q_hold (issue 6 §2): adaptation and estimation frozen; the scheme's
  /// internal state is kept ready to resume from rest at q_hold. The core applies the hold torque.
  virtual void hold_step(const ArmState& arm, const JVec& q_hold, TelemetryRecord& rec) = 0;
  /// The torque that actually reached the arm this period (saturated, or the safe torque).
  virtual void set_applied_torque(const JVec& /*tau*/) {}
  /// What the slave sends this period (called every period, also in a hold).
  virtual void fill(const ArmState& arm, BackwardSample& out) const = 0;
  /// G_hat(q) for the hold torque, as MasterController::gravity_hat.
  virtual JVec gravity_hat(const JVec& q) const = 0;
  /// As MasterController::peer_epoch_ended: the master's end marker arrived, or this slave joined.
  virtual void peer_epoch_ended() {}
  /// As MasterController::peer_epoch_begins.
  virtual void peer_epoch_begins(const ForwardSample& /*rx*/, EpochCause /*cause*/) {}
};

}  // namespace teleop
