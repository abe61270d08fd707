// Momentum observer (digest C6): converges to a constant external torque with rate K_o, and to
// tau_ext - Delta when a disturbance acts, without acceleration measurement. On both
// instantiations (joint_count.hpp): the two-link arm's fixed-size one and the run-time-sized one.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "arm_fixture.hpp"
#include "teleop/control/momentum_observer.hpp"
#include "teleop/util/rk4.hpp"

using namespace teleop;
using J = Vec<2>;

namespace {
const test::ModelEval kObserverArm{ArmModel::two_link()};
using teleop::test::kTwoLinkTheta;

// Arm under a PD torque tau_applied while the world pushes with -tau_ext (2.16).
template <int N, class Ext>
double worst_error_after(double K_o, Ext tau_ext, double t_check, double T) {
  MomentumObserverT<N> obs(kObserverArm, kTwoLinkTheta, K_o);
  Vec<4> x;
  x << 0.2, -0.1, 0.0, 0.0;
  const double dt = 1e-3;
  double worst = 0.0;
  J tau = J::Zero();
  for (int k = 0; k <= static_cast<int>(T / dt); ++k) {
    const double t = k * dt;
    const J q = x.head<2>(), qdot = x.tail<2>();
    obs.update(dt, q, qdot, tau);  // tau acted over the last period
    if (t >= t_check) worst = std::max(worst, (J(obs.tau_ext()) - tau_ext(t)).norm());
    tau = kObserverArm.gravity(q, kTwoLinkTheta) - 5.0 * q - 1.0 * qdot + J(std::sin(2 * t), std::cos(3 * t));
    auto f = [&](double s, const Vec<4>& y) {
      Vec<4> d;
      d << y.tail<2>(), kObserverArm.forward_dynamics(y.head<2>(), y.tail<2>(), tau - tau_ext(s), kTwoLinkTheta);
      return d;
    };
    x = rk4_step(f, t, x, dt);
  }
  return worst;
}

template <class T>
class MomentumObserverN : public ::testing::Test {};
using Instantiations = ::testing::Types<std::integral_constant<int, kTwoLinkN>,
                                        std::integral_constant<int, kDynamicJoints>>;
}  // namespace
TYPED_TEST_SUITE(MomentumObserverN, Instantiations);

TYPED_TEST(MomentumObserverN, ConvergesToConstantExternalTorque) {
  constexpr int N = TypeParam::value;
  const auto ext = [](double) { return J(0.8, -0.3); };
  // After 10 time constants the first-order error has decayed; the residual is the O(dt) discretisation.
  EXPECT_LT(worst_error_after<N>(50.0, ext, 0.2, 3.0), 0.02);
}

TYPED_TEST(MomentumObserverN, TracksSlowlyVaryingTorqueWithFirstOrderLag) {
  constexpr int N = TypeParam::value;
  const auto ext = [](double t) { return J(std::sin(0.5 * t), 0.5 * std::cos(0.3 * t)); };
  // Lag error of a first-order filter at bandwidth 50 rad/s on a 0.5 rad/s signal: ~1 %.
  EXPECT_LT(worst_error_after<N>(50.0, ext, 0.2, 6.0), 0.03);
  // A lower gain tracks worse: the bandwidth is really K_o.
  EXPECT_GT(worst_error_after<N>(2.0, ext, 0.2, 6.0), 0.1);
}
