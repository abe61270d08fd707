// TdpaMaster and TdpaSlave closed around two plants through time-varying delays (tdpa_loop.hpp).
// Properties, computed in the test from the ports' powers and the delays, not from the controllers'
// own state: with the passivity controllers on, the delayed two-port's observer (TDPN:
// E_s^out(k) <= E_m^in(k - D_f), E_m^out(k) <= E_s^in(k - D_b)) stays >= 0 at the channel's slave end
// (its reference moves exactly v_r dt) and at the master arm never goes below the quantisation of
// the sampled power accumulated while it is negative (see check_observer), on both plants, also
// when the slave's torque saturates; with them off the same loop goes far negative (so the check
// can fail); each controller's E^in - E^out is the integral of its port's power.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "tdpa_loop.hpp"

namespace teleop {
namespace {

using tdpa_test::LoopResult;
using tdpa_test::V2;

using tdpa_test::delay_f;
using tdpa_test::delay_b;

// The test's own integration of the master's power (Simpson over substeps) differs from the exact
// work by far less than this (J).
constexpr double kSlack = 1e-9;

struct Worst {
  double ratio = 0.0;     ///< largest (-W) / (the largest single period's quantisation so far)
  double w_min = 0.0;     ///< smallest observer value (J)
  int longest_run = 0;    ///< most consecutive periods with W < 0
};

// The bound: W falls below zero only in a period whose actual output exceeds the output predicted
// from qdot(k) (by at most that period's quantisation q(k)), and while W < 0 the controller lets out
// nothing it predicts, so W(k) >= -D(k) with D(k) = q(k) + (W(k-1) < 0 ? D(k-1) : 0): the
// quantisation of the periods since W was last >= 0 (a single period's where it dips only once).
Worst check_observer(const std::vector<V2>& w, const std::vector<V2>& quant, const std::vector<V2>& ctrl_w,
                     const char* port) {
  Worst r;
  V2 qmax = V2::Zero(), d = V2::Zero();
  std::array<int, 2> run{0, 0};
  bool failed = false;
  for (std::size_t k = 0; k < w.size(); ++k)
    for (int j = 0; j < 2; ++j) {
      qmax(j) = std::max(qmax(j), quant[k](j));
      d(j) = quant[k](j) + (k > 0 && w[k - 1](j) < 0 ? d(j) : 0.0);
      run[static_cast<std::size_t>(j)] = w[k](j) < 0 ? run[static_cast<std::size_t>(j)] + 1 : 0;
      r.longest_run = std::max(r.longest_run, run[static_cast<std::size_t>(j)]);
      r.w_min = std::min(r.w_min, w[k](j));
      if (w[k](j) < 0 && qmax(j) > 0) r.ratio = std::max(r.ratio, -w[k](j) / qmax(j));
      if (!failed && w[k](j) < -d(j) - kSlack) {  // report the first violation, keep the statistics
        failed = true;
        ADD_FAILURE() << port << " port, joint " << j + 1 << ", tick " << k << ": W = " << w[k](j) << " < -D = " << -d(j)
                      << " (the controller's W before the period: " << ctrl_w[k](j) << ")";
      }
    }
  return r;
}

void expect_passive(const ExperimentConfig& cfg, int ticks) {
  const LoopResult r = tdpa_test::run_loop(cfg, ticks, delay_f, delay_b);
  ASSERT_FALSE(r.faulted) << r.fault;
  EXPECT_EQ(r.saturated_m, 0u);
  const Worst s = check_observer(r.w_s, r.s.quant, r.ctrl_w_s, "slave");
  const Worst m = check_observer(r.w_m, r.m.quant, r.ctrl_w_m, "master");
  std::printf("W_s min %.3g J; W_m min %.3g J = %.3g x the largest period quantisation, longest W_m < 0 run %d "
              "periods; E_m^in %.4g J, E_s^in %.4g J, e_ps max %.3g rad\n",
              s.w_min, m.w_min, m.ratio, m.longest_run, r.m.in.sum(), r.s.in.sum(), r.e_ps_max);
  // The scheme is exercised: energy flows both ways and the controllers' output meets its budget.
  EXPECT_GT(r.m.in.sum(), 1e-3);
  EXPECT_GT(r.s.out.sum(), 1e-3);
}

TEST(TdpaClosedLoop, ObserverNeverNegativeWithPassivityControlTwoLink) {
  expect_passive(tdpa_test::config({"controller.tdpa.alpha_max=1e12"}), 20000);
}

TEST(TdpaClosedLoop, ObserverNeverNegativeWithPassivityControlLinear) {
  expect_passive(tdpa_test::config({"controller.tdpa.alpha_max=1e12", "arm.model=linear"}), 20000);
}

// With the shipped alpha_max (1e6 N m s/rad) the bound binds in a few joint-periods only; the
// master port's observer, computed by the test, stays within 2 % of the energy the master has put
// in (measured: 0.73 % on two_link, 0.14 % on linear) and the slave end stays exact.
void expect_small_master_leak(const ExperimentConfig& cfg) {
  const LoopResult r = tdpa_test::run_loop(cfg, 20000, delay_f, delay_b);
  ASSERT_FALSE(r.faulted) << r.fault;
  double w_min = 0.0;
  for (const auto& w : r.w_m) w_min = std::min(w_min, w.minCoeff());
  for (const auto& w : r.w_s) ASSERT_GE(w.minCoeff(), -kSlack);
  std::printf("shipped alpha_max: W_m min %.3g J, E_m^in %.4g J, %lu joint-periods at alpha_max\n", w_min,
              r.m.in.sum(), static_cast<unsigned long>(r.saturated_m));
  EXPECT_GE(w_min, -0.02 * r.m.in.sum());
}

TEST(TdpaClosedLoop, ShippedAlphaMaxKeepsTheMasterLeakSmallTwoLink) { expect_small_master_leak(tdpa_test::config()); }

TEST(TdpaClosedLoop, ShippedAlphaMaxKeepsTheMasterLeakSmallLinear) {
  expect_small_master_leak(tdpa_test::config({"arm.model=linear"}));
}

TEST(TdpaClosedLoop, ObserverGoesNegativeWithoutPassivityControl) {
  const auto cfg = tdpa_test::config({"controller.tdpa.passivity_controller=false"});
  const LoopResult r = tdpa_test::run_loop(cfg, 20000, delay_f, delay_b);
  double w_min = 1e300, qmax = 0.0;
  for (std::size_t k = 0; k < r.w_s.size(); ++k) {
    w_min = std::min({w_min, r.w_s[k].minCoeff(), r.w_m[k].minCoeff()});
    qmax = std::max({qmax, r.s.quant[k].maxCoeff(), r.m.quant[k].maxCoeff()});
  }
  std::printf("without the PC: W min %.4g J, largest period quantisation %.3g J\n", w_min, qmax);
  EXPECT_LT(w_min, -1e-3);
  EXPECT_LT(w_min, -100 * qmax);
}

void expect_bookkeeping(const LoopResult& r) {
  ASSERT_FALSE(r.faulted) << r.fault;
  // The master books period k-1 in step k, the slave books period k in step k; the test's index k
  // holds the sums through period k-1.
  for (std::size_t k = 1; k + 1 < r.ctrl_in_m.size(); ++k) {
    const V2 pm = r.m.e_in[k] - r.m.e_out[k], ps = r.s.e_in[k + 1] - r.s.e_out[k + 1];
    const double tol_m = 1e-6 * (r.m.e_in[k] + r.m.e_out[k]).maxCoeff() + 1e-12;
    const double tol_s = 1e-9 * (r.s.e_in[k + 1] + r.s.e_out[k + 1]).maxCoeff() + 1e-15;
    ASSERT_LE((r.ctrl_in_m[k] - r.ctrl_out_m[k] - pm).cwiseAbs().maxCoeff(), tol_m) << "master, tick " << k;
    ASSERT_LE((r.ctrl_in_s[k] - r.ctrl_out_s[k] - ps).cwiseAbs().maxCoeff(), tol_s) << "slave, tick " << k;
    // Split by sign per period, the sums match too (a period's work has one sign per joint).
    ASSERT_LE((r.ctrl_in_m[k] - r.m.e_in[k]).cwiseAbs().maxCoeff(), tol_m) << "master E^in, tick " << k;
    ASSERT_LE((r.ctrl_out_s[k] - r.s.e_out[k + 1]).cwiseAbs().maxCoeff(), tol_s) << "slave E^out, tick " << k;
  }
}

TEST(TdpaClosedLoop, PortEnergiesAddUpToTheIntegralOfThePortPower) {
  expect_bookkeeping(tdpa_test::run_loop(tdpa_test::config(), 10000, delay_f, delay_b));
}

TEST(TdpaClosedLoop, ChannelStaysPassiveWhenTheSlaveTorqueSaturates) {
  // The loop core saturates what reaches the arm; the PD coupling lies outside the observed channel.
  const LoopResult r = tdpa_test::run_loop(tdpa_test::config({"controller.tdpa.alpha_max=1e12"}), 10000, delay_f,
                                           delay_b, 10, V2(26.0, 3.0));  // G_1(0) = 24.5 N m
  EXPECT_GT(r.slave_clamped, 100);
  expect_bookkeeping(r);
  check_observer(r.w_s, r.s.quant, r.ctrl_w_s, "slave");
  check_observer(r.w_m, r.m.quant, r.ctrl_w_m, "master");
}

}  // namespace
}  // namespace teleop
