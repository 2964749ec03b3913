// Sine and cosine for the hot loops: inline, branch-light, the same bits on every IEEE-754
// double target compiled with -ffp-contract=off (no libm call, whose last bit differs between
// glibc and newlib).
//
// Method (the classic fdlibm scheme, coefficients from its kernels __kernel_sin/__kernel_cos):
// reduce x by k = round(x * 2/pi) with pi/2 split in three parts (Cody-Waite), so r is exact to
// ~1e-30 for |x| < 2^19 pi/2; evaluate the degree-13 sine and degree-14 cosine polynomials on
// |r| <= pi/4; pick the quadrant from k mod 4. Error at most 2 ulp against glibc's (correctly rounded)
// value for |x| < 4e5 rad (tests/core/test_core_math.cpp checks against libm); larger |x|
// falls back to std::sin/std::cos (never reached by joint angles or rotation angles here).
#pragma once

#include <cmath>

namespace pks {
namespace math {

namespace detail {
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kPio2_1 = 1.57079632673412561417e+00;  // first 33 bits of pi/2
constexpr double kPio2_2 = 6.07710050630396597660e-11;  // next 33 bits
constexpr double kPio2_3 = 2.02226624871116645580e-21;  // the rest
constexpr double kS1 = -1.66666666666666324348e-01, kS2 = 8.33333333332248946124e-03,
                 kS3 = -1.98412698298579493134e-04, kS4 = 2.75573137070700676789e-06,
                 kS5 = -2.50507602534068634195e-08, kS6 = 1.58969099521155010221e-10;
constexpr double kC1 = 4.16666666666666019037e-02, kC2 = -1.38888888888741095749e-03,
                 kC3 = 2.48015872894767294178e-05, kC4 = -2.75573143513906633035e-07,
                 kC5 = 2.08757232129817482790e-09, kC6 = -1.13596475577881948265e-11;
constexpr double kLimit = 4.0e5;

inline double reduce(double x, int* quadrant) {
  // Round to nearest by the 1.5 * 2^52 trick: exact in round-to-nearest mode for |x| < 2^51,
  // and no libm floor() call on targets without a rounding instruction.
  constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52
  const double k = (x * kTwoOverPi + kMagic) - kMagic;
  *quadrant = static_cast<int>(static_cast<long>(k) & 3);
  return ((x - k * kPio2_1) - k * kPio2_2) - k * kPio2_3;
}
inline double ksin(double r) {
  const double z = r * r;
  return r + r * z * (kS1 + z * (kS2 + z * (kS3 + z * (kS4 + z * (kS5 + z * kS6)))));
}
inline double kcos(double r) {
  const double z = r * r;
  return 1.0 - 0.5 * z + z * z * (kC1 + z * (kC2 + z * (kC3 + z * (kC4 + z * (kC5 + z * kC6)))));
}
}  // namespace detail

inline void sincos(double x, double* s, double* c) {
  if (!(std::fabs(x) < detail::kLimit)) {
    *s = std::sin(x);
    *c = std::cos(x);
    return;
  }
  int q;
  const double r = detail::reduce(x, &q);
  const double sr = detail::ksin(r), cr = detail::kcos(r);
  // Quadrant by selects, not a switch: random angles make a switch's branches unpredictable.
  const double a = (q & 1) ? cr : sr;
  const double b = (q & 1) ? sr : cr;
  *s = (q & 2) ? -a : a;
  *c = ((q + 1) & 2) ? -b : b;
}

// sincos of n angles at once (n a compile-time constant): the same arithmetic as sincos(),
// written so that the compiler vectorises the reduction and both polynomials across the angles
// (SSE2 on any x86-64). Arguments beyond the reduction's range take the libm fallback.
template <int n>
inline void sincos_n(const double* x, double* s, double* c) {
  double r[n];
  int quad[n];
  bool far = false;
  for (int i = 0; i < n; ++i) {  // bound: n
    far = far || !(std::fabs(x[i]) < detail::kLimit);
    r[i] = detail::reduce(x[i], &quad[i]);
  }
  for (int i = 0; i < n; ++i) {  // bound: n
    const double sr = detail::ksin(r[i]), cr = detail::kcos(r[i]);
    const double a = (quad[i] & 1) ? cr : sr;
    const double b = (quad[i] & 1) ? sr : cr;
    s[i] = (quad[i] & 2) ? -a : a;
    c[i] = ((quad[i] + 1) & 2) ? -b : b;
  }
  if (far) {
    for (int i = 0; i < n; ++i) {  // bound: n
      if (!(std::fabs(x[i]) < detail::kLimit)) {
        s[i] = std::sin(x[i]);
        c[i] = std::cos(x[i]);
      }
    }
  }
}

inline double sin(double x) {
  double s, c;
  sincos(x, &s, &c);
  return s;
}

inline double cos(double x) {
  double s, c;
  sincos(x, &s, &c);
  return c;
}

}  // namespace math
}  // namespace pks
