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

// The joints j0 .. j0+K-1 of plant_step_closed for T a double or a V: their commanded
// velocities qc[0 .. K), the limits P (entries j0 .. j0+K-1), n substeps of d seconds (ad =
// accel * d); q[0 .. K) and v[0 .. K) updated in place (qc is read before any is written, so it
// may be either). Every branch of the model is a select (a double's is a branch), the same
// operations for both. The joints are computed stage by stage, each stage for every joint
// before the next: a joint's model is one long chain (two divisions, a truncation, the ramp
// sums, the clamps), and with the joints one after another the out-of-order core held only
// about one joint's chain at a time (docs/benchmarks.md, "The plant's joints side by side").
// Each joint's values are the same operations either way.
template <class T, int K>
[[gnu::always_inline]] inline void joints_step_closed(const T* qc, const PlantLimits& P, int j0,
                                                      long n, double d, double ad, T* q, T* v) {
  using M = decltype(T{} < T{});
  const T nd = lanes::splat<T>(static_cast<double>(n));
  const T n1 = nd + 1.0;
  T vc[K], gap[K], md[K];
  for (int k = 0; k < K; ++k) {  // bound: K joints
    const double vmax = P.velocity[j0 + k];
    vc[k] = lanes::select(qc[k] < -vmax, lanes::splat<T>(-vmax),
                          lanes::select(qc[k] > vmax, lanes::splat<T>(vmax), qc[k]));
    gap[k] = lanes::vabs(vc[k] - v[k]);
    md[k] = gap[k] / ad;
  }
  // Full acceleration substeps before the target is within one substep's change. The reference
  // takes the final partial step exactly onto vc, which ramp_sum models as the (m+1)-th value
  // being vc. Truncation = floor for gap >= 0 (no libm call); compared in double first so that a
  // huge ratio (a wild measured velocity) never reaches an out-of-range integer conversion.
  T m[K];
  for (int k = 0; k < K; ++k) {  // bound: K joints
    T mk = lanes::select(md[k] >= n1, n1,
                         lanes::vtrunc(lanes::select(md[k] >= n1, lanes::splat<T>(0.0), md[k])));
    const M landed = (mk > 0.0) & (mk * ad >= gap[k]);  // exactly divisible: step m lands on vc
    mk = lanes::select(landed, mk - 1.0, mk);
    m[k] = lanes::select(mk > nd, nd, mk);
  }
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
  M flips[K];
  T r0[K], split[K];
  for (int k = 0; k < K; ++k) {  // bound: K joints
    flips[k] = (v[k] != 0.0) & (vc[k] != 0.0) & ((v[k] > 0.0) ^ (vc[k] > 0.0));
    if (kAlways || lanes::any(flips[k])) r0[k] = lanes::vabs(v[k]) / ad;
  }
  for (int k = 0; k < K; ++k) {  // bound: K joints
    split[k] = nd;  // substeps in the first piece
    if (kAlways || lanes::any(flips[k])) {
      T i0 = lanes::select(r0[k] >= n1, n1,
                           lanes::vtrunc(lanes::select(r0[k] >= n1, lanes::splat<T>(0.0), r0[k])));
      i0 = lanes::select(i0 < r0[k], i0 + 1.0, i0);  // ceil, no libm
      i0 = lanes::select(i0 > m[k] + 1.0, m[k] + 1.0, i0);
      split[k] = lanes::select(flips[k], lanes::select(i0 - 1.0 < nd, i0 - 1.0, nd), nd);
    }
  }
  for (int k = 0; k < K; ++k) {  // bound: K joints
    const bool bounded = P.types[j0 + k] != JointType::kContinuous;
    const T v0 = v[k];
    T qj = q[k];
    const T lo = lanes::splat<T>(P.lower[j0 + k]), hi = lanes::splat<T>(P.upper[j0 + k]);
    const T rs_split = ramp_sum(v0, vc[k], ad, m[k], split[k]);
    qj += d * rs_split;
    if (bounded) qj = lanes::select(qj < lo, lo, lanes::select(qj > hi, hi, qj));
    const M second = split[k] < nd;
    if (kAlways || lanes::any(second)) {
      T q2 = qj + d * (ramp_sum(v0, vc[k], ad, m[k], nd) - rs_split);
      if (bounded) q2 = lanes::select(q2 < lo, lo, lanes::select(q2 > hi, hi, q2));
      qj = lanes::select(second, q2, qj);
    }
    if (!bounded) qj = lanes::wrap_angle(qj);
    const T s = lanes::select(vc[k] >= v0, lanes::splat<T>(1.0), lanes::splat<T>(-1.0));
    q[k] = qj;
    v[k] = lanes::select(nd <= m[k], v0 + s * ad * nd, vc[k]);
  }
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

// Closed form of the same discrete model, O(N): plant_detail::joints_step_closed (the
// rollout lanes' LaneOps::plant too), for a duration's substeps S (plant_substeps_of).
template <int N>
void plant_step_closed(const PlantLimits& L, const PlantSubsteps& S, const VecN<N>& qdot_cmd,
                       VecN<N>* q, VecN<N>* v) {
  // All joints side by side where the core runs out of order (x86-64, AArch64; docs/
  // benchmarks.md, "The plant's joints side by side"); one joint at a time on an in-order core
  // (the Cortex-M7), where the side-by-side form's stages cost instructions and gain nothing
  // (make embedded).
  constexpr int K = lanes::kAvailable ? N : 1;
  for (int j0 = 0; j0 < N; j0 += K) {  // bound: N / K
    plant_detail::joints_step_closed<double, K>(qdot_cmd.data() + j0, L, j0, S.n, S.d, S.ad,
                                                q->data() + j0, v->data() + j0);
  }
}
template <int N>
void plant_step_closed(const PlantLimits& L, const VecN<N>& qdot_cmd, double duration,
                       VecN<N>* q, VecN<N>* v) {
  plant_step_closed<N>(L, plant_substeps_of(L, duration), qdot_cmd, q, v);
}

}  // namespace pks
