#pragma once
// Two doubles in the two lanes of an SSE2 register (the simulator's master and slave arms at once):
// each operator is one lane-wise IEEE operation, so an expression on Lanes computes in each lane
// exactly what the same expression on double computes (no reassociation; no contraction into FMA,
// which the build turns off: CMakeLists.txt's -ffp-contract=off). Without SSE2, two doubles.
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace teleop {

struct Lanes {
#if defined(__SSE2__)
  __m128d v;
  Lanes() = default;
  explicit Lanes(__m128d x) : v(x) {}
  Lanes(double lane0, double lane1) : v(_mm_set_pd(lane1, lane0)) {}
  static Lanes both(double x) { return Lanes(_mm_set1_pd(x)); }
  double lane0() const { return _mm_cvtsd_f64(v); }
  double lane1() const { return _mm_cvtsd_f64(_mm_unpackhi_pd(v, v)); }
#else
  double l0, l1;
  Lanes() = default;
  Lanes(double lane0, double lane1) : l0(lane0), l1(lane1) {}
  static Lanes both(double x) { return Lanes(x, x); }
  double lane0() const { return l0; }
  double lane1() const { return l1; }
#endif
};

#if defined(__SSE2__)
inline Lanes operator+(const Lanes& a, const Lanes& b) { return Lanes(_mm_add_pd(a.v, b.v)); }
inline Lanes operator-(const Lanes& a, const Lanes& b) { return Lanes(_mm_sub_pd(a.v, b.v)); }
inline Lanes operator*(const Lanes& a, const Lanes& b) { return Lanes(_mm_mul_pd(a.v, b.v)); }
inline Lanes operator/(const Lanes& a, const Lanes& b) { return Lanes(_mm_div_pd(a.v, b.v)); }
#else
inline Lanes operator+(const Lanes& a, const Lanes& b) { return Lanes(a.l0 + b.l0, a.l1 + b.l1); }
inline Lanes operator-(const Lanes& a, const Lanes& b) { return Lanes(a.l0 - b.l0, a.l1 - b.l1); }
inline Lanes operator*(const Lanes& a, const Lanes& b) { return Lanes(a.l0 * b.l0, a.l1 * b.l1); }
inline Lanes operator/(const Lanes& a, const Lanes& b) { return Lanes(a.l0 / b.l0, a.l1 / b.l1); }
#endif
// A double with lanes: the double in both (2.0 * x is 2.0 * each lane).
inline Lanes operator+(double a, const Lanes& b) { return Lanes::both(a) + b; }
inline Lanes operator-(double a, const Lanes& b) { return Lanes::both(a) - b; }
inline Lanes operator*(double a, const Lanes& b) { return Lanes::both(a) * b; }
inline Lanes operator/(double a, const Lanes& b) { return Lanes::both(a) / b; }
inline Lanes operator*(const Lanes& a, double b) { return a * Lanes::both(b); }

/// std::fabs and std::min(a, b) (b < a ? b : a, NaN included) of each lane.
#if defined(__SSE2__)
inline Lanes abs(const Lanes& a) { return Lanes(_mm_andnot_pd(_mm_set1_pd(-0.0), a.v)); }
inline Lanes min_std(const Lanes& a, const Lanes& b) { return Lanes(_mm_min_pd(b.v, a.v)); }  // minpd: b < a ? b : a
#else
inline Lanes abs(const Lanes& a) { return Lanes(std::fabs(a.l0), std::fabs(a.l1)); }
inline Lanes min_std(const Lanes& a, const Lanes& b) { return Lanes(b.l0 < a.l0 ? b.l0 : a.l0, b.l1 < a.l1 ? b.l1 : a.l1); }
#endif

}  // namespace teleop
