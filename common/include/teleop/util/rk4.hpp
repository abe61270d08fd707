#pragma once
// Classical fixed-step Runge-Kutta 4 for xdot = f(t, x) (plants, target model).

namespace teleop {

/// One RK4 step of length h from (t, x) whose first stage k1 = f(t, x) the caller has already
/// evaluated. X is any vector type with + and scalar *.
template <typename X, typename F>
X rk4_step_from(F&& f, double t, const X& x, double h, const X& k1) {
  const X k2 = f(t + h / 2, X(x + (h / 2) * k1));
  const X k3 = f(t + h / 2, X(x + (h / 2) * k2));
  const X k4 = f(t + h, X(x + h * k3));
  return X(x + (h / 6) * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
}

/// One RK4 step of length h from (t, x).
template <typename X, typename F>
X rk4_step(F&& f, double t, const X& x, double h) {
  return rk4_step_from(f, t, x, h, X(f(t, x)));
}

/// The same on a plain K-entry state, in place, for right-hand sides that keep per-point inputs (the
/// plants' Delta and tau_hum): f(point, x, k) writes k = f(t_point, x) at RK4's time point (0: t,
/// 1: t + h/2, 2: t + h). The stages in a loop, the same arithmetic per entry as rk4_step_from:
/// x + (h/2) k1, x + (h/2) k2, x + h k3, then x + (h/6) (((k1 + 2 k2) + 2 k3) + k4). T: double, or
/// lanes.hpp's Lanes (two systems' states, one per lane, with the same operations each).
template <int K, typename T, typename F>
void rk4_step_points(F&& f, T (&x)[K], double h) {
  static constexpr int kPoint[4] = {0, 1, 1, 2};
  const double c[4] = {0.0, h / 2, h / 2, h};  // stage s evaluates at x + c[s] k_(s-1)
  T k[4][K], xs[K];
  for (int s = 0; s < 4; ++s) {
    for (int i = 0; i < K; ++i) xs[i] = s == 0 ? x[i] : x[i] + c[s] * k[s - 1][i];
    f(kPoint[s], static_cast<const T(&)[K]>(xs), k[s]);
  }
  const double h6 = h / 6;
  for (int i = 0; i < K; ++i) x[i] = x[i] + h6 * (((k[0][i] + 2.0 * k[1][i]) + 2.0 * k[2][i]) + k[3][i]);
}
}  // namespace teleop
