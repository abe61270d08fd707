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

/// The same with f(point, x) told which of RK4's three time points it evaluates at (0: t, 1: t + h/2,
/// 2: t + h), for right-hand sides that keep per-point inputs (the plants' Delta and tau_hum).
template <typename X, typename F>
X rk4_step_points(F&& f, const X& x, double h) {
  const X k1 = f(0, x);
  const X k2 = f(1, X(x + (h / 2) * k1));
  const X k3 = f(1, X(x + (h / 2) * k2));
  const X k4 = f(2, X(x + h * k3));
  return X(x + (h / 6) * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
}

}  // namespace teleop
