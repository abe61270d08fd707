#pragma once
// sin and cos of a small angle, |x| <= pi/4, without argument reduction: the minimax polynomials of
// fdlibm's __kernel_sin and __kernel_cos (FreeBSD msun k_sin.c, k_cos.c; Copyright (C) 1993 by Sun
// Microsystems, Inc.: "Permission to use, copy, modify, and distribute this software is freely
// granted, provided that this notice is preserved"), each < 1 ulp on [-pi/4, pi/4]. Elsewhere (and
// for NaN) glibc's sincos. The arms' joint angles of the thesis's cases stay well inside pi/4, so
// the plants' and laws' per-step sincos take the short path. Tested against glibc over 4 million
// points of [-pi/4, pi/4] in tests/unit/test_sincos_small.cpp (max ulp printed, 1 asserted).
#include <cmath>

namespace teleop {

/// The domain of the polynomials: |x| <= pi/4 (the double just below pi/4).
constexpr double kSinCosSmallMax = 0.78539816339744828;

/// sin x and cos x for |x| <= kSinCosSmallMax (the caller checks); fdlibm's kernels with y = 0. On any
/// scalar S with + - * (double, or lanes.hpp's Lanes: two angles, each lane the same operations).
template <class S>
inline void sincos_small_terms(const S& x, S& s, S& c) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const S z = x * x, z2 = z * z;
  const S rs = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  s = x + z * x * (S1 + z * rs);  // k_sin.c, iy = 0
  const S rc = z * (C1 + z * (C2 + z * C3)) + z2 * z2 * (C4 + z * (C5 + z * C6));
  const S hz = 0.5 * z, w = 1.0 - hz;
  c = w + (((1.0 - w) - hz) + z * rc);  // k_cos.c, y = 0
}
/// sin x and cos x: the kernels for |x| <= pi/4, glibc's sincos otherwise.
inline void sincos_small(double x, double* s, double* c) {
  if (std::fabs(x) <= kSinCosSmallMax) sincos_small_terms(x, *s, *c);
  else ::sincos(x, s, c);
}

}  // namespace teleop
