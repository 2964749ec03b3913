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

#include "pks/math.hpp"

namespace pks {
namespace lanes {

constexpr int kLanes = 8;
typedef double V __attribute__((vector_size(8 * kLanes)));
typedef long long Mask __attribute__((vector_size(8 * kLanes)));  // all ones / all zeros per lane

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
template <class T = V>
inline T splat(double c) {
  T v;
  for (int l = 0; l < kLanes; ++l) v[l] = c;  // bound: kLanes
  return v;
}
template <class T>
inline T select(Mask m, T a, T b) {
  return m ? a : b;
}
template <class T>
inline T vabs(T x) {  // fabs: clears the sign bit (exact)
  return reinterpret_cast<T>(reinterpret_cast<Mask>(x) & (Mask{} + 0x7fffffffffffffffLL));
}
template <class T>
inline T vsqrt(T x) {  // IEEE sqrt per lane (one vsqrtpd where the target has it)
  T r;
  for (int l = 0; l < kLanes; ++l) r[l] = std::sqrt(x[l]);  // bound: kLanes
  return r;
}
template <class T>
inline T vtrunc(T x) {  // static_cast<long>(x) back to double, for |x| < 2^63
  return __builtin_convertvector(__builtin_convertvector(x, Mask), T);
}
template <class T>
inline T vatan2(T y, T x) {  // math::atan2 per lane (branchy: kept scalar)
  T r;
  for (int l = 0; l < kLanes; ++l) r[l] = math::atan2(y[l], x[l]);  // bound: kLanes
  return r;
}
template <class T>
inline void vsincos(T x, T* s, T* c) {  // math::sincos per lane, through sincos_n
  double xs[kLanes], ss[kLanes], cs[kLanes];
  store(xs, x);
  math::sincos_n<kLanes>(xs, ss, cs);
  *s = load<T>(ss);
  *c = load<T>(cs);
}
// Lanes where the mask is set, as bits (lane l = bit l).
inline unsigned bits(Mask m) {
  unsigned b = 0;
  for (int l = 0; l < kLanes; ++l) b |= (m[l] != 0 ? 1u : 0u) << l;  // bound: kLanes
  return b;
}

// wrap_angle() per lane: the identity inside [-pi, pi], else its reduction.
template <class T>
inline T wrap_angle(T x) {
  constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52, as pks::wrap_angle
  const Mask inside = (x >= -kPi) & (x <= kPi);
  const T k = (x * (1.0 / kTwoPi) + kMagic) - kMagic;
  T r = x - k * kTwoPi;
  r = select(r > kPi, r - kTwoPi, r);
  r = select(r < -kPi, r + kTwoPi, r);
  return select(inside, x, r);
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
