#include "gains.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include <Eigen/Eigenvalues>

namespace teleop::gains {

namespace {

// Largest |root| of M s^2 + B s + K (the joint's free motion against the environment).
double largest_root(double M, double B, double K) {
  const std::complex<double> disc = std::sqrt(std::complex<double>(B * B - 4.0 * M * K, 0.0));
  return std::max(std::abs((-B + disc) / (2.0 * M)), std::abs((-B - disc) / (2.0 * M)));
}

// The nominal motion q = q0 + A sin(w t) on every joint, and its derivatives, at sample k of one period.
struct Nominal {
  JointVec q, qd, qdd;
  Nominal(const Design& d, int n, int k) {
    const double w = 2.0 * M_PI / d.period, t = d.period * k / d.samples;
    q = d.q0 + JointVec::Constant(n, d.amplitude * std::sin(w * t));
    qd = JointVec::Constant(n, d.amplitude * w * std::cos(w * t));
    qdd = JointVec::Constant(n, -d.amplitude * w * w * std::sin(w * t));
  }
};

}  // namespace

Result compute(const ArmModel& model, const ParamVec& theta, const Design& d, const Environment& env) {
  const int n = model.joints(), Pb = model.base_params();
  ArmData data(model);
  Result r;
  r.joints.resize(n);
  r.base_columns = model.base().columns;
  const JointMat M0 = inertia(model, data, d.q0, theta);
  for (int j = 0; j < n; ++j) r.joints[j].M_jj = r.joints[j].M_jj_min = M0(j, j);
  // Along the nominal motion, followed exactly (qdot_o = qdot, qddot_o = qddot).
  const double w = 2.0 * M_PI / d.period;
  std::vector<double> sum_sq(Pb, 0.0);
  for (int k = 0; k < d.samples; ++k) {
    const Nominal s(d, n, k);
    const JointMat& M = inertia(model, data, s.q, theta);
    for (int j = 0; j < n; ++j) r.joints[j].M_jj_min = std::min(r.joints[j].M_jj_min, M(j, j));
    const RegressorMat& Yb = base_regressor(model, data, s.q, s.qd, s.qd, s.qdd);
    for (int c = 0; c < Pb; ++c) sum_sq[c] += Yb.col(c).squaredNorm();
  }
  for (int c = 0; c < Pb; ++c) r.column_rms.push_back(std::sqrt(sum_sq[c] / (static_cast<double>(d.samples) * n)));
  const double floor = d.rms_floor * *std::max_element(r.column_rms.begin(), r.column_rms.end());
  for (int c = 0; c < Pb; ++c) {
    const double rms = std::max(r.column_rms[c], floor);
    r.floored.push_back(r.column_rms[c] < floor);
    r.gamma.push_back(d.gamma_scale / (rms * rms));
  }
  // The explicit update's per-step gain dt M^-1 Y_b Gamma Y_b^T along the same motion.
  for (int k = 0; k < d.samples; ++k) {
    const Nominal s(d, n, k);
    const JointMat M = inertia(model, data, s.q, theta);
    const RegressorMat& Yb = base_regressor(model, data, s.q, s.qd, s.qd, s.qdd);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (int c = 0; c < Pb; ++c) A += r.gamma[c] * Yb.col(c) * Yb.col(c).transpose();
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(A, Eigen::MatrixXd(M), Eigen::EigenvaluesOnly);
    r.adapt_step = std::max(r.adapt_step, env.dt * es.eigenvalues().maxCoeff());
  }
  r.gamma_scale_for_bound = r.adapt_step > 0.0 ? d.gamma_scale * kAdaptStep / r.adapt_step : 0.0;
  // Environment per joint against RK4's bound, and the largest scaling of (B, K) that passes.
  for (int j = 0; j < n; ++j) {
    JointGains& g = r.joints[j];
    g.K1 = d.pole;
    g.K2 = g.M_jj / d.tau_v;
    g.Kd_max = kChatter * g.M_jj_min / env.dt;
    g.Kd = 5.0 / 3.0 * d.disturbance;  // the thesis's 5 : 3 (4.4)
    g.kd_limited = g.Kd > g.Kd_max;
    if (g.kd_limited) g.Kd = g.Kd_max;
    g.operator_amplitude = d.amplitude * std::hypot(env.K - g.M_jj * w * w, env.B * w);  // |K - M w^2 + i B w| A
    g.B_over_M = env.B / g.M_jj_min;
    g.omega_K = std::sqrt(env.K / g.M_jj_min);
    g.lambda_dt = largest_root(g.M_jj_min, env.B, env.K) * env.dt;
    g.stiff = g.lambda_dt > kRk4Bound;
  }
  // |lambda| grows monotonically with s for M s^2 + s B p + s K: bisect the largest passing s.
  auto passes = [&](double s) {
    for (const JointGains& g : r.joints)
      if (largest_root(g.M_jj_min, s * env.B, s * env.K) * env.dt > kRk4Bound) return false;
    return true;
  };
  if (!passes(1.0)) {
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 60; ++it) (passes(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
    r.env_scale = lo;
  }
  return r;
}

Start start(const JointVec& q0, const Environment& env, double B_p, double K_p, double C_p,
            const std::vector<JointGains>& gains) {
  const int n = static_cast<int>(q0.size());
  Start s;
  s.B0 = B_p;
  // Normal equations of min sum_j (K q0_j + C - tau_j)^2, tau_j = K_true q0_j + C_true (3.41 at rest).
  const Eigen::ArrayXd q = q0.array();
  const double mean = q.mean(), var = (q - mean).square().sum();
  const Eigen::ArrayXd tau = env.K * q + env.C;
  s.K_fitted = var > 1e-12 * std::max(1.0, q.square().sum());
  s.K0 = s.K_fitted ? ((q - mean) * (tau - tau.mean())).sum() / var : K_p;
  s.C0 = (tau - s.K0 * q).mean();
  for (int j = 0; j < n; ++j) {
    s.hold.push_back(s.K0 * q0(j) + s.C0);
    s.prior_imbalance.push_back(s.hold[j] - (K_p * q0(j) + C_p));
    s.prior_accel.push_back(s.prior_imbalance[j] / gains[j].M_jj);
  }
  return s;
}

}  // namespace teleop::gains
