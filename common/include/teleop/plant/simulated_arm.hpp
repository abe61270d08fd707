#pragma once
// Simulated arm plant (2.15, 2.16): M qddot + C qdot + G = tau_actuator + tau_interaction_on_arm + Delta(t)
// (arm.model two_link), or per joint J qddot + B qdot = the same right-hand side (arm.model linear,
// §6.1 (6.8)); integrated with fixed-step RK4, the actuator torque held over the step.
#include <limits>
#include <memory>

#include "teleop/plant/arm_from_config.hpp"
#include "teleop/plant/arm_driver.hpp"
#include "teleop/plant/disturbance.hpp"
#include "teleop/plant/environment.hpp"
#include "teleop/plant/human_operator.hpp"

namespace teleop {

/// What the outside world does to the arm: the human on the master, the environment on the slave.
class Interaction {
 public:
  using JVec = JointVec;
  virtual ~Interaction() = default;
  /// Torque acting on the arm's joints (enters the plant with a + sign).
  virtual JVec on_arm(double t, const JVec& q, const JVec& qdot) const = 0;
  /// The same on a two-joint arm's fixed-size state (SimulatedArm's n = 2 RK4).
  virtual Vec<2> on_arm2(double t, const Vec<2>& q, const Vec<2>& qdot) const {
    const JVec tau = on_arm(t, JVec(q), JVec(qdot));
    return Vec<2>(tau(0), tau(1));
  }
  /// What a torque sensor reports (tau_hum, or tau_ext with the thesis's sign).
  virtual JVec measured(double t, const JVec& q, const JVec& qdot) const = 0;
  virtual JointMask in_contact(const JVec& q) const = 0;
};

/// Master: M qddot + C qdot + G = tau_hum - tau_m + Delta_m (2.15); the actuator applies -tau_m.
class HumanInteraction final : public Interaction {
 public:
  explicit HumanInteraction(const HumanInputConfig& cfg) : human_(cfg), tau_last_(JVec::Zero(human_.joints())) {}
  JVec on_arm(double t, const JVec&, const JVec&) const override { return at(t); }
  Vec<2> on_arm2(double t, const Vec<2>&, const Vec<2>&) const override {
    const JVec& tau = at(t);
    return Vec<2>(tau(0), tau(1));
  }
  JVec measured(double t, const JVec&, const JVec&) const override { return at(t); }
  JointMask in_contact(const JVec& q) const override { return JointMask::Constant(q.size(), true); }

  /// tau_hum at RK4's t + dt/2 and t + dt of one step (one pass over the joints); tb is kept as the
  /// last t (the next reading's and step's start).
  void at2(double ta, double tb, Vec<2>& tau_a, Vec<2>& tau_b) const {
    human_.torque_into2(ta, tb, tau_a, tau_b);
    tau_last_ << tau_b(0), tau_b(1);
    t_last_ = tb;
  }
  /// tau_hum(t), kept for the last t: the read at t, RK4's k1 at t, its k2 and k3 at t + dt/2 share it.
  /// Valid until the next call.
  const JVec& at(double t) const {
    if (!(t == t_last_)) {
      human_.torque_into(t, tau_last_);
      t_last_ = t;
    }
    return tau_last_;
  }

 private:
  HumanOperator human_;
  mutable double t_last_ = std::numeric_limits<double>::quiet_NaN();
  mutable JVec tau_last_;
};

/// Slave: M qddot + C qdot + G = tau_s - tau_ext + Delta_s (2.16).
class EnvironmentInteraction final : public Interaction {
 public:
  explicit EnvironmentInteraction(const EnvironmentConfig& cfg) : env_(cfg) {}
  JVec on_arm(double, const JVec& q, const JVec& qdot) const override { return -env_.torque(q, qdot); }
  Vec<2> on_arm2(double, const Vec<2>& q, const Vec<2>& qdot) const override { return -env_.torque(q, qdot); }
  JVec measured(double, const JVec& q, const JVec& qdot) const override { return env_.torque(q, qdot); }
  JointMask in_contact(const JVec& q) const override { return env_.in_contact(q); }
  const Environment& environment() const { return env_; }

 private:
  Environment env_;
};

class SimulatedArm final : public ArmDriver {
 public:
  using JVec = JointVec;
  SimulatedArm(const ArmConfig& arm, const DisturbanceConfig& dist, std::unique_ptr<Interaction> interaction,
               const JVec& q0, const JVec& qdot0, double t0 = 0.0);
  /// The same with a Delta(t) shared with another arm (the same function of t for both plants).
  SimulatedArm(const ArmConfig& arm, std::shared_ptr<const Disturbance> dist, std::unique_ptr<Interaction> interaction,
               const JVec& q0, const JVec& qdot0, double t0 = 0.0);

  /// Simulated master arm (human operator attached) or slave arm (environment attached).
  static std::unique_ptr<SimulatedArm> make_master(const ExperimentConfig& cfg);
  static std::unique_ptr<SimulatedArm> make_slave(const ExperimentConfig& cfg);
  /// The slave arm sharing the master's Delta(t) (2.15, 2.16: one disturbance config for both
  /// plants), evaluated once per time point for the two (the simulator's arms).
  static std::unique_ptr<SimulatedArm> make_slave(const ExperimentConfig& cfg, const SimulatedArm& master);

  ArmState read() override;
  void write(const JVec& tau_actuator) override { tau_ = tau_actuator; }
  /// Integrate from t to t + dt (RK4) with the last written torque.
  void advance(double dt);
  /// a.advance(dt) and b.advance(dt) (the simulator's master and slave, both at the same t): for two
  /// two-link arms one RK4 with a in the first lane of SSE2 registers and b in the second, each lane
  /// advance()'s operations in the same order, so the states are the same bit for bit.
  static void advance_pair(SimulatedArm& a, SimulatedArm& b, double dt);

  double t() const { return t_; }
  ArmModelKind kind() const { return kind_; }
  /// The arm model and its true theta.
  const ArmModel& model() const { return model_; }
  const ParamVec& theta() const { return theta_; }
  /// J and B of the linear plant (6.9).
  const JVec& inertia_linear() const { return J_; }
  const JVec& damping_linear() const { return B_; }

 private:
  const JVec& qddot(double t, const JVec& q, const JVec& qdot, const JVec& delta) const;
  void advance2(double dt);  // n = 2: Delta, tau_hum per RK4 point, the interaction without a virtual call
  /// t to t + dt, the step's end point kept as the next step's first Delta point (advance, advance_pair).
  void end_step(double dt) {
    t_delta_end_ = t_ + dt;
    t_ += dt;
  }
  /// One n = 2 step's right-hand-side inputs at RK4's three time points (0: t, 1: t + dt/2, 2: t + dt).
  struct StepInputs2 {
    double tp[3];
    Vec<2> tau;   // the actuator torque, held over the step
    Vec<2> d[3];  // Delta (4.4)
    Vec<2> u[3];  // with a human: tau + tau_hum + Delta, the whole torque (it does not depend on the state)
  };
  /// Delta and tau_hum at the three points, in advance2's order (the shared Delta's memo and the
  /// human's sine anchors see the same calls whichever integrator follows).
  void step_inputs2(double dt, StepInputs2& in) const;
  /// The right-hand side's torque at point p and the stage's state (2.15, 2.16).
  Vec<2> stage_u2(const StepInputs2& in, int p, const Vec<2>& q, const Vec<2>& qdot) const;
  /// RK4 on the fixed-size [q; qdot] of n = 2; u_at(point, q, qdot): the right-hand side's torque at RK4's
  /// time point (0: t, 1: t + dt/2, 2: t + dt).
  template <class U>
  void integrate2(double dt, const U& u_at);
  /// Delta at t: the last step's end point when t is that point, else evaluated.
  template <class V>
  void delta_start(V& d0) const;
  ArmModelKind kind_;
  ArmModel model_;
  mutable ArmData data_;  // workspace of the right-hand side
  ParamVec theta_;
  JVec J_, B_;
  std::shared_ptr<const Disturbance> disturbance_ptr_;  // Delta(t), possibly shared with the other arm
  const Disturbance& disturbance_;
  std::unique_ptr<Interaction> interaction_;
  // interaction_ as its final class when it is one of the two (found once): calls without a vtable.
  const HumanInteraction* human_ = nullptr;
  const EnvironmentInteraction* env_ = nullptr;
  JVec q_, qdot_, tau_;
  double t_;
  JVec delta_end_;  // Delta at the end of the last step (t_), the next step's first RK4 point
  double t_delta_end_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace teleop
