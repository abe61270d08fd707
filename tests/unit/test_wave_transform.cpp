// Wave variables (§6.1): the transform (6.2) is one-to-one with inverse (6.3); each port satisfies
// the power identity xdot . F = 1/2 (|u|^2 - |v|^2) (6.1, with the sign the text states); and the
// channel of (6.5) between the two ports stores exactly the energy in flight,
// E(t) = int (P_in_master - P_out_slave) = 1/2 int over the in-flight window of (u^2 + v^2) >= 0,
// for a constant delay and, with the gain sqrt(1 - T_dot) of Lozano, Chopra and Spong (2002), for a
// time-varying one with |T_dot| < 1. Without that gain the channel generates energy (E < 0).
// The channel models below are written for this test, independently of the runtime's delay lines.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "teleop/control/wave_transform.hpp"

namespace teleop {
namespace {

using V2 = Vec<2>;

V2 random_vec(std::mt19937& g, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  return V2(d(g), d(g));
}

TEST(WaveTransform, DecodeInvertsEncodeAndBackTo1e12) {
  std::mt19937 g(7);
  for (int i = 0; i < 1000; ++i) {
    const V2 b = random_vec(g, 0.01, 100.0), xdot = random_vec(g, -5.0, 5.0), F = random_vec(g, -50.0, 50.0);
    const auto w = wave_encode(b, xdot, F);
    const auto p = wave_decode(b, w.u, w.v);
    EXPECT_LT((p.xdot - xdot).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + xdot.cwiseAbs().maxCoeff()));
    EXPECT_LT((p.F - F).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + F.cwiseAbs().maxCoeff()));
    const auto w2 = wave_encode(b, p.xdot, p.F);  // and the other way round: onto as well
    EXPECT_LT((w2.u - w.u).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + w.u.cwiseAbs().maxCoeff()));
    EXPECT_LT((w2.v - w.v).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + w.v.cwiseAbs().maxCoeff()));
    // (6.1): the power carried is the difference of the two waves' powers.
    EXPECT_NEAR(xdot.dot(F), 0.5 * (w.u.squaredNorm() - w.v.squaredNorm()), 1e-10 * (1.0 + std::abs(xdot.dot(F))));
  }
}

TEST(WaveTransform, PortsAreTheTransformWithTheirCausality) {
  std::mt19937 g(11);
  for (int i = 0; i < 1000; ++i) {
    const V2 b = random_vec(g, 0.1, 20.0), kv = random_vec(g, 0.0, 50.0);
    const WaveMasterPort master(b);
    const WaveSlavePort slave(b, kv);
    const V2 qdot_m = random_vec(g, -3.0, 3.0), v_m = random_vec(g, -5.0, 5.0);
    const auto m = master.step(qdot_m, v_m);
    const auto wm = wave_encode(b, qdot_m, m.F);  // (6.2) at the master's power pair
    EXPECT_LT((wm.u - m.u).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + m.u.cwiseAbs().maxCoeff()));
    EXPECT_LT((wm.v - v_m).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + v_m.cwiseAbs().maxCoeff()));
    const V2 u_s = random_vec(g, -5.0, 5.0), qdot_s = random_vec(g, -3.0, 3.0);
    const auto s = slave.step(u_s, qdot_s);
    const auto ws = wave_encode(b, s.qdot_sd, s.F);  // (6.2) at the slave's power pair
    EXPECT_LT((ws.u - u_s).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + u_s.cwiseAbs().maxCoeff()));
    EXPECT_LT((ws.v - s.v).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + s.v.cwiseAbs().maxCoeff()));
    // The local loop: F_s = kv (qdot_sd - qdot_s).
    EXPECT_LT((s.F - kv.cwiseProduct(s.qdot_sd - qdot_s)).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + s.F.norm()));
    EXPECT_NEAR(WaveMasterPort::power_in(qdot_m, m), 0.5 * (m.u.squaredNorm() - v_m.squaredNorm()), 1e-10);
    EXPECT_NEAR(WaveSlavePort::power_out(s), 0.5 * (u_s.squaredNorm() - s.v.squaredNorm()), 1e-10);
  }
}

// Both ports driven by arbitrary velocities (the identity holds whatever the plants do).
V2 master_velocity(double t) { return V2(0.8 * std::sin(1.3 * t) + 0.3 * std::sin(5.1 * t), std::cos(0.7 * t)); }
V2 slave_velocity(double t) { return V2(0.5 * std::sin(2.1 * t + 0.4), 0.2 * std::sin(3.3 * t) - 0.4 * std::cos(t)); }

TEST(WaveChannel, ConstantDelayStoresExactlyTheWavesInFlight) {
  const double dt = 1e-3;
  const int D = 700;  // T = 0.7 s, in whole periods
  const V2 b(2.0, 5.0), kv(20.0, 10.0);
  const WaveMasterPort master(b);
  const WaveSlavePort slave(b, kv);
  std::vector<V2> u_m, v_s;  // what each side sent, one entry per period
  double E = 0.0, E_min = 0.0, worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * dt;
    const V2 v_m = k >= D ? v_s[k - D] : V2::Zero();  // (6.5)
    const V2 u_s = k >= D ? u_m[k - D] : V2::Zero();
    const auto m = master.step(master_velocity(t), v_m);
    const auto s = slave.step(u_s, slave_velocity(t));
    u_m.push_back(m.u);
    v_s.push_back(s.v);
    E += (WaveMasterPort::power_in(master_velocity(t), m) - WaveSlavePort::power_out(s)) * dt;
    double in_flight = 0.0;
    for (int i = std::max(0, k - D + 1); i <= k; ++i) in_flight += 0.5 * (u_m[i].squaredNorm() + v_s[i].squaredNorm()) * dt;
    worst = std::max(worst, std::abs(E - in_flight) / (1.0 + in_flight));
    E_min = std::min(E_min, E);
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GE(E_min, 0.0);
  EXPECT_GT(E, 0.1);  // something is in flight
}

// Smooth delays with |T_dot| < 1 (order kept), evaluated by linear interpolation of the sent waves.
double T1(double t) { return 0.5 + 0.3 * std::sin(2.0 * t); }   // |T1_dot| <= 0.6
double T1_dot(double t) { return 0.6 * std::cos(2.0 * t); }
double T2(double t) { return 0.4 + 0.3 * std::cos(1.5 * t); }   // |T2_dot| <= 0.45
double T2_dot(double t) { return -0.45 * std::sin(1.5 * t); }

V2 sent_at(const std::vector<V2>& w, double dt, double s) {  // w(s), zero before the start
  if (s < 0.0) return V2::Zero();
  const double x = s / dt;
  const auto i = static_cast<std::size_t>(x);
  const double a = x - static_cast<double>(i);
  return (1.0 - a) * w[i] + a * w[i + 1];
}

double integral(const std::vector<V2>& w, double dt, double from, double to) {  // 1/2 int |w|^2, trapezoid
  double sum = 0.0;
  const int n = 400;
  const double h = (to - from) / n;
  for (int i = 0; i <= n; ++i) sum += (i == 0 || i == n ? 0.5 : 1.0) * sent_at(w, dt, from + i * h).squaredNorm();
  return 0.5 * sum * h;
}

struct VaryingRun {
  double worst_rel = 0.0, E_min = 0.0;
};

VaryingRun run_varying(bool lozano_gain) {
  const double dt = 1e-4;
  const int steps = 120000;  // 12 s
  const V2 b(2.0, 5.0), kv(20.0, 10.0);
  const WaveMasterPort master(b);
  const WaveSlavePort slave(b, kv);
  std::vector<V2> u_m, v_s;
  u_m.reserve(steps + 1);
  v_s.reserve(steps + 1);
  VaryingRun r;
  double E = 0.0, P_prev = 0.0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    // u_s(t) = sqrt(1 - T1_dot) u_m(t - T1(t)); v_m(t) = sqrt(1 - T2_dot) v_s(t - T2(t)).
    const double g1 = lozano_gain ? std::sqrt(1.0 - T1_dot(t)) : 1.0;
    const double g2 = lozano_gain ? std::sqrt(1.0 - T2_dot(t)) : 1.0;
    const V2 u_s = g1 * sent_at(u_m, dt, t - T1(t));
    const V2 v_m = g2 * sent_at(v_s, dt, t - T2(t));
    const auto m = master.step(master_velocity(t), v_m);
    const auto s = slave.step(u_s, slave_velocity(t));
    u_m.push_back(m.u);
    v_s.push_back(s.v);
    const double P = WaveMasterPort::power_in(master_velocity(t), m) - WaveSlavePort::power_out(s);
    if (k > 0) E += 0.5 * (P + P_prev) * dt;  // trapezoid, as the in-flight integrals
    P_prev = P;
    r.E_min = std::min(r.E_min, E);
    if (k % 5000 == 0 && k > 0) {
      const double in_flight = integral(u_m, dt, std::max(0.0, t - T1(t)), t) + integral(v_s, dt, std::max(0.0, t - T2(t)), t);
      r.worst_rel = std::max(r.worst_rel, std::abs(E - in_flight) / (0.1 + in_flight));
    }
  }
  return r;
}

TEST(WaveChannel, TimeVaryingDelayWithTheLozanoGainStoresTheWavesInFlight) {
  const VaryingRun r = run_varying(true);
  EXPECT_LT(r.worst_rel, 1e-3);  // discretisation (dt = 1e-4, trapezoid, linear interpolation)
  EXPECT_GE(r.E_min, -1e-6);
}

TEST(WaveChannel, TimeVaryingDelayWithoutTheGainGeneratesEnergy) {
  const VaryingRun r = run_varying(false);
  EXPECT_GT(r.worst_rel, 1e-2);  // the in-flight identity no longer holds
  EXPECT_LT(r.E_min, -1e-3);     // and the channel has put out more than it took in
}

}  // namespace
}  // namespace teleop
