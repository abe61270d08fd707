// The arc sides' two instantiations (joint_count.hpp): the two-link arm's fixed-size MasterSideT<2> /
// SlaveSideT<2> compute what the run-time-sized MasterSide / SlaveSide compute, bit for bit, on a
// Case 1 configuration driven along a moving state, with the sensor and with the momentum observer.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "teleop/config/config_loader.hpp"
#include "teleop/system/arc_controller.hpp"
#include "teleop/system/master_side.hpp"
#include "teleop/system/slave_side.hpp"
#include "unit_shared.hpp"

namespace teleop {
namespace {

using teleop::test::case1_10s;

// A moving two-link arm reading at t (not a closed loop: the same inputs reach both instantiations).
ArmState reading(double t) {
  ArmState s(2);
  s.q << 0.3 * std::sin(1.3 * t), -0.2 + 0.1 * std::cos(0.7 * t);
  s.qdot << 0.39 * std::cos(1.3 * t), -0.07 * std::sin(0.7 * t);
  s.tau_interaction << std::sin(0.1 * M_PI * t), 0.5 * std::cos(2.0 * t);
  return s;
}

template <class A, class B>
void expect_same(const A& a, const B& b, const char* what, int k) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (int i = 0; i < a.size(); ++i) ASSERT_EQ(a(i), b(i)) << what << "[" << i << "] at step " << k;
}

TEST(SideInstantiations, MasterSideTwoLinkMatchesRunTimeSizedBitForBit) {
  const ExperimentConfig cfg = case1_10s();
  const double dt = 1.0 / cfg.run.rate_hz;
  MasterSideT<kTwoLinkN> fixed(cfg, dt);
  MasterSide dynamic(cfg, dt);
  EnvVec theta_ext(4.0, 90.0, -0.1);
  for (int k = 0; k < 3000; ++k) {
    const ArmState s = reading(k * dt);
    const EnvVec* rx = k < 500 ? nullptr : &theta_ext;  // theta_ext_hat(0) first, then a received one
    const auto a = fixed.step(s, rx);
    const auto b = dynamic.step(s, rx);
    expect_same(a.tau_actuator, b.tau_actuator, "tau_actuator", k);
    expect_same(a.q_d, b.q_d, "q_d", k);
    expect_same(a.qddot_d, b.qddot_d, "qddot_d", k);
    expect_same(a.tau_env_hat, b.tau_env_hat, "tau_env_hat", k);
    expect_same(fixed.theta_m_hat(), dynamic.theta_m_hat(), "theta_m_hat", k);
  }
}

TEST(SideInstantiations, SlaveSideTwoLinkMatchesRunTimeSizedBitForBit) {
  for (const char* source : {"sensor", "observer"}) {
    const ExperimentConfig cfg = case1_10s({std::string("estimator.source=") + source});
    const double dt = 1.0 / cfg.run.rate_hz;
    SlaveSideT<kTwoLinkN> fixed(cfg, dt);
    SlaveSide dynamic(cfg, dt);
    for (int k = 0; k < 3000; ++k) {
      const ArmState s = reading(k * dt);
      const JointVec q_m = reading(k * dt - 0.3).q;  // a delayed master position
      const auto a = fixed.step(s, k < 200 ? nullptr : &q_m);
      const auto b = dynamic.step(s, k < 200 ? nullptr : &q_m);
      expect_same(a.tau_s, b.tau_s, "tau_s", k);
      expect_same(a.tau_ext_meas, b.tau_ext_meas, "tau_ext_meas", k);
      expect_same(fixed.theta_s_hat(), dynamic.theta_s_hat(), "theta_s_hat", k);
      expect_same(fixed.theta_ext_hat(), dynamic.theta_ext_hat(), "theta_ext_hat", k);
      fixed.set_applied_torque(JointVec(a.tau_s));
      dynamic.set_applied_torque(b.tau_s);
    }
  }
}

TEST(SideInstantiations, FactoryPicksTheFixedSizeOneForTheTwoLinkArmOnly) {
  EXPECT_NE(dynamic_cast<ArcMasterT<kTwoLinkN>*>(make_arc_master(case1_10s(), 1e-3).get()), nullptr);
  EXPECT_NE(dynamic_cast<ArcSlaveT<kTwoLinkN>*>(make_arc_slave(case1_10s(), 1e-3).get()), nullptr);
  const ExperimentConfig panda =
      load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/panda_sine.yaml", {});
  EXPECT_NE(dynamic_cast<ArcMasterT<kDynamicJoints>*>(make_arc_master(panda, 1e-3).get()), nullptr);
  EXPECT_NE(dynamic_cast<ArcSlaveT<kDynamicJoints>*>(make_arc_slave(panda, 1e-3).get()), nullptr);
}

}  // namespace
}  // namespace teleop
