#include "teleop/plant/simulated_arm.hpp"

#include <stdexcept>
#include <string>

#include "teleop/model/two_link_terms.hpp"
#include "teleop/util/array_eigen.hpp"

#include "teleop/util/lanes.hpp"
#include "teleop/util/rk4.hpp"

namespace teleop {

SimulatedArm::SimulatedArm(const ArmConfig& arm, const DisturbanceConfig& dist,
                           std::unique_ptr<Interaction> interaction, const JVec& q0, const JVec& qdot0,
                           double t0)
    : SimulatedArm(arm, std::make_shared<const Disturbance>(dist), std::move(interaction), q0, qdot0, t0) {}

SimulatedArm::SimulatedArm(const ArmConfig& arm, std::shared_ptr<const Disturbance> dist,
                           std::unique_ptr<Interaction> interaction, const JVec& q0, const JVec& qdot0,
                           double t0)
    : kind_(arm.model),
      model_(arm_model(arm)),
      data_(model_),
      theta_(arm_theta(arm)),
      J_(to_joint_vec(arm.J)),
      B_(to_joint_vec(arm.damping)),
      disturbance_ptr_(std::move(dist)),
      disturbance_(*disturbance_ptr_),
      interaction_(std::move(interaction)),
      human_(dynamic_cast<const HumanInteraction*>(interaction_.get())),
      env_(dynamic_cast<const EnvironmentInteraction*>(interaction_.get())),
      q_(q0),
      qdot_(qdot0),
      tau_(JVec::Zero(model_.joints())),
      t_(t0),
      delta_end_(JVec::Zero(model_.joints())) {
  const int n = model_.joints();
  if (q0.size() != n || qdot0.size() != n)
    throw std::invalid_argument("SimulatedArm: q0 / qdot0 have " + std::to_string(q0.size()) + " / " +
                                std::to_string(qdot0.size()) + " entries, the arm model has " + std::to_string(n) +
                                " joints");
}

std::unique_ptr<SimulatedArm> SimulatedArm::make_master(const ExperimentConfig& cfg) {
  return std::make_unique<SimulatedArm>(cfg.arm, cfg.disturbance, std::make_unique<HumanInteraction>(cfg.human),
                                        to_joint_vec(cfg.master.q0), to_joint_vec(cfg.master.qdot0));
}

std::unique_ptr<SimulatedArm> SimulatedArm::make_slave(const ExperimentConfig& cfg, const SimulatedArm& master) {
  return std::make_unique<SimulatedArm>(cfg.arm, master.disturbance_ptr_,
                                        std::make_unique<EnvironmentInteraction>(cfg.environment),
                                        to_joint_vec(cfg.slave.q0), to_joint_vec(cfg.slave.qdot0));
}

std::unique_ptr<SimulatedArm> SimulatedArm::make_slave(const ExperimentConfig& cfg) {
  return std::make_unique<SimulatedArm>(cfg.arm, cfg.disturbance,
                                        std::make_unique<EnvironmentInteraction>(cfg.environment),
                                        to_joint_vec(cfg.slave.q0), to_joint_vec(cfg.slave.qdot0));
}

ArmState SimulatedArm::read() {
  ArmState s;
  s.t = t_;
  s.q = q_;
  s.qdot = qdot_;
  if (human_) {  // the final classes, into s: no virtual call, no temporary
    s.tau_interaction = human_->at(t_);  // tau_hum (2.15)
    s.in_contact.setConstant(q_.size(), true);
  } else if (env_) {
    s.tau_interaction.resize(q_.size());
    env_->environment().torque_into(q_, qdot_, s.tau_interaction);  // tau_ext (2.16, 4.2)
    env_->environment().in_contact_into(q_, s.in_contact);
  } else {
    s.tau_interaction = interaction_->measured(t_, q_, qdot_);
    s.in_contact = interaction_->in_contact(q_);
  }
  return s;
}

const SimulatedArm::JVec& SimulatedArm::qddot(double t, const JVec& q, const JVec& qdot, const JVec& delta) const {
  const JVec tau = tau_ + interaction_->on_arm(t, q, qdot) + delta;
  return forward_dynamics(model_, data_, q, qdot, tau, theta_);  // (2.15, 2.16) or (6.8)
}

template <class V>
void SimulatedArm::delta_start(V& d0) const {
  if (t_delta_end_ == t_) {
    for (int j = 0; j < d0.size(); ++j) d0(j) = delta_end_(j);
  } else {
    disturbance_.at_into(t_, d0);
  }
}

void SimulatedArm::advance(double dt) {
  using X = JointStateVec;  // x = [q; qdot]
  const Eigen::Index n = q_.size();
  if (n == 2) {  // the two-link arm: the same RK4 on a fixed-size [q; qdot] (no run-time-sized temporaries)
    advance2(dt);
  } else {
    // Delta(t) at the three RK4 time points, evaluated once each (k2 and k3 share t + dt/2).
    // The last step's end point is this step's start: Delta(t) is not evaluated twice.
    JVec d0(n);
    delta_start(d0);
    const JVec d_half = disturbance_.at(t_ + dt / 2), d1 = disturbance_.at(t_ + dt);
    X x(2 * n);
    x << q_, qdot_;
    const auto f = [&](double t, const X& s) {
      const JVec& delta = t == t_ ? d0 : (t == t_ + dt ? d1 : d_half);
      X d(2 * n);
      d << s.tail(n), qddot(t, s.head(n), s.tail(n), delta);
      return d;
    };
    x = rk4_step(f, t_, x, dt);
    q_ = x.head(n);
    qdot_ = x.tail(n);
    delta_end_ = d1;
  }
  end_step(dt);
}

void SimulatedArm::step_inputs2(double dt, StepInputs2& in) const {
  // Delta(t) at RK4's three time points t, t + dt/2, t + dt, evaluated once each (k2 and k3 share
  // t + dt/2); the last step's end point is this step's start.
  delta_start(in.d[0]);
  disturbance_.at_into(t_ + dt / 2, in.d[1]);
  disturbance_.at_into(t_ + dt, in.d[2]);
  in.tau << tau_(0), tau_(1);
  in.tp[0] = t_;
  in.tp[1] = t_ + dt / 2;
  in.tp[2] = t_ + dt;
  if (human_) {  // tau_hum depends on t only: the right-hand side's torque once per time point
    Vec<2> h[3];
    const JVec& h0 = human_->at(in.tp[0]);  // the last reading's (t)
    h[0] << h0(0), h0(1);
    human_->at2(in.tp[1], in.tp[2], h[1], h[2]);
    for (int p = 0; p < 3; ++p) in.u[p] = in.tau + h[p] + in.d[p];  // (2.15)
  }
}

inline Vec<2> SimulatedArm::stage_u2(const StepInputs2& in, int p, const Vec<2>& q, const Vec<2>& qdot) const {
  if (human_) return in.u[p];                                                     // (2.15)
  if (env_) return Vec<2>(in.tau + env_->on_arm2(in.tp[p], q, qdot) + in.d[p]);  // (2.16)
  return Vec<2>(in.tau + interaction_->on_arm2(in.tp[p], q, qdot) + in.d[p]);    // (2.15, 2.16)
}

void SimulatedArm::advance2(double dt) {
  StepInputs2 in;
  step_inputs2(dt, in);
  integrate2(dt, [&](int p, const Vec<2>& q, const Vec<2>& qdot) { return stage_u2(in, p, q, qdot); });
  delta_end_ << in.d[2](0), in.d[2](1);
}

void SimulatedArm::advance_pair(SimulatedArm& a, SimulatedArm& b, double dt) {
  if (&a == &b) throw std::invalid_argument("SimulatedArm::advance_pair: the two arms must be distinct");
  if (a.kind_ != ArmModelKind::kTwoLink || b.kind_ != ArmModelKind::kTwoLink || a.q_.size() != 2 || b.q_.size() != 2) {
    a.advance(dt);
    b.advance(dt);
    return;
  }
  // Each arm's inputs in advance2's order (a's Delta and tau_hum first, then b's), then one RK4 with
  // arm a in lane 0 and b in lane 1: integrate2's operations, lane by lane (lanes.hpp).
  StepInputs2 in_a, in_b;
  a.step_inputs2(dt, in_a);
  b.step_inputs2(dt, in_b);
  Lanes th[5];
  for (int i = 0; i < 5; ++i) th[i] = Lanes(a.theta_(i), b.theta_(i));  // the two-link theta (4.3)
  const Lanes g(a.model_.g(), b.model_.g());
  Lanes x[4] = {Lanes(a.q_(0), b.q_(0)), Lanes(a.q_(1), b.q_(1)), Lanes(a.qdot_(0), b.qdot_(0)),
                Lanes(a.qdot_(1), b.qdot_(1))};  // [q1, q2, qdot1, qdot2]
  const two_link::TrigAnchorLanes anchor = two_link::trig_anchor_lanes(x[0], x[1]);  // trig_anchor of each arm
  rk4_step_points(
      [&](int p, const Lanes(&s)[4], Lanes(&k)[4]) {
        // stage_u2 per arm; a human's torque needs no state, so its lanes are not taken apart for it
        const Vec<2> ua = a.human_ ? in_a.u[p]
                                   : a.stage_u2(in_a, p, Vec<2>(s[0].lane0(), s[1].lane0()),
                                                Vec<2>(s[2].lane0(), s[3].lane0()));  // (2.15, 2.16)
        const Vec<2> ub = b.human_ ? in_b.u[p]
                                   : b.stage_u2(in_b, p, Vec<2>(s[0].lane1(), s[1].lane1()),
                                                Vec<2>(s[2].lane1(), s[3].lane1()));
        const two_link::TrigLanes t = two_link::trig_near_lanes(anchor, s[0], s[1]);
        two_link::forward_terms(t.s1, t.c1, t.s2, t.c2, s[2], s[3], Lanes(ua(0), ub(0)), Lanes(ua(1), ub(1)), th, g,
                                /*with_gravity=*/true, k[2], k[3]);  // (2.15, 2.16)
        k[0] = s[2];
        k[1] = s[3];
      },
      x, dt);
  for (SimulatedArm* arm : {&a, &b}) {
    const bool lane0 = arm == &a;
    const auto lane = [lane0](const Lanes& l) { return lane0 ? l.lane0() : l.lane1(); };
    arm->q_ << lane(x[0]), lane(x[1]);
    arm->qdot_ << lane(x[2]), lane(x[3]);
    const StepInputs2& in = lane0 ? in_a : in_b;
    arm->delta_end_ << in.d[2](0), in.d[2](1);
    arm->end_step(dt);
  }
}

template <class U>
void SimulatedArm::integrate2(double dt, const U& u_at) {
  using V = Vec<2>;
  const bool two_link = kind_ == ArmModelKind::kTwoLink;
  // The stages evaluate at q + c dt k, close to the step's q: their sin and cos follow from the
  // step's by the angle sum (sincos_near.hpp), sincos_of only at the step's q (and as the fallback).
  const V q0(q_(0), q_(1));
  const two_link::TrigAnchor anchor = two_link ? two_link::trig_anchor(q0) : two_link::TrigAnchor{};
  Vec<5> th = Vec<5>::Zero();  // the two-link arm's theta (4.3), fixed size for the stages
  if (two_link) th = theta_.head<5>();
  const double g = model_.g();
  double x[4] = {q_(0), q_(1), qdot_(0), qdot_(1)};  // [q1, q2, qdot1, qdot2]
  rk4_step_points(
      [&](int p, const double(&s)[4], double(&k)[4]) {
        const V q(s[0], s[1]), qdot(s[2], s[3]);
        const V u = u_at(p, q, qdot);  // (2.15, 2.16)
        V a;
        if (two_link) {
          two_link::forward(two_link::trig_near(anchor, q), qdot, u, th, g, /*with_gravity=*/true, a);  // (2.15, 2.16)
        } else {
          const JVec& r = forward_dynamics(model_, data_, JVec(q), JVec(qdot), JVec(u), theta_);  // (6.8)
          a << r(0), r(1);
        }
        k[0] = s[2];
        k[1] = s[3];
        k[2] = a(0);
        k[3] = a(1);
      },
      x, dt);
  q_ << x[0], x[1];
  qdot_ << x[2], x[3];
}

}  // namespace teleop
