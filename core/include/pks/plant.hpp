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

// Sum of v_1..v_n for the discrete ramp v_i = v0 + s*i*a*d (until it reaches vc, then vc).
// m = number of full acceleration substeps before the target is reached.
inline double ramp_sum(double v0, double vc, double ad, long m, long n) {
  const double s = vc >= v0 ? 1.0 : -1.0;
  if (n <= m) {
    return static_cast<double>(n) * v0 + s * ad * 0.5 * static_cast<double>(n) * static_cast<double>(n + 1);
  }
  return static_cast<double>(m) * v0 + s * ad * 0.5 * static_cast<double>(m) * static_cast<double>(m + 1) +
         static_cast<double>(n - m) * vc;
}

// Velocity after n substeps of the ramp.
inline double ramp_velocity(double v0, double vc, double ad, long m, long n) {
  const double s = vc >= v0 ? 1.0 : -1.0;
  return n <= m ? v0 + s * ad * static_cast<double>(n) : vc;
}

}  // namespace plant_detail

// Number of substeps for a duration: round(duration / substep), at least 1.
inline long plant_substeps(double duration, double substep) {
  const long n = std::lround(duration / substep);
  return n < 1 ? 1 : n;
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

// Closed form of the same discrete model, O(N).
template <int N>
void plant_step_closed(const PlantLimits& L, const VecN<N>& qdot_cmd, double duration,
                       VecN<N>* q, VecN<N>* v) {
  using namespace plant_detail;
  const long n = plant_substeps(duration, L.substep);
  const double d = duration / static_cast<double>(n);
  const double ad = L.accel * d;
  for (int j = 0; j < N; ++j) {  // bound: N joints
    const double vc = clampd(qdot_cmd(j), -L.velocity[j], L.velocity[j]);
    const double v0 = (*v)(j);
    double qj = (*q)(j);
    // Full acceleration substeps before the target is within one substep's change. The
    // reference takes the final partial step exactly onto vc, which ramp_sum models as the
    // (m+1)-th value being vc.
    const double gap = std::fabs(vc - v0);
    // Truncation = floor for gap >= 0 (no libm call); compared in double first so that a huge
    // ratio (a wild measured velocity) never reaches an out-of-range integer conversion.
    const double md = gap / ad;
    long m = md >= static_cast<double>(n + 1) ? n + 1 : static_cast<long>(md);
    if (m > 0 && static_cast<double>(m) * ad >= gap) --m;  // exactly divisible: step m lands on vc
    if (m > n) m = n;
    // The velocity changes sign at most once; split the sum there so that each piece moves the
    // position monotonically (clamping a monotone piece once at its end is exact).
    long split = n;  // substeps in the first piece
    if (v0 != 0.0 && vc != 0.0 && ((v0 > 0.0) != (vc > 0.0))) {
      // i0: the first substep whose velocity has the other sign (or is zero); the first piece is
      // substeps 1 .. i0-1. During the ramp v_i = v0 + s*i*ad; substep m+1 lands on vc.
      const double r0 = std::fabs(v0) / ad;
      long i0 = r0 >= static_cast<double>(n + 1) ? n + 1 : static_cast<long>(r0);  // ceil, no libm
      if (static_cast<double>(i0) < r0) ++i0;
      if (i0 > m + 1) i0 = m + 1;
      split = i0 - 1 < n ? i0 - 1 : n;
    }
    const bool bounded = L.types[j] != JointType::kContinuous;
    qj += d * ramp_sum(v0, vc, ad, m, split);
    if (bounded) qj = clampd(qj, L.lower[j], L.upper[j]);
    if (split < n) {
      qj += d * (ramp_sum(v0, vc, ad, m, n) - ramp_sum(v0, vc, ad, m, split));
      if (bounded) qj = clampd(qj, L.lower[j], L.upper[j]);
    }
    if (!bounded) qj = wrap_angle(qj);
    (*q)(j) = qj;
    (*v)(j) = ramp_velocity(v0, vc, ad, m, n);
  }
}

}  // namespace pks
