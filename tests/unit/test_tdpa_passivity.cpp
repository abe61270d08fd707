// The TDPA's building blocks against properties: a port's E^in - E^out is the sum of its work and
// both only grow; the series and the parallel passivity controllers never let a period's output
// (predicted, resp. exact) exceed what the observer has left, dissipate exactly the excess, never
// reverse the effort or the velocity, and the series one reports when alpha_max stops it; an
// energy epoch counts only the energy of its own incarnation of the two-port, and a loop core's
// epoch begins only at a sample that cannot have been the predecessor's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "teleop/control/energy_epoch.hpp"
#include "teleop/control/passivity_controller.hpp"
#include "teleop/control/port_energy.hpp"
#include "teleop/system/peer_epoch.hpp"

namespace teleop {
namespace {

using V2 = Vec<2>;

TEST(TdpaPortEnergy, InMinusOutIsTheWorkAndBothOnlyGrow) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  PortEnergy port(2);
  V2 work = V2::Zero();
  for (int k = 0; k < 10000; ++k) {
    const V2 e(u(rng), u(rng)), dq(u(rng) * 1e-3, u(rng) * 1e-3);
    const V2 in0 = port.in(), out0 = port.out();
    port.add_work(e, dq);
    work += V2(e(0) * dq(0), e(1) * dq(1));
    for (int j = 0; j < 2; ++j) {
      ASSERT_GE(port.in()(j), in0(j));
      ASSERT_GE(port.out()(j), out0(j));
      // Only one of the two moves in a period: the work of one joint has one sign.
      ASSERT_TRUE(port.in()(j) == in0(j) || port.out()(j) == out0(j));
    }
  }
  EXPECT_NEAR((port.in() - port.out() - work).cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

TEST(TdpaPortEnergy, NonFiniteWorkIsRejected) {
  PortEnergy port(2);
  EXPECT_THROW(port.add_work(V2(std::nan(""), 0.0), V2(1e-3, 0.0)), std::logic_error);
}

PassivityControllerParams params(double alpha_max, bool enabled = true, double dt = 1e-3) {
  PassivityControllerParams p;
  p.alpha_max = V2::Constant(alpha_max);
  p.enabled = enabled;
  p.dt = dt;
  return p;
}

TEST(TdpaPassivityController, OutputNeverExceedsTheObservedEnergyAndEffortKeepsItsSign) {
  const double dt = 1e-3;
  const PassivityController pc(params(1e12, true, dt));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ue(-50.0, 50.0), uv(-0.5, 0.5), uw(-1e-2, 2e-2);
  int acted = 0;
  for (int k = 0; k < 20000; ++k) {
    const V2 e(ue(rng), ue(rng)), v(uv(rng), uv(rng)), W(uw(rng), uw(rng));
    const auto r = pc.apply(e, v, W);
    ASSERT_EQ(r.saturated, 0);
    for (int j = 0; j < 2; ++j) {
      const double out_before = -e(j) * v(j) * dt, out_after = -r.effort(j) * v(j) * dt;
      const double budget = std::max(W(j), 0.0);
      ASSERT_GE(r.alpha(j), 0.0);
      ASSERT_LE(out_after, budget + 1e-15) << "k " << k << " j " << j;
      if (out_before > budget) {  // acted: exactly the excess is dissipated, the output is the budget
        ++acted;
        ASSERT_NEAR(r.alpha(j) * v(j) * v(j) * dt, out_before - budget, 1e-14);
        ASSERT_NEAR(out_after, budget, 1e-14);
        ASSERT_GE(r.effort(j) * e(j), 0.0);                    // never reversed
        ASSERT_LE(std::fabs(r.effort(j)), std::fabs(e(j)) + 1e-12);  // only reduced
      } else {
        ASSERT_EQ(r.alpha(j), 0.0);
        ASSERT_EQ(r.effort(j), e(j));
      }
    }
  }
  EXPECT_GT(acted, 1000);  // the draw exercises the controller
}

TEST(TdpaPassivityController, DisabledOnlyObserves) {
  const PassivityController pc(params(1e12, false));
  const auto r = pc.apply(V2(10.0, -10.0), V2(-1.0, 1.0), V2(-5.0, -5.0));
  EXPECT_EQ(r.effort, V2(10.0, -10.0));
  EXPECT_EQ(r.alpha, V2::Zero());
}

TEST(TdpaPassivityController, AlphaMaxBoundsTheDampingAndIsReported) {
  const double dt = 1e-3;
  const PassivityController pc(params(100.0, true, dt));
  // Output 10 N m * 0.01 rad/s * 1 ms = 1e-4 J per period with nothing observed: alpha = 1e5 needed.
  const auto r = pc.apply(V2(-10.0, 0.0), V2(0.01, 0.0), V2::Zero());
  EXPECT_EQ(r.saturated, 1);
  EXPECT_EQ(r.alpha(0), 100.0);
  EXPECT_GT(-r.effort(0) * 0.01 * dt, 0.0);  // the excess the bound left undissipated
  EXPECT_EQ(r.alpha(1), 0.0);
}

TEST(TdpaPassivityController, RejectsBadParameters) {
  EXPECT_THROW(PassivityController(params(1.0, true, 0.0)), std::invalid_argument);
  EXPECT_THROW(PassivityController(params(-1.0)), std::invalid_argument);
  EXPECT_THROW(PassivityController(params(std::nan(""))), std::invalid_argument);
}

TEST(TdpaParallelPassivityController, OutputIsExactlyTheBudgetWhenItActsAndTheVelocityKeepsItsSign) {
  const double dt = 1e-3;
  const ParallelPassivityController pc(true, dt);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uf(-50.0, 50.0), uv(-0.5, 0.5), uw(-1e-2, 2e-2), ukd(0.0, 20.0);
  int acted = 0;
  for (int k = 0; k < 20000; ++k) {
    const V2 f0(uf(rng), uf(rng)), v(uv(rng), uv(rng)), W(uw(rng), uw(rng)), kd(ukd(rng), k % 7 == 0 ? 0.0 : ukd(rng));
    const auto r = pc.apply(f0, kd, v, W);
    for (int j = 0; j < 2; ++j) {
      // The port's output over the period: F(v') v' dt with F(v') = f0 + kd v'.
      const double out = (f0(j) + kd(j) * r.velocity(j)) * r.velocity(j) * dt;
      const double out_full = (f0(j) + kd(j) * v(j)) * v(j) * dt, budget = std::max(W(j), 0.0);
      ASSERT_GE(r.lambda(j), 0.0);
      ASSERT_LE(r.lambda(j), 1.0);
      ASSERT_GE(r.velocity(j) * v(j), 0.0);  // never reversed
      ASSERT_LE(out, budget * (1 + 1e-12) + 1e-15) << "k " << k << " j " << j;  // up to rounding
      if (out_full > budget) {
        ++acted;
        ASSERT_NEAR(out, budget, 1e-13);  // exactly the excess dissipated
      } else {
        ASSERT_EQ(r.velocity(j), v(j));
      }
    }
  }
  EXPECT_GT(acted, 1000);
}

TEST(TdpaParallelPassivityController, DisabledOnlyObserves) {
  const ParallelPassivityController pc(false, 1e-3);
  const auto r = pc.apply(V2(50.0, 50.0), V2(10.0, 10.0), V2(1.0, 1.0), V2(-1.0, -1.0));
  EXPECT_EQ(r.velocity, V2(1.0, 1.0));
  EXPECT_THROW(ParallelPassivityController(true, 0.0), std::invalid_argument);
}

TEST(TdpaPassivityController, ObserverIsReceivedInputMinusOwnOutput) {
  EXPECT_EQ(PassivityController::observe(V2(3.0, 1.0), V2(1.0, 2.0)), V2(2.0, -1.0));
}

// Sums of work that only grow, split at a restart: the epoch's observer is the TDPN observer of the
// parts after the split, whatever came before (the old incarnation's stored energy is given up).
TEST(TdpaEnergyEpoch, CountsOnlyTheEnergyOfItsOwnIncarnation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  EnergyEpoch e(2);
  V2 in_rx(0.0, 0.0), out(0.0, 0.0);
  for (int i = 0; i < 100; ++i) {  // before any restart: exactly the plain observer
    in_rx += V2(u(rng), u(rng));
    out += V2(u(rng), u(rng));
    ASSERT_EQ(e.observe(in_rx, out), PassivityController::observe(in_rx, out));
  }
  e.suspend(out);
  const V2 out_at_end = out;
  EXPECT_FALSE(e.counting());
  for (int i = 0; i < 100; ++i) {  // the old stream's sample stays in use: no budget from it
    out += V2(u(rng), u(rng));
    ASSERT_EQ(e.observe(in_rx, out), V2(-(out - out_at_end)));
  }
  const V2 first(0.25, 0.5);  // the new sender's E^in in its first sample in use
  e.begin(first);
  EXPECT_TRUE(e.counting());
  V2 in_new = first;
  for (int i = 0; i < 100; ++i) {
    in_new += V2(u(rng), u(rng));
    out += V2(u(rng), u(rng));
    const V2 expected = (in_new - first) - (out - out_at_end);
    ASSERT_LE((e.observe(in_new, out) - expected).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(TdpaPeerEpoch, BeginsOnlyAtASampleThePredecessorCannotHaveUsed) {
  LatestSampleReceiver<int> rx;
  PeerEpoch p;
  EXPECT_FALSE(p.begins(rx));  // nothing pending
  rx.offer(1.0, 1);
  p.peer_ended(rx.accepted());  // the end marker, behind the sample sent at 1.0
  EXPECT_FALSE(p.begins(rx)) << "the old stream's sample is still in use";
  rx.offer(1.5, 2);  // the first sample accepted after the marker: the new sender's
  EXPECT_TRUE(p.begins(rx));
  EXPECT_FALSE(p.begins(rx)) << "once";

  LatestSampleReceiver<int> rx2;
  PeerEpoch j;
  rx2.offer(4.0, 1);
  j.joined(5.0, 0);  // this side joined at t = 5 s: a sample sent before may be its predecessor's
  EXPECT_FALSE(j.begins(rx2));
  rx2.offer(4.9, 2);
  EXPECT_FALSE(j.begins(rx2));
  rx2.offer(5.0, 3);
  EXPECT_TRUE(j.begins(rx2));
}

}  // namespace
}  // namespace teleop
