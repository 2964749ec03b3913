// SPDX-License-Identifier: MIT
// The kinematic plant model T(s, qdot, dt) used inside rollouts and tree nodes (eq. 11):
// per-joint velocity clamp, acceleration-limited Euler substeps, positions clamped at bounded
// limits, continuous joints wrapped.
//
// Two implementations of the same discrete model:
//   step_substeps  the reference: n = round(duration / substep) explicit updates per joint,
//                  cost O(n * dof);
//   step_closed    the same sums in closed form, cost O(dof) whatever n is. It equals the
//                  reference up to rounding (tests/core/test_plant.cpp bounds the difference by
//                  1e-12 rad over 100,000 random states), because within one call the commanded velocity
//                  is constant, so the velocity ramps monotonically toward it and the position
//                  path has at most two monotone pieces; clamping a monotone piece at its end
//                  equals clamping it at every substep.
#pragma once

#include <cmath>

#include "pks/kinematics.hpp"

namespace pks {

struct PlantLimits {
  const double* lower;     // dof entries, -inf for continuous
  const double* upper;     // dof entries, +inf for continuous
  const double* velocity;  // dof entries, > 0
  const JointType* types;  // dof entries
  double accel;            // > 0
  double substep;          // > 0
};

namespace plant_detail {

inline double clampd(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

// Sum of v_1..v_n for the discrete ramp v_i = v0 + s*i*a*d (until it reaches vc, then vc), for
// T a double or a V (one lane per rollout; docs/design.md, "One definition for a double and for
// lanes"). m = number of full acceleration substeps before the target is reached; the counts are
// held in T (exact: they are far below 2^53).
template <class T>
[[gnu::always_inline]] inline T ramp_sum(T v0, T vc, double ad, T m, T n) {
  const T s = lanes::select(vc >= v0, lanes::splat<T>(1.0), lanes::splat<T>(-1.0));
  const T full = n * v0 + s * ad * 0.5 * n * (n + 1.0);
  const T part = m * v0 + s * ad * 0.5 * m * (m + 1.0) + (n - m) * vc;
  return lanes::select(n <= m, full, part);
}

// One joint of plant_step_closed for T a double or a V: the commanded velocity qc, the joint's
// limits, n substeps of d seconds (ad = accel * d); q and v updated in place. Every branch of the
// model is a select (a double's is a branch), the same operations for both.
template <class T>
[[gnu::always_inline]] inline void joint_step_closed(T qc, double vmax, double lower, double upper,
                                                     bool bounded, long n, double d, double ad,
                                                     T* q, T* v) {
  using M = decltype(T{} < T{});
  const T vc = lanes::select(qc < -vmax, lanes::splat<T>(-vmax),
                             lanes::select(qc > vmax, lanes::splat<T>(vmax), qc));
  const T v0 = *v;
  T qj = *q;
  const T nd = lanes::splat<T>(static_cast<double>(n));
  const T n1 = nd + 1.0;
  // Full acceleration substeps before the target is within one substep's change. The reference
  // takes the final partial step exactly onto vc, which ramp_sum models as the (m+1)-th value
  // being vc. Truncation = floor for gap >= 0 (no libm call); compared in double first so that a
  // huge ratio (a wild measured velocity) never reaches an out-of-range integer conversion.
  const T gap = lanes::vabs(vc - v0);
  const T md = gap / ad;
  T m = lanes::select(md >= n1, n1, lanes::vtrunc(lanes::select(md >= n1, lanes::splat<T>(0.0), md)));
  const M landed = (m > 0.0) & (m * ad >= gap);  // exactly divisible: step m lands on vc
  m = lanes::select(landed, m - 1.0, m);
  m = lanes::select(m > nd, nd, m);
  // The velocity changes sign at most once; split the sum there so that each piece moves the
  // position monotonically (clamping a monotone piece once at its end is exact). i0: the first
  // substep whose velocity has the other sign (or is zero); the first piece is substeps
  // 1 .. i0-1. During the ramp v_i = v0 + s*i*ad; substep m+1 lands on vc.
  // (Only computed where some lane flips, and the second piece only where some lane has one:
  // a double's branches, as the scalar code was, and 4 lanes'. With 8 lanes the branches go
  // either way unpredictably and both pieces are always computed: the AVX-512 search +3% in
  // seven alternated pairs (docs/benchmarks.md); at 4 lanes, always computing them (with the
  // joint loop unrolled too) measured 2-3% slower. The selects give each lane its value either
  // way.)
  constexpr bool kAlways = lanes::width<T>() >= 8;
  const M flips = (v0 != 0.0) & (vc != 0.0) & ((v0 > 0.0) ^ (vc > 0.0));
  T split = nd;  // substeps in the first piece
  if (kAlways || lanes::any(flips)) {
    const T r0 = lanes::vabs(v0) / ad;
    T i0 = lanes::select(r0 >= n1, n1, lanes::vtrunc(lanes::select(r0 >= n1, lanes::splat<T>(0.0), r0)));
    i0 = lanes::select(i0 < r0, i0 + 1.0, i0);  // ceil, no libm
    i0 = lanes::select(i0 > m + 1.0, m + 1.0, i0);
    split = lanes::select(flips, lanes::select(i0 - 1.0 < nd, i0 - 1.0, nd), nd);
  }
  const T lo = lanes::splat<T>(lower), hi = lanes::splat<T>(upper);
  const T rs_split = ramp_sum(v0, vc, ad, m, split);
  qj += d * rs_split;
  if (bounded) qj = lanes::select(qj < lo, lo, lanes::select(qj > hi, hi, qj));
  const M second = split < nd;
  if (kAlways || lanes::any(second)) {
    T q2 = qj + d * (ramp_sum(v0, vc, ad, m, nd) - rs_split);
    if (bounded) q2 = lanes::select(q2 < lo, lo, lanes::select(q2 > hi, hi, q2));
    qj = lanes::select(second, q2, qj);
  }
  if (!bounded) qj = lanes::wrap_angle(qj);
  const T s = lanes::select(vc >= v0, lanes::splat<T>(1.0), lanes::splat<T>(-1.0));
  *q = qj;
  *v = lanes::select(nd <= m, v0 + s * ad * nd, vc);
}

}  // namespace plant_detail

// Number of substeps for a duration: round(duration / substep), at least 1.
inline long plant_substeps(double duration, double substep) {
  const long n = std::lround(duration / substep);
  return n < 1 ? 1 : n;
}

// The substeps of one duration: n of them (plant_substeps), each d seconds long, with a velocity
// change of at most ad = accel * d. The same for every step of that duration, so a caller that
// steps many times (the search's rollouts) computes them once: their division and lround
// started every lane step's latency chain (docs/benchmarks.md).
struct PlantSubsteps {
  long n;
  double d, ad;
};
inline PlantSubsteps plant_substeps_of(const PlantLimits& L, double duration) {
  const long n = plant_substeps(duration, L.substep);
  const double d = duration / static_cast<double>(n);
  return PlantSubsteps{n, d, L.accel * d};
}

// Reference model. q, v are updated in place; qdot_cmd is the commanded velocity.
template <int N>
void plant_step_substeps(const PlantLimits& L, const VecN<N>& qdot_cmd, double duration,
                         VecN<N>* q, VecN<N>* v) {
  const long n = plant_substeps(duration, L.substep);
  const double d = duration / static_cast<double>(n);
  const double ad = L.accel * d;
  for (int j = 0; j < N; ++j) {  // bound: N joints
    const double vc = plant_detail::clampd(qdot_cmd(j), -L.velocity[j], L.velocity[j]);
    double qj = (*q)(j), vj = (*v)(j);
    for (long i = 0; i < n; ++i) {  // bound: n = round(duration / substep) substeps
      vj += plant_detail::clampd(vc - vj, -ad, ad);
      qj += vj * d;
      qj = plant_detail::clampd(qj, L.lower[j], L.upper[j]);
    }
    if (L.types[j] == JointType::kContinuous) qj = wrap_angle(qj);
    (*q)(j) = qj;
    (*v)(j) = vj;
  }
}

// Closed form of the same discrete model, O(N): plant_detail::joint_step_closed per joint (the
// rollout lanes' LaneOps::plant too), for a duration's substeps S (plant_substeps_of).
template <int N>
void plant_step_closed(const PlantLimits& L, const PlantSubsteps& S, const VecN<N>& qdot_cmd,
                       VecN<N>* q, VecN<N>* v) {
  for (int j = 0; j < N; ++j) {  // bound: N joints
    double qj = (*q)(j), vj = (*v)(j);
    plant_detail::joint_step_closed<double>(qdot_cmd(j), L.velocity[j], L.lower[j], L.upper[j],
                                            L.types[j] != JointType::kContinuous, S.n, S.d,
                                            S.ad, &qj, &vj);
    (*q)(j) = qj;
    (*v)(j) = vj;
  }
}
template <int N>
void plant_step_closed(const PlantLimits& L, const VecN<N>& qdot_cmd, double duration,
                       VecN<N>* q, VecN<N>* v) {
  plant_step_closed<N>(L, plant_substeps_of(L, duration), qdot_cmd, q, v);
}

}  // namespace pks
