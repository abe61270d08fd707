#pragma once
// sin and cos of an angle x close to an angle x0 whose sin and cos are known (issue 9, the
// simulator: RK4's stages evaluate at q + c h k, within c h |k| of the step's q). By the angle sum
//   sin(x0 + d) = sin x0 + (cos x0 sin d - sin x0 (1 - cos d))
//   cos(x0 + d) = cos x0 - (cos x0 (1 - cos d) + sin x0 sin d),      d = x - x0,
// with sin d and 1 - cos d from their Taylor series. For |d| <= 2^-6 the series to d^7 (sin d) and
// d^6 (1 - cos d) are exact to rounding: the first omitted terms are d^9/9! <= 2^-54/362880, 1e-20 of
// |d|, and d^8/8! <= 2^-48/40320 < 1e-19 absolute. The correction (the bracket, at most
// |d| (1 + |d|) in size) is rounded to a few units of its own size, so where |d| <= min(|sin x0|,
// |cos x0|) / 16 it is below 1/15 of the known value and the result is within 2 ulp of glibc's.
// Elsewhere (|d| above either bound, x near a zero of sin or cos, non-finite x) sincos_of is called
// instead. The one bound, min(2^-6, min(|sin x0|, |cos x0|) / 16), is computed once per x0.
// sincos_of: sincos_small.hpp's polynomials for |x| <= pi/4 (< 1 ulp from glibc), glibc's beyond.
// Tested against glibc in tests/unit/test_sincos_near.cpp.
#include <algorithm>
#include <cmath>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "teleop/util/lanes.hpp"
#include "teleop/util/sincos_small.hpp"

namespace teleop {

struct SinCos {
  double s, c;  // sin x, cos x
};

/// sin x and cos x: sincos_small.hpp's polynomials for |x| <= pi/4, glibc's sincos otherwise.
inline SinCos sincos_of(double x) {
  SinCos r;
  sincos_small(x, &r.s, &r.c);
  return r;
}

/// The bound on |x - x0| below which the series is used, far from the zeros of sin and cos.
constexpr double kSinCosNearBound = 0.015625;  // 2^-6

/// An angle x0 with sincos_of's sin and cos, and the bound on |x - x0| for the series (above).
struct SinCosAnchor {
  double x0;
  SinCos at;
  double bound;  // min(2^-6, min(|sin x0|, |cos x0|) / 16); NaN x0: NaN (never met)
};

inline SinCosAnchor sincos_anchor(double x0) {
  const SinCos at = sincos_of(x0);
  return SinCosAnchor{x0, at, std::min(kSinCosNearBound, std::min(std::fabs(at.s), std::fabs(at.c)) * 0.0625)};
}

/// Two anchors in lanes (lane i: sincos_anchor of lane i of x0, bit for bit).
struct SinCosAnchorLanes {
  Lanes x0, s, c, bound;
  SinCosAnchor lane(int i) const {
    return i == 0 ? SinCosAnchor{x0.lane0(), SinCos{s.lane0(), c.lane0()}, bound.lane0()}
                  : SinCosAnchor{x0.lane1(), SinCos{s.lane1(), c.lane1()}, bound.lane1()};
  }
};
/// sincos_anchor of both lanes: the polynomials in lanes when both angles are within pi/4, else each alone.
inline SinCosAnchorLanes sincos_anchor_lanes(const Lanes& x0) {
  SinCosAnchorLanes a;
  a.x0 = x0;
  const double x00 = x0.lane0(), x01 = x0.lane1();
  if (std::fabs(x00) <= kSinCosSmallMax && std::fabs(x01) <= kSinCosSmallMax) {
    sincos_small_terms(x0, a.s, a.c);
    a.bound = min_std(Lanes::both(kSinCosNearBound), min_std(abs(a.s), abs(a.c)) * 0.0625);
  } else {
    const SinCosAnchor l0 = sincos_anchor(x00), l1 = sincos_anchor(x01);
    a.s = Lanes(l0.at.s, l1.at.s);
    a.c = Lanes(l0.at.c, l1.at.c);
    a.bound = Lanes(l0.bound, l1.bound);
  }
  return a;
}
/// The series step of sincos_near: out = sin x, cos x from the anchor if |x - x0| is within its bound
/// (or x = x0); false, out untouched, otherwise.
inline bool sincos_series(const SinCosAnchor& a, double x, SinCos& out) {
  const double d = x - a.x0;
  if (d == 0.0) {  // x = x0 (RK4's first stage)
    out = a.at;
    return true;
  }
  if (!(std::fabs(d) <= a.bound)) return false;  // far, near a zero, or NaN
  const double d2 = d * d;
  const double sin_d = d + d * d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0 + d2 * (-1.0 / 5040.0)));  // to d^7
  const double vers_d = d2 * (0.5 + d2 * (-1.0 / 24.0 + d2 * (1.0 / 720.0)));               // 1 - cos d, to d^6
  out = SinCos{a.at.s + (a.at.c * sin_d - a.at.s * vers_d), a.at.c - (a.at.c * vers_d + a.at.s * sin_d)};
  return true;
}

/// sin x and cos x from the anchor by the angle sum; sincos_of where the series is not exact to rounding.
inline SinCos sincos_near(const SinCosAnchor& a, double x) {
  SinCos r;
  if (!sincos_series(a, x, r)) r = sincos_of(x);
  return r;
}

#if defined(__SSE2__)
/// The series of sincos_series in the two lanes of SSE2 registers: x near x0 (lane-wise), the anchors'
/// sin s0, cos c0 and bounds; the same IEEE operations in the same order per lane as sincos_series, so
/// each lane is sincos_near's result bit for bit (a lane with x = x0 takes the anchor's values, as there).
/// Returns false, s and c untouched, when either lane is outside its bound (or NaN).
inline bool sincos_series_lanes(__m128d x, __m128d x0, __m128d s0, __m128d c0, __m128d bound, __m128d& s,
                                __m128d& c) {
  const __m128d d = _mm_sub_pd(x, x0);
  const __m128d abs_d = _mm_andnot_pd(_mm_set1_pd(-0.0), d);
  const __m128d at_x0 = _mm_cmpeq_pd(d, _mm_setzero_pd());
  const __m128d near = _mm_or_pd(at_x0, _mm_cmple_pd(abs_d, bound));  // NaN: false
  if (_mm_movemask_pd(near) != 3) return false;
  const __m128d d2 = _mm_mul_pd(d, d);
  // sin d = d + d d2 (-1/6 + d2 (1/120 + d2 (-1/5040))), 1 - cos d = d2 (1/2 + d2 (-1/24 + d2 / 720))
  __m128d p = _mm_add_pd(_mm_set1_pd(1.0 / 120.0), _mm_mul_pd(d2, _mm_set1_pd(-1.0 / 5040.0)));
  p = _mm_add_pd(_mm_set1_pd(-1.0 / 6.0), _mm_mul_pd(d2, p));
  const __m128d sin_d = _mm_add_pd(d, _mm_mul_pd(_mm_mul_pd(d, d2), p));
  __m128d v = _mm_add_pd(_mm_set1_pd(-1.0 / 24.0), _mm_mul_pd(d2, _mm_set1_pd(1.0 / 720.0)));
  v = _mm_add_pd(_mm_set1_pd(0.5), _mm_mul_pd(d2, v));
  const __m128d vers_d = _mm_mul_pd(d2, v);
  const __m128d sr = _mm_add_pd(s0, _mm_sub_pd(_mm_mul_pd(c0, sin_d), _mm_mul_pd(s0, vers_d)));
  const __m128d cr = _mm_sub_pd(c0, _mm_add_pd(_mm_mul_pd(c0, vers_d), _mm_mul_pd(s0, sin_d)));
  s = _mm_or_pd(_mm_and_pd(at_x0, s0), _mm_andnot_pd(at_x0, sr));  // x = x0: the anchor's values
  c = _mm_or_pd(_mm_and_pd(at_x0, c0), _mm_andnot_pd(at_x0, cr));
  return true;
}
#endif

/// sincos_near of two angles, each near its own anchor (the two-link arm's q1 and q2 in RK4's stages):
/// the series of both in one SSE2 register (sincos_series_lanes), each result sincos_near's bit for
/// bit. Either angle outside its bound: sincos_near of each.
inline void sincos_near2(const SinCosAnchor& a, const SinCosAnchor& b, double xa, double xb, SinCos& ra, SinCos& rb) {
#if defined(__SSE2__)
  __m128d s, c;
  if (!sincos_series_lanes(_mm_set_pd(xb, xa), _mm_set_pd(b.x0, a.x0), _mm_set_pd(b.at.s, a.at.s),
                           _mm_set_pd(b.at.c, a.at.c), _mm_set_pd(b.bound, a.bound), s, c)) {
    ra = sincos_near(a, xa);
    rb = sincos_near(b, xb);
    return;
  }
  double sv[2], cv[2];
  _mm_storeu_pd(sv, s);
  _mm_storeu_pd(cv, c);
  ra = SinCos{sv[0], cv[0]};
  rb = SinCos{sv[1], cv[1]};
#else
  ra = sincos_near(a, xa);
  rb = sincos_near(b, xb);
#endif
}

/// sin x along a slowly moving angle (the phase w t + phi of a sine input at the RK4 time points of
/// consecutive steps): the series from the last anchor while x is within its bound, else a new
/// anchor (sincos_of). Each value is one angle-sum step from a sincos_of value, never from another
/// series value, so errors do not accumulate: every result is within 2 ulp of glibc's sin x.
class SineNear {
 public:
  double operator()(double x) {
    SinCos r;
    if (sincos_series(anchor_, x, r)) return r.s;
    anchor_ = sincos_anchor(x);
    return anchor_.at.s;
  }

 private:
  SinCosAnchor anchor_{std::numeric_limits<double>::quiet_NaN(), SinCos{0.0, 0.0},
                       std::numeric_limits<double>::quiet_NaN()};
};

}  // namespace teleop
