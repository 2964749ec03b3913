// SPDX-License-Identifier: MIT
// The transcendental functions the core uses (sin, cos, exp, log, atan2): inline, branch-light,
// and the same bits on every IEEE-754 double target compiled with -ffp-contract=off (no libm
// call, whose last bit differs between glibc and newlib). sqrt is IEEE-exact everywhere and
// stays std::sqrt.
//
// Method (the classic fdlibm scheme, coefficients from its kernels __kernel_sin/__kernel_cos):
// reduce x by k = round(x * 2/pi) with pi/2 split in three parts (Cody-Waite), so r is exact to
// ~1e-30 for |x| < 2^19 pi/2; evaluate the degree-13 sine and degree-14 cosine polynomials on
// |r| <= pi/4; pick the quadrant from k mod 4. Error at most 2 ulp against glibc's (correctly rounded)
// value for |x| < 4e5 rad (tests/core/test_core_math.cpp checks against libm); larger |x|
// falls back to std::sin/std::cos (never reached by joint angles or rotation angles here).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace pks {

// Pi and 2 pi as the core uses them (no M_PI: that is POSIX, not C++).
constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 6.28318530717958647692;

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

// Round to nearest by the 1.5 * 2^52 trick: exact in round-to-nearest mode for |x| < 2^51,
// and no libm floor() call on targets without a rounding instruction. shifted(x) is
// x * 2/pi + 1.5 * 2^52: its value less kMagic is k = round(x * 2/pi), and for |x| < kLimit
// its low mantissa bits are 2^51 + k, so its two lowest bits are k mod 4 (the lanes read the
// quadrant there; a double converts k). T a double or a lane vector (lanes::vsincos), one
// definition of the reduction and the polynomials.
constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52
template <class T>
inline T shifted(T x) {
  return x * kTwoOverPi + kMagic;
}
template <class T>
inline T reduce_by(T x, T k) {
  return ((x - k * kPio2_1) - k * kPio2_2) - k * kPio2_3;
}
inline double reduce(double x, int* quadrant) {
  const double k = shifted(x) - kMagic;
  *quadrant = static_cast<int>(static_cast<long>(k) & 3);
  return reduce_by(x, k);
}
template <class T>
inline T ksin(T r) {
  const T z = r * r;
  return r + r * z * (kS1 + z * (kS2 + z * (kS3 + z * (kS4 + z * (kS5 + z * kS6)))));
}
template <class T>
inline T kcos(T r) {
  const T z = r * r;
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
  // The quadrant is kept as a 64-bit integer and the range test without a short-circuit, so
  // that both loops vectorise with the doubles (an int array or || kept them scalar).
  double r[n];
  long long quad[n];
  int far = 0;
  for (int i = 0; i < n; ++i) {  // bound: n
    far |= !(std::fabs(x[i]) < detail::kLimit);
    int q;
    r[i] = detail::reduce(x[i], &q);
    quad[i] = q;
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

namespace detail {
// 2^k as a double, for -1022 <= k <= 1023, by writing the exponent field (exact, no libm).
inline double pow2(int k) {
  const std::uint64_t bits = static_cast<std::uint64_t>(k + 1023) << 52;
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}
// x * 2^k for the k exp() produces (|k| < 1100), in two exact steps so that neither factor
// overflows or goes subnormal before the product does.
inline double scale_pow2(double x, int k) {
  const int k1 = k / 2, k2 = k - k1;
  return x * pow2(k1) * pow2(k2);
}
}  // namespace detail

// e^x (fdlibm's e_exp.c scheme): x = k ln2 + r with ln2 in two parts, |r| <= ln2 / 2, then
// the Remez rational form of e^r. Within 1 ulp of glibc over the tested range
// (tests/core/test_core_math.cpp).
inline double exp(double x) {
  if (!(x == x)) return x;             // NaN
  if (x > 709.782712893383973096) return HUGE_VAL;
  if (x < -745.13321910194110842) return 0.0;
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10,
                   kInvLn2 = 1.44269504088896338700e+00;
  constexpr double P1 = 1.66666666666666019037e-01, P2 = -2.77777777770155933842e-03,
                   P3 = 6.61375632143793436117e-05, P4 = -1.65339022054652515390e-06,
                   P5 = 4.13813679705723846039e-08;
  constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52: round to nearest
  const double kd = (x * kInvLn2 + kMagic) - kMagic;
  const int k = static_cast<int>(kd);
  const double hi = x - kd * kLn2Hi, lo = kd * kLn2Lo;
  const double r = hi - lo;
  const double t = r * r;
  const double c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
  const double y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
  return k == 0 ? y : detail::scale_pow2(y, k);
}

// Natural logarithm (fdlibm's e_log.c scheme): x = 2^k (1 + f) with sqrt(2)/2 < 1 + f <
// sqrt(2), s = f / (2 + f), log(1 + f) = f - (f^2/2 - s (f^2/2 + R(s^2))). log(0) = -inf,
// log(negative) = NaN.
namespace detail {
// log(1 + f) + k ln 2 for m = 1 + f in [sqrt(2)/2, sqrt(2)) and dk = k: the arithmetic after the
// reduction, shared with the lanes' lanes::vlog (T = double or a lane vector).
template <class T>
inline T log_reduced(T f, T dk) {
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  constexpr double Lg1 = 6.666666666666735130e-01, Lg2 = 3.999999999940941908e-01,
                   Lg3 = 2.857142874366239149e-01, Lg4 = 2.222219843214978396e-01,
                   Lg5 = 1.818357216161805012e-01, Lg6 = 1.531383769920937332e-01,
                   Lg7 = 1.479819860511658591e-01;
  const T s = f / (2.0 + f);
  const T z = s * s;
  const T w = z * z;
  const T t1 = w * (Lg2 + w * (Lg4 + w * Lg6));
  const T t2 = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)));
  const T R = t2 + t1;
  const T hfsq = 0.5 * f * f;
  return dk * kLn2Hi - ((hfsq - (s * (hfsq + R) + dk * kLn2Lo)) - f);
}
}  // namespace detail

inline double log(double x) {
  if (!(x > 0.0)) return x == 0.0 ? -HUGE_VAL : (x - x) / (x - x);
  if (x == HUGE_VAL) return x;
  // x = m 2^k with m in [0.5, 1), from the bits (exact; subnormals first scaled by 2^54).
  int k = 0;
  if (x < 0x1.0p-1022) {
    x *= 0x1.0p54;
    k = -54;
  }
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  k += static_cast<int>((bits >> 52) & 0x7ff) - 1022;
  bits = (bits & 0x800fffffffffffffULL) | 0x3fe0000000000000ULL;
  double m;
  std::memcpy(&m, &bits, sizeof m);
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    --k;
  }
  return detail::log_reduced(m - 1.0, static_cast<double>(k));
}

// atan on [0, inf) (fdlibm's s_atan.c: reduction to |t| <= 7/16 around 0, 0.5, 1, 1.5, inf,
// then an odd polynomial).
namespace detail {
// fdlibm's atan tables: the interval bases' atan in two parts, and the polynomial.
struct Atan {
  static constexpr double kHi[4] = {4.63647609000806093515e-01, 7.85398163397448278999e-01,
                                    9.82793723247329054082e-01, 1.57079632679489655800e+00};
  static constexpr double kLo[4] = {2.26987774529616870924e-17, 3.06161699786838301793e-17,
                                    1.39033110312309984516e-17, 6.12323399573676603587e-17};
  static constexpr double kPiHi = 3.1415926535897931160e+00, kPiLo = 1.2246467991473531772e-16;
  static constexpr double kPio2Hi = 1.5707963267948965580e+00;
  // s1 + s2 of the reduced argument x (T = double or a lane vector, shared with lanes::vatan2).
  template <class T>
  static T poly(T x) {
    constexpr double aT[11] = {3.33333333333329318027e-01,  -1.99999999998764832476e-01,
                               1.42857142725034663711e-01,  -1.11111104054623557880e-01,
                               9.09088713343650656196e-02,  -7.69187620504482999495e-02,
                               6.66107313738753120669e-02,  -5.83357013379057348645e-02,
                               4.97687799461593236017e-02,  -3.65315727442169155270e-02,
                               1.62858201153657823623e-02};
    const T z = x * x;
    const T w = z * z;
    const T s1 = z * (aT[0] + w * (aT[2] + w * (aT[4] + w * (aT[6] + w * (aT[8] + w * aT[10])))));
    const T s2 = w * (aT[1] + w * (aT[3] + w * (aT[5] + w * (aT[7] + w * aT[9]))));
    return s1 + s2;
  }
};
inline double atan_pos(double x) {
  constexpr const double* kHi = Atan::kHi;
  constexpr const double* kLo = Atan::kLo;
  int id;
  if (x < 0.4375) {
    id = -1;
  } else if (x < 1.1875) {
    if (x < 0.6875) {
      id = 0;
      x = (2.0 * x - 1.0) / (2.0 + x);
    } else {
      id = 1;
      x = (x - 1.0) / (x + 1.0);
    }
  } else if (x < 2.4375) {
    id = 2;
    x = (x - 1.5) / (1.0 + 1.5 * x);
  } else {
    id = 3;
    x = -1.0 / x;
  }
  const double p = Atan::poly(x);
  if (id < 0) return x - x * p;
  return kHi[id] - ((x * p - kLo[id]) - x);
}
}  // namespace detail

// atan2(y, x) in [-pi, pi] for finite arguments (the core never passes infinities), quadrants
// as std::atan2, atan2(0, 0) = 0.
inline double atan2(double y, double x) {
  constexpr double kPiHi = detail::Atan::kPiHi, kPiLo = detail::Atan::kPiLo;
  constexpr double kPio2Hi = detail::Atan::kPio2Hi;
  if (!(x == x) || !(y == y)) return x + y;
  const double ay = std::fabs(y), ax = std::fabs(x);
  if (ay == 0.0) return x >= 0.0 && !std::signbit(x) ? y : std::copysign(kPiHi, y);
  if (ax == 0.0) return std::copysign(kPio2Hi, y);
  // |y/x| may overflow or underflow: fdlibm's guards.
  double z;
  if (ay > ax * 0x1.0p60) {
    z = kPio2Hi + 0.5 * kPiLo;
  } else if (x < 0.0 && ay < ax * 0x1.0p-60) {
    z = 0.0;
  } else {
    z = detail::atan_pos(ay / ax);
  }
  if (x > 0.0) return std::copysign(z, y);
  return std::copysign(kPiHi - (z - kPiLo), y);
}

}  // namespace math
}  // namespace pks
