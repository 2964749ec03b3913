// SPDX-License-Identifier: MIT
// Lanes: kLanes doubles side by side, one per rollout, for evaluating several rollouts of one
// PrediKCS arm in lockstep (docs/design.md, "Rollouts in lanes").
//
// A lane computes exactly what the scalar code computes for its rollout: the same IEEE
// operations on the same operands in the same order (no FMA contraction, -ffp-contract=off),
// so every lane's result is the scalar result bit for bit. Only independent work is put side by
// side; nothing is summed across lanes. Branches of the scalar code become selects: both sides
// are computed and each lane keeps the side its own test chose.
//
// V is a GCC/Clang vector of kLanes doubles: one AVX-512 register when the host build targets
// AVX-512 (-march=native on such a machine), several SSE2 registers otherwise, plain scalar code
// on targets without vectors. The helpers are templates so that nothing is emitted (and no
// vector-ABI note is raised) unless a lane kernel is instantiated.
#pragma once

#include <cmath>
#include <cstdint>
#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>  // the compiler's intrinsics (freestanding), for bits(), vtrunc(), pack()
#endif

#include "pks/math.hpp"

// Lanes are compiled only for targets with vector registers wide enough to pay: on a Cortex-M
// the 8 lanes would be 8 scalar copies of the code (flash) for nothing. Elsewhere everything
// takes the one-rollout-at-a-time path, with the same results.
#if defined(__x86_64__) || defined(__aarch64__) || defined(PKS_FORCE_LANES)
#define PKS_HAS_LANES 1
#else
#define PKS_HAS_LANES 0
#endif

namespace pks {
namespace lanes {

constexpr bool kAvailable = PKS_HAS_LANES != 0;
// Whether the lanes are faster than one rollout at a time for the instructions this translation
// unit is compiled for: with AVX2 or AVX-512 a V is one or two registers; with baseline x86-64
// (SSE2) it is four, and the lanes measure slower than the scalar search (docs/benchmarks.md).
// The C ABI is compiled once per instruction set (capi/CMakeLists.txt) and sets
// Params::rollout_lanes from this; the results are the same bits either way.
#if defined(__AVX2__) || defined(__AVX512F__) || defined(__aarch64__)
constexpr bool kPays = kAvailable;
#else
constexpr bool kPays = false;
#endif
// One register per V where it holds 8 doubles (AVX-512) or 4 (AVX2 without AVX-512: 8 lanes
// there would be two registers each, and the register pressure of a rollout step made them
// slower than one rollout at a time). Elsewhere 8, the layout the scalar fallback keeps. The
// lane count changes how many rollouts share a batch, never a result (docs/design.md).
#if defined(__AVX2__) && !defined(__AVX512F__)
constexpr int kLanes = 4;
#else
constexpr int kLanes = 8;
#endif
typedef double V __attribute__((vector_size(8 * kLanes)));
// The alignment of lane state kept as doubles ([entry][lane]): one V, so that a V's load or
// store never straddles two cache lines (a straddling one measured ~4% of the AVX-512 search:
// docs/benchmarks.md). The C ABI's PKS_CONTROLLER_ALIGN is a multiple of it.
constexpr unsigned kAlign = sizeof(V);
// A comparison's result: a 64-bit integer per lane, all ones or all zeros.
typedef decltype(V{} < V{}) Mask;
// The same lanes unsigned (for logical shifts).
typedef unsigned long long UMask __attribute__((vector_size(sizeof(V))));

template <class T = V>
inline T load(const double* p) {
  T v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
template <class T>
inline void store(double* p, T v) {
  __builtin_memcpy(p, &v, sizeof v);
}
static_assert(kLanes == 8 || kLanes == 4, "splat() and bits() are written for 4 or 8 lanes");
template <class T = V>
inline T splat(double c) {  // one broadcast (a double: c itself)
  if constexpr (sizeof(T) == sizeof(double)) {
    return c;
  } else if constexpr (kLanes == 8) {
    return T{c, c, c, c, c, c, c, c};
  } else {
    return T{c, c, c, c};
  }
}
template <class T>
inline T select(Mask m, T a, T b) {
  return m ? a : b;
}
// One double is a kernel's other value type: a kernel written once as a template on T (a double
// or a V) takes these for the lane operations, so that the scalar code and the lanes are one
// definition and the same operations (pks::wrap_angle and wrap_reduce below, the damping rule in
// pks/kinematics.hpp). A comparison of doubles is a bool, its negation !, its select a branch.
inline double select(bool m, double a, double b) { return m ? a : b; }
inline bool mask_not(bool m) { return !m; }
inline Mask mask_not(Mask m) { return ~m; }
inline bool all_set(double) { return true; }  // a mask with every lane set, for T's mask type
inline Mask all_set(V) { return Mask{} - 1; }
// The functions below for one double: the scalar library's own (the lane templates compute
// their operations per lane, so both instantiations of a kernel give the same bits).
inline double vabs(double x) { return std::fabs(x); }
inline double vsqrt(double x) { return std::sqrt(x); }
inline double vatan2(double y, double x) { return math::atan2(y, x); }
inline void vsincos(double x, double* s, double* c) { math::sincos(x, s, c); }
// static_cast<long>(x) back to double, for |x| below long's range (the plant's substep counts).
inline double vtrunc(double x) { return static_cast<double>(static_cast<long>(x)); }
// Entry i of an array of T kept as doubles: a double's array, or lanes stored [entry][lane]
// (a V is kLanes consecutive doubles), so that a kernel reads the scalar code's and the lanes'
// stored state (a factor, a Jacobian, a joint vector) through one expression.
// A double is read as a double, not through load()'s memcpy: with the memcpy the Cortex-M7
// build's fast path with SNS took ~1,650 more instructions and its flash ~5.7 KB more
// (make embedded).
template <class T>
inline T at(const double* p, int i) {
  if constexpr (sizeof(T) == sizeof(double)) {
    return p[i];
  } else {
    return load<T>(p + i * kLanes);
  }
}
template <class T>
inline T vabs(T x) {  // fabs: clears the sign bit (exact)
  return reinterpret_cast<T>(reinterpret_cast<Mask>(x) & (Mask{} + 0x7fffffffffffffffLL));
}
template <class T>
inline T vsqrt(T x) {  // IEEE sqrt per lane (one vsqrtpd where the target has it)
  T r = x;  // every lane is overwritten (initialised: GCC 12 cannot see that under AVX-512)
  for (int l = 0; l < kLanes; ++l) r[l] = std::sqrt(x[l]);  // bound: kLanes
  return r;
}
// Per lane the double of a 64-bit integer below 2^53 from its two 32-bit halves as the
// mantissas of 2^84 and 2^52: each exact after the subtraction, and their sum exact (an integer
// below 2^53), so the value of the conversion. For targets without an int64 -> double
// conversion (AVX2: g++ converts lane by lane); tests/core/test_lanes.cpp checks it everywhere.
inline V u53_to_double(Mask t) {
  const Mask hi = reinterpret_cast<Mask>(reinterpret_cast<UMask>(t) >> 32);
  const Mask lo = t & (Mask{} + 0xffffffffLL);
  const V dhi = reinterpret_cast<V>(hi | (Mask{} + 0x4530000000000000LL)) - 0x1p84;
  const V dlo = reinterpret_cast<V>(lo | (Mask{} + 0x4330000000000000LL)) - 0x1p52;
  return dhi + dlo;
}
// Per lane double(x >> 11) for 64 random bits (the top 53, exact): Rng::uniform_open's
// static_cast<double>(bits >> 11).
inline V top53(Mask x) {
  const Mask t = reinterpret_cast<Mask>(reinterpret_cast<UMask>(x) >> 11);  // a logical shift
#if defined(__AVX2__) && !defined(__AVX512DQ__)
  return u53_to_double(t);
#else
  return __builtin_convertvector(t, V);
#endif
}
template <class T>
inline T vtrunc(T x) {  // static_cast<long>(x) back to double, for |x| < 2^63
#if defined(__AVX2__) && !defined(__AVX512DQ__)
  // AVX2 has no double -> int64 conversion (g++ would do it lane by lane): round toward zero,
  // then + 0.0 turns trunc's -0.0 (for x in (-1, 0)) into the conversion's +0.0; otherwise exact.
  return reinterpret_cast<T>(_mm256_round_pd(reinterpret_cast<__m256d>(x),
                                             _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC)) + 0.0;
#else
  return __builtin_convertvector(__builtin_convertvector(x, Mask), T);
#endif
}
template <class T>
inline T copysign(T mag, T sgn) {  // std::copysign per lane (bit operations, exact)
  const Mask sign = Mask{} + static_cast<std::int64_t>(0x8000000000000000ULL);
  return reinterpret_cast<T>((reinterpret_cast<Mask>(mag) & ~sign) |
                             (reinterpret_cast<Mask>(sgn) & sign));
}
// math::atan2 per lane: every branch of the scalar function (fdlibm's reduction to five
// intervals, the overflow guards, the zero and NaN cases) as selects, one division shared by the
// intervals (the same operands per lane, so the same quotient).
template <class T>
inline T vatan2(T y, T x) {
  using A = math::detail::Atan;
  constexpr double kPiHi = A::kPiHi, kPiLo = A::kPiLo, kPio2Hi = A::kPio2Hi;
  constexpr const double* kHi = A::kHi;
  constexpr const double* kLo = A::kLo;
  const T ay = vabs(y), ax = vabs(x);
  // atan_pos(ay / ax): the interval, then x' = num / den.
  const T a = ay / ax;
  const Mask m0 = a < 0.4375, m1 = a < 0.6875, m2 = a < 1.1875, m3 = a < 2.4375;
  T num = select(m1, 2.0 * a - 1.0, select(m2, a - 1.0, select(m3, a - 1.5, splat<T>(-1.0))));
  T den = select(m1, 2.0 + a, select(m2, a + 1.0, select(m3, 1.0 + 1.5 * a, a)));
  const T xr = select(m0, a, num / den);
  const T hi = select(m1, splat<T>(kHi[0]), select(m2, splat<T>(kHi[1]), select(m3, splat<T>(kHi[2]), splat<T>(kHi[3]))));
  const T lo = select(m1, splat<T>(kLo[0]), select(m2, splat<T>(kLo[1]), select(m3, splat<T>(kLo[2]), splat<T>(kLo[3]))));
  const T p = A::poly(xr);
  T zz = select(m0, xr - xr * p, hi - ((xr * p - lo) - xr));
  // The guards for |y/x| beyond 2^60 either way.
  zz = select(ay > ax * 0x1.0p60, splat<T>(kPio2Hi + 0.5 * kPiLo),
              select((x < 0.0) & (ay < ax * 0x1.0p-60), splat<T>(0.0), zz));
  T r = select(x > 0.0, copysign(zz, y), copysign(kPiHi - (zz - kPiLo), y));
  // Zeros and NaN, in the scalar function's order of tests (last select wins: first test).
  const Mask x_pos_zero_or_more = (x >= 0.0) & (reinterpret_cast<Mask>(x) >= 0);  // and not -0
  r = select(ax == 0.0, copysign(splat<T>(kPio2Hi), y), r);
  r = select(ay == 0.0, select(x_pos_zero_or_more, y, copysign(splat<T>(kPiHi), y)), r);
  r = select((x != x) | (y != y), x + y, r);
  return r;
}
// math::log per lane for positive normal finite x (the only inputs the lanes pass: uniforms in
// (0, 1)); the scalar function's reduction on the bits, then its shared arithmetic.
template <class T>
inline T vlog(T x) {
  const Mask bits = reinterpret_cast<Mask>(x);
  Mask k = ((bits >> 52) & 0x7ff) - 1022;
  const T m0 = reinterpret_cast<T>((bits & static_cast<std::int64_t>(0x800fffffffffffffULL)) |
                                   0x3fe0000000000000LL);
  const Mask low = m0 < 0.70710678118654752440;
  const T m = select(low, m0 * 2.0, m0);
  k = k + (low & 1) * -1;  // --k where m was doubled
  return math::detail::log_reduced(m - 1.0, __builtin_convertvector(k, T));
}

// Lanes where the mask is set, as bits (lane l = bit l).
inline unsigned bits(Mask m) {
#if defined(__AVX512DQ__)
  return _mm512_movepi64_mask(reinterpret_cast<__m512i>(m));  // one instruction
#elif defined(__AVX2__)
  return static_cast<unsigned>(_mm256_movemask_pd(reinterpret_cast<__m256d>(m)));  // one too
#else
  unsigned b = 0;
  for (int l = 0; l < kLanes; ++l) b |= (m[l] != 0 ? 1u : 0u) << l;  // bound: kLanes
  return b;
#endif
}

// The lanes of x set in b (lane l = bit l) packed, in lane order, to out[0 .. popcount(b)), and
// base + l for each of them to at[0 .. popcount(b)); returns popcount(b). Writes kLanes entries
// of each array (the rest are scratch), so both need kLanes of room; out may overlap the memory
// x was loaded from. AVX-512: two compressions in registers (not vcompresspd to memory, which
// Zen 4 microcodes); elsewhere a loop without a branch.
inline int pack(unsigned b, V x, int base, double* out, std::uint16_t* at) {
#if defined(__AVX512F__)
  static_assert(kLanes == 8, "an AVX-512 V is 8 doubles");
  const __mmask8 k = static_cast<__mmask8>(b);
  _mm512_storeu_pd(out, _mm512_maskz_compress_pd(k, reinterpret_cast<__m512d>(x)));
  const __m512i l =
      _mm512_add_epi64(_mm512_set1_epi64(base), _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0));
  // (maskz with every lane: the unmasked conversion leaves GCC 12 an undefined operand to warn of)
  const __m128i l16 = _mm512_maskz_cvtepi64_epi16(0xff, _mm512_maskz_compress_epi64(k, l));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(at), l16);
  return __builtin_popcount(b);
#else
  int c = 0;
  for (int l = 0; l < kLanes; ++l) {  // bound: kLanes (c moves on a set lane)
    out[c] = x[l];
    at[c] = static_cast<std::uint16_t>(base + l);
    c += static_cast<int>((b >> l) & 1u);
  }
  return c;
#endif
}

// One lane of a value, for the rare work a kernel does lane by lane (a double has one lane:
// itself), and whether a mask's lane is set.
template <class T>
constexpr int width() {
  return static_cast<int>(sizeof(T) / sizeof(double));
}
inline double lane(double x, int) { return x; }
inline double lane(V x, int l) { return x[l]; }
inline void set_lane(double* x, int, double c) { *x = c; }
inline void set_lane(V* x, int l, double c) { (*x)[l] = c; }
inline bool lane_set(bool m, int) { return m; }
inline bool lane_set(Mask m, int l) { return m[l] != 0; }

// Whether any lane's test holds (a double's: the test), for a branch around work that only
// some lanes need.
inline bool any(bool m) { return m; }
inline bool any(Mask m) { return bits(m) != 0u; }

// math::sincos per lane: its reduction and polynomials (math::detail) side by side, the
// quadrant from the shifted value's low bits (math::detail::shifted), the quadrant's signs and
// swaps as selects; lanes beyond the reduction's range (and NaN) take std::sin/std::cos, as the
// scalar code does. (Through sincos_n on an array, g++ split the reduction into two halves of
// a register and the stores of the halves stalled the whole-register loads after them: the
// reward's rotation_exp, docs/benchmarks.md.)
template <class T>
inline void vsincos(T x, T* s, T* c) {
  namespace d = math::detail;
  const T t = d::shifted(x);
  const T r = d::reduce_by(x, t - d::kMagic);
  const Mask q = reinterpret_cast<Mask>(t);
  const T sr = d::ksin(r), cr = d::kcos(r);
  const Mask odd = (q & 1) != 0;
  const T a = select(odd, cr, sr), b = select(odd, sr, cr);
  *s = select((q & 2) != 0, -a, a);
  *c = select(((q + 1) & 2) != 0, -b, b);
  const Mask far = mask_not(vabs(x) < d::kLimit);
  if (any(far)) {
    for (int l = 0; l < kLanes; ++l) {  // bound: kLanes
      if (far[l] == 0) continue;
      (*s)[l] = std::sin(x[l]);
      (*c)[l] = std::cos(x[l]);
    }
  }
}

// wrap_angle()'s reduction to [-pi, pi] without its range test, for T a double or a V: inside
// [-pi, pi] it returns x itself or, at +-pi, -+pi. The one definition of the reduction: the
// scalar wrap_angle, the lanes' and the Voronoi scan's distances (pks/predikcs.hpp) take it.
template <class T>
inline T wrap_reduce(T x) {
  constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52: round to nearest, no libm
  const T k = (x * (1.0 / kTwoPi) + kMagic) - kMagic;
  T r = x - k * kTwoPi;
  r = select(r > kPi, r - kTwoPi, r);
  r = select(r < -kPi, r + kTwoPi, r);
  return r;
}
// wrap_angle() per lane: the identity inside [-pi, pi], else its reduction. A double takes the
// branch (pks::wrap_angle is this one).
inline double wrap_angle(double x) {
  if (x >= -kPi && x <= kPi) return x;
  return wrap_reduce(x);
}
template <class T>
inline T wrap_angle(T x) {
  return select((x >= -kPi) & (x <= kPi), x, wrap_reduce(x));
}

// Eigen's fixed-size sums (products, norms, traces with EIGEN_DONT_VECTORIZE) add in halves:
// n terms are (the first n/2) + (the rest), recursively (tests/core/test_lanes.cpp checks this
// against Eigen). Halves<S, L>::of(a) sums a[S .. S+L) in that order.
template <int S, int L>
struct Halves {
  template <class T>
  static T of(const T* a) {
    return Halves<S, L / 2>::of(a) + Halves<S + L / 2, L - L / 2>::of(a);
  }
};
template <int S>
struct Halves<S, 1> {
  template <class T>
  static T of(const T* a) {
    return a[S];
  }
};
template <class T>
inline T sum3(T a0, T a1, T a2) {
  return a0 + (a1 + a2);
}

}  // namespace lanes
}  // namespace pks
