// SPDX-License-Identifier: MIT
// The constraint-aware executor: Saturation in the Null Space (SNS) of Flacco, De Luca and
// Khatib ("Control of Redundant Robots Under Hard Joint Constraints: Saturation in the Null
// Space", IEEE T-RO 31(3), 2015, Algorithm 1 "SNS for a single task"; first in "Motion Control
// of Redundant Robots under Joint Constraints: Saturation in the Null Space", ICRA 2012).
//
// Given the cycle's Jacobian J, the law's damping lambda^2, the operator's twist u, the law's
// nullspace joint velocity z (eq. 10's (I - J^+ J) z, PrediKCT's candidate minus its task part,
// gradient projection's k (I - J^+ J) grad m; zero for min-norm and damped least squares) and
// one box [lo_j, hi_j] per joint, it returns a joint velocity
//
//   qdot = qdot_N + (J W)^+ (s u - J qdot_N) + c (W z - (J W)^+ J W z)        (T-RO eq. 29 form)
//
// where W is the 0/1 diagonal of the joints still free, qdot_N holds the saturated joints at
// the bound they hit (zero on free joints), s in [0, 1] is the task scale (the twist's direction
// is kept: J qdot = s u exactly when lambda = 0) and c in [0, 1] the share of the nullspace term
// kept. (J W)^+ = W J^T (J W J^T + lambda^2 I)^-1: the cycle's PseudoInverse factored on J with
// the saturated joints' columns zeroed (one definition of the solver: kinematics.hpp).
//
// Algorithm (each iteration one factorization, three solves):
//   1. W = I, qdot_N = 0. With the current W: a = (J W)^+ u, b0 = qdot_N - (J W)^+ J qdot_N,
//      pz = W z - (J W)^+ J W z, so qdot(s, c) = b0 + s a + c pz.
//   2. If b0 + a + pz is inside every box: done (s = 1, c = 1).
//   3. Else note the largest task scale s_W with which b0 + s a fits the boxes (the "task
//      scaling factor" of T-RO Algorithm 1, over free joints; its interval form accepts boxes
//      that need not contain 0, such as the acceleration box); keep the best (s_W, W, qdot_N).
//   4. Saturate the most critical joint (the one whose box the law leaves first as s grows, or,
//      with the nullspace term, the worst violation): W_jj = 0, qdot_N_j = the bound crossed.
//   5. Repeat from 1 while at least 6 joints are free (J W has full row rank only then) and
//      fewer than max_iterations factorizations were made.
//   6. No iteration fitted the full law: take the best W found, its largest task scale s*, and
//      the largest c in [0, 1] that keeps b0 + s* a + c pz inside the boxes (the nullspace term
//      on top of the task, in what is left).
// For one degree of redundancy (N = 7, a 6-dimensional task) without damping, the set of
// solutions of J qdot = s u is the plane s a0 + t n (a0 = J^+ u, n spanning the nullspace), and
// the maximal scale lies on a line where one joint sits at a bound; Algorithm 1 visits only the
// lines of its greedy choices, so when s* < 1 a last pass (refine_one_redundancy) checks every
// joint's bound line in closed form (O(N^2), no factorization): what T-RO 2015's optimal SNS
// obtains with its Lagrange multipliers, here by enumeration.
//
// Bounds: at most min(max_iterations, N - 5) factorizations (N - 5 = 2 for N = 7: with one
// joint saturated six remain, with two the task loses rank), plus N nullspace projections
// for the refinement's nullspace vector; each loop below states its own bound.
// No allocation, no exception; the scratch lives in the caller's state (its size is most of a
// kilobyte: the stack budget of docs/embedded.md).
#pragma once

#include <cmath>

#include "pks/chain.hpp"
#include "pks/kinematics.hpp"
#include "pks/plant.hpp"

namespace pks {

// A saturation set whose J W J^T has pivots below this fraction of the largest is treated as
// rank-deficient (cond(J W) beyond ~1e4: the solves' residual would exceed ~1e-9 of the twist).
constexpr double kRankPivotRatio = 1e-8;
// Below this pivot ratio a saturated set's solves are refined once (above it, the normal
// equations keep J qdot = s u to ~1e-12 of the twist without).
constexpr double kRefinePivotRatio = 1e-2;
// rad/s (m/s): how far past a box the law may be and still count as inside (then clamped).
constexpr double kBoxTolerance = 1e-12;

struct ExecutorResult {
  double scale = 1.0;       // s, the share of the twist executed (direction kept)
  double null_scale = 1.0;  // c, the share of the nullspace term kept
  int saturated = 0;        // joints held at a bound in the output
  int factorizations = 0;   // weighted solves made (cost)
  bool feasible = true;     // false: no scale s >= 0 fits the boxes (the caller falls back)
  bool bent = false;        // bend_toward_twist chose a bent candidate (J qdot not along u)
};

template <int N>
struct ExecutorScratch {
  PseudoInverse<N> P;  // factored on J W
  Jacobian<N> JW;      // the servo rules' Jacobian one step ahead (Controller::servo_scale)
  // execute_in_boxes's second attempt (in the state, not on the stack: docs/embedded.md).
  double shifted_lo[N], shifted_hi[N];
  VecN<N> alt;
  VecN<N> bend, bend_best;  // bend_toward_twist's candidates and their J x
  Vec6 bend_J, bend_J_best;
};

namespace executor_detail {

// The interval of s in [0, 1] for which b + s a lies in [lo, hi]; returns false when empty.
inline bool scale_interval(double b, double a, double lo, double hi, double* smin, double* smax) {
  double s0 = 0.0, s1 = 1.0;
  if (a > 0.0) {
    const double up = (hi - b) / a, dn = (lo - b) / a;
    if (up < s1) s1 = up;
    if (dn > s0) s0 = dn;
  } else if (a < 0.0) {
    const double up = (lo - b) / a, dn = (hi - b) / a;
    if (up < s1) s1 = up;
    if (dn > s0) s0 = dn;
  } else if (!(b >= lo && b <= hi)) {
    s1 = -1.0;  // never inside
  }
  *smin = s0;
  *smax = s1;
  return s0 <= s1;
}

// The largest c in [0, 1] with base + c d inside [lo, hi] for every joint where d != 0 (base is
// inside already).
template <int N>
double largest_share(const VecN<N>& base, const VecN<N>& d, const double* lo, const double* hi) {
  double c = 1.0;
  for (int j = 0; j < N; ++j) {  // bound: N joints
    double r = 1.0;
    if (d(j) > 0.0) r = (hi[j] - base(j)) / d(j);
    else if (d(j) < 0.0) r = (lo[j] - base(j)) / d(j);
    if (r < c) c = r;
  }
  return c > 0.0 ? c : 0.0;
}

}  // namespace executor_detail

// Largest s in [0, 1] with some t such that lo <= s a0 + t n <= hi (the exact maximal scale for
// one degree of redundancy), given a0 = J^+ u and a nullspace vector n; writes s a0 + t n.
// Closed form over the 2N lines "joint k at a bound" (each line: one unknown eliminated, then an
// interval in s over the other joints) and the line t = 0. Returns -1 when nothing fits.
// Cost: (2N + 1) x N interval tests, no factorization.
template <int N>
double refine_one_redundancy(const VecN<N>& a0, const VecN<N>& n, const double* lo,
                             const double* hi, VecN<N>* best_qdot) {
  double best = -1.0;
  for (int line = 0; line <= 2 * N; ++line) {  // bound: 2N + 1 lines
    // qdot(s) = p + s d on this line.
    VecN<N> p, d;
    if (line == 2 * N) {
      p.setZero();
      d = a0;
    } else {
      const int k = line / 2;
      const double bound = (line % 2) ? hi[k] : lo[k];
      if (!(std::fabs(n(k)) > 1e-9 * n.cwiseAbs().maxCoeff())) continue;
      // s a0_k + t n_k = bound  ->  t = (bound - s a0_k) / n_k
      p = (bound / n(k)) * n;
      d = a0 - (a0(k) / n(k)) * n;
      p(k) = bound;
      d(k) = 0.0;
    }
    double s0 = 0.0, s1 = 1.0;
    bool ok = true;
    for (int j = 0; j < N && ok; ++j) {  // bound: N joints
      double a = 0.0, b = -1.0;
      ok = executor_detail::scale_interval(p(j), d(j), lo[j], hi[j], &a, &b);
      if (a > s0) s0 = a;
      if (b < s1) s1 = b;
      ok = ok && s0 <= s1;
    }
    if (ok && s1 > best) {
      best = s1;
      *best_qdot = p + s1 * d;
    }
  }
  return best;
}

// The executor (see the top of this file). P0 is the cycle's factorization of J J^T + lambda^2 I
// (the law's own: lambda^2 the cycle's Nakamura-Hanafusa damping, or the damped baseline's),
// task = P0.solve(u) the law's task part and z its nullspace term (in the nullspace of J: the
// first iteration, W = I, reuses all three, so an output that needs no saturation is the law's
// own, bit for bit, and costs no factorization); max_iterations >= 1. Writes qdot, always
// inside the boxes when the result is feasible (clamped there against rounding); when
// infeasible (boxes that exclude every scaled solution, possible only if some box excludes 0),
// qdot is the best attempt and the caller decides. refine = false leaves out the closed-form
// last pass (Algorithm 1 alone; the tests measure what the pass adds).
template <int N>
ExecutorResult sns_execute(const PseudoInverse<N>& P0, const Vec6& u, const VecN<N>& task,
                           const VecN<N>& z, const double* lo_box, const double* hi_box,
                           int max_iterations, ExecutorScratch<N>* scratch, VecN<N>* qdot,
                           bool refine = true) {
  using executor_detail::scale_interval;
  ExecutorResult res;
  const Jacobian<N>& J = P0.jacobian();
  const double damping2 = P0.damping2();
  // The boxes widened by kBoxTolerance: a joint held at a bound whose law velocity is a
  // rounding error past it (1e-17 rad/s) must not force the task scale to 0. The output is
  // clamped to the exact boxes at the end, which moves it by at most the tolerance.
  double lo[N], hi[N];
  for (int j = 0; j < N; ++j) {  // bound: N joints
    lo[j] = lo_box[j] - kBoxTolerance;
    hi[j] = hi_box[j] + kBoxTolerance;
  }
  PseudoInverse<N>& P = scratch->P;  // factored on J W (P.jacobian() is J W)
  const bool has_null = !z.isZero(0.0);

  bool free_[N];
  VecN<N> qN, Wz;  // qdot_N and W z: set when the first joint saturates
  for (int j = 0; j < N; ++j) free_[j] = true;  // bound: N joints
  int nfree = N;
  VecN<N> zero;  // b0 of the first iteration (W = I, qdot_N = 0)
  zero.setZero();

  // The iterations' a, b0 and pz: the first one's are the law's own (task, zero, z), read in
  // place; each later one writes the set of these two that does not hold the best (no copies:
  // on the target each vector copy or zeroing was an out-of-line call).
  VecN<N> set_a[2], set_b[2], set_pz[2];
  // The best task-only solution found: b0 + s a, with its nullspace term pz (set with best_s;
  // not read while best_s < 0).
  double best_s = -1.0;
  int best_sat = 0;
  const VecN<N>* best_a = &zero;
  const VecN<N>* best_b = &zero;
  const VecN<N>* best_pz = &zero;
  int best_set = -1;  // which of set_a/b/pz holds the best (-1: none)
  VecN<N> n0;         // a nullspace vector of J (W = I), when have_n0
  bool have_n0 = false;
  const bool exact = damping2 == 0.0;

  const int iters = max_iterations < N - 5 ? max_iterations : N - 5;
  for (int it = 0; it < iters; ++it) {  // bound: min(max_iterations, N - 5), 2 for N = 7
    const VecN<N>* pa = &task;  // W = I: the law's own parts
    const VecN<N>* pb = &zero;
    const VecN<N>* ppz = &z;
    int set = -1;
    if (it > 0) {
      // J W lost rank (or nearly: the solves would lose the digits J qdot = s u needs): keep
      // the best found, as T-RO Algorithm 1 does at rank(J W) < m.
      if (!P.factor_columns(J, free_, damping2) || P.pivot_ratio() < kRankPivotRatio) break;
      ++res.factorizations;
      // Undamped and ill-conditioned (pivots below kRefinePivotRatio of the largest), each
      // solve is refined once: J qdot = s u to ~1e-15 relative, not cond(J W)^2 eps. Refining
      // only the output would not do: the joint that limits s sits at its bound, and the
      // output's correction would be clamped away there.
      const bool fine = exact && P.pivot_ratio() < kRefinePivotRatio;
      set = best_set == 0 ? 1 : 0;
      VecN<N>& sa = set_a[set];
      VecN<N>& sb = set_b[set];
      VecN<N>& spz = set_pz[set];
      sa = fine ? P.solve_refined(u) : P.solve(u);
      const Vec6 JqN = jacobian_times<N>(J, qN);
      sb = qN - (fine ? P.solve_refined(JqN) : P.solve(JqN));
      if (has_null) {
        spz = P.project_nullspace(Wz);
        if (fine) spz -= P.solve(jacobian_times<N>(P.jacobian(), spz));
      } else {
        spz.setZero();
      }
      pa = &sa;
      pb = &sb;
      ppz = &spz;
    }
    const VecN<N>& a = *pa;
    const VecN<N>& b0 = *pb;
    const VecN<N>& pz = *ppz;
    // The full law at s = 1, c = 1, and the task alone at its largest scale.
    int worst = -1;
    double worst_key = 2.0;
    double s_task = 1.0, smin_task = 0.0;
    bool task_ok = true;
    for (int j = 0; j < N; ++j) {  // bound: N joints
      if (!free_[j]) continue;
      double lo_s, hi_s;
      if (scale_interval(b0(j), a(j), lo[j], hi[j], &lo_s, &hi_s)) {
        if (hi_s < s_task) s_task = hi_s;
        if (lo_s > smin_task) smin_task = lo_s;
      } else {
        task_ok = false;
        hi_s = -1.0;
      }
      const double v = b0(j) + a(j) + pz(j);
      if (v > hi[j] || v < lo[j]) {
        // Most critical: without the nullspace term, the joint whose box the task leaves
        // first as s grows; with it, the largest violation relative to the box.
        double key = hi_s;
        if (has_null) {
          const double width = hi[j] - lo[j] > 1e-12 ? hi[j] - lo[j] : 1e-12;
          key = -(v > hi[j] ? v - hi[j] : lo[j] - v) / width;
        }
        if (key < worst_key) {
          worst_key = key;
          worst = j;
        }
      }
    }
    task_ok = task_ok && smin_task <= s_task;
    if (task_ok && s_task > best_s) {
      best_s = s_task;
      best_a = pa;
      best_b = pb;
      best_pz = ppz;
      best_set = set;
      best_sat = N - nfree;
    }
    if (worst < 0) {  // the full law fits: s = 1, c = 1
      *qdot = b0 + a + pz;
      res.scale = 1.0;
      res.null_scale = 1.0;
      res.saturated = N - nfree;
      for (int j = 0; j < N; ++j)  // bound: N joints (tolerance and rounding only)
        (*qdot)(j) = (*qdot)(j) > hi_box[j] ? hi_box[j]
                                            : ((*qdot)(j) < lo_box[j] ? lo_box[j] : (*qdot)(j));
      return res;
    }
    if (it == 0 && refine && !has_null && exact && N == 7) {
      // A nullspace vector of J (W = I) for the last pass, made only when a joint saturates:
      // the projection of a unit vector, n_k n / |n|^2, first of the critical joint's (which
      // moves in the nullspace, or saturating it would not help), then of the others until
      // |n_k| >= 0.3 |n| (some k has |n_k| >= |n| / sqrt(7)); projected once more, so that
      // J n = 0 to rounding even where J J^T is ill-conditioned (t n may be large).
      for (int k = 0; k < N && !have_n0; ++k) {  // bound: N
        const int e = k == 0 ? worst : (k <= worst ? k - 1 : k);
        n0 = P0.project_nullspace(VecN<N>::Unit(e));
        have_n0 = n0.squaredNorm() > 0.09;
      }
      if (have_n0) n0 = P0.project_nullspace(n0);
    }
    const double v = b0(worst) + a(worst) + pz(worst);
    if (it == 0) {
      qN = zero;  // (a copy: cheaper than a second zeroing on the target)
      Wz = z;
    }
    qN(worst) = v > hi[worst] ? hi[worst] : lo[worst];
    free_[worst] = false;  // J W: J with the saturated joints' columns zeroed
    Wz(worst) = 0.0;
    if (--nfree < 6) break;  // J W has rank < 6 from here: scale the task instead
  }

  VecN<N> out;
  double s = best_s;
  double c = 0.0;
  if (best_s >= 0.0) {
    out = *best_b + best_s * *best_a;
    res.saturated = best_sat;
  } else {
    out.setZero();
  }
  // One degree of redundancy, undamped: the exact maximal scale (Algorithm 1's greedy choice
  // can miss it). Only used when it is strictly better.
  if (refine && best_s < 1.0 && have_n0 && !has_null) {
    VecN<N> q_ref;
    // a0 = J^+ u: the law's task part, refined once (as the saturated sets' solves are).
    const VecN<N> a0 = task + P0.solve(u - jacobian_times<N>(J, task));
    const double s_ref = refine_one_redundancy<N>(a0, n0, lo, hi, &q_ref);
    if (s_ref > best_s + 1e-12) {
      s = s_ref;
      out = q_ref;
      best_pz = &zero;
      int sat = 0;
      for (int j = 0; j < N; ++j)  // bound: N joints
        if (out(j) >= hi_box[j] || out(j) <= lo_box[j]) ++sat;
      res.saturated = sat;
    }
  }
  if (s < 0.0) {
    res.feasible = false;
    res.scale = 0.0;
    res.null_scale = 0.0;
    *qdot = out;
    return res;
  }
  if (has_null) {
    c = executor_detail::largest_share<N>(out, *best_pz, lo, hi);
    out += c * *best_pz;
  }
  for (int j = 0; j < N; ++j)  // bound: N joints (tolerance and rounding only)
    out(j) = out(j) > hi_box[j] ? hi_box[j] : (out(j) < lo_box[j] ? lo_box[j] : out(j));
  *qdot = out;
  res.scale = s;
  res.null_scale = has_null ? c : 1.0;
  return res;
}

// The same from J alone (tests, and callers without a factorization at hand): factors
// J J^T + damping2 I and solves for the task part on the stack. z must be in the nullspace of J
// (e.g. a PseudoInverse's project_nullspace). Cost: one more factorization and solve.
template <int N>
ExecutorResult sns_execute(const Jacobian<N>& J, double damping2, const Vec6& u,
                           const VecN<N>& z, const double* lo, const double* hi,
                           int max_iterations, ExecutorScratch<N>* scratch, VecN<N>* qdot,
                           bool refine = true) {
  PseudoInverse<N> P0;
  P0.factor(J, damping2);
  return sns_execute<N>(P0, u, P0.solve(u), z, lo, hi, max_iterations, scratch, qdot, refine);
}

// Joint j's safety box for a velocity held `period` s from q: the velocity limit, and the
// position limit reached in one period (outside the range, only motion back). Always contains
// 0. The fast path (period = the control period) and the rollouts that step the executor
// (period = their step) use this one definition.
template <int N>
void safety_box(const Chain<N>& chain, const VecN<N>& q, int j, double period, double* lo,
                double* hi, bool* outside) {
  *lo = -chain.velocity()[j];
  *hi = chain.velocity()[j];
  *outside = false;
  if (!chain.bounded(j)) return;
  const double plo = (chain.lower()[j] - q(j)) / period;
  const double phi = (chain.upper()[j] - q(j)) / period;
  *outside = plo > 0.0 || phi < 0.0;
  *hi = plant_detail::clampd(phi > 0.0 ? phi : 0.0, 0.0, *hi);
  *lo = plant_detail::clampd(plo < 0.0 ? plo : 0.0, *lo, 0.0);
  // (upper - q) / T * T can round one ulp past upper - q: step the bound inward until
  // q + bound * T stays inside (at most a few ulp; bound: 8 steps).
  for (int i = 0; i < 8 && *hi > 0.0 && q(j) + *hi * period > chain.upper()[j]; ++i)
    *hi = std::nextafter(*hi, 0.0);
  for (int i = 0; i < 8 && *lo < 0.0 && q(j) + *lo * period < chain.lower()[j]; ++i)
    *lo = std::nextafter(*lo, 0.0);
}

// Joint j's box for one cycle: its safety box [safe_lo, safe_hi] intersected with the
// acceleration box last +- dv, or the safety box alone where that is empty.
[[gnu::always_inline]] inline void joint_box(double safe_lo, double safe_hi, double last, double dv,
                                             double* lo, double* hi) {
  const double alo = last - dv, ahi = last + dv;
  *lo = safe_lo > alo ? safe_lo : alo;
  *hi = safe_hi < ahi ? safe_hi : ahi;
  if (!(*lo <= *hi)) {
    *lo = safe_lo;
    *hi = safe_hi;
  }
}

// x clamped joint by joint to joint_box; returns whether some joint is held at a bound of its
// safety box (a velocity or position limit, not only the acceleration box). O(N).
template <int N>
bool clamp_to_joint_boxes(const double* safe_lo, const double* safe_hi, const VecN<N>& last,
                          double dv, VecN<N>* x) {
  bool at_safety = false;
  for (int j = 0; j < N; ++j) {  // bound: N joints
    double lo, hi;
    joint_box(safe_lo[j], safe_hi[j], last(j), dv, &lo, &hi);
    if ((*x)(j) >= hi) {
      (*x)(j) = hi;
      at_safety = at_safety || hi == safe_hi[j];
    } else if ((*x)(j) <= lo) {
      (*x)(j) = lo;
      at_safety = at_safety || lo == safe_lo[j];
    }
  }
  return at_safety;
}

// The bend (Params::sns_bend_steps > 0; not in SNS): when the executor had to scale the twist,
// the law's output `law` clamped joint by joint to the cycle's boxes (joint_box), and
// steps - 1 Gauss-Newton steps from it (x + P.solve(u - J x), each clamped), are candidates
// beside the executor's qdot, each only if no joint of it is held at a bound of its safety box
// (only the acceleration boxes bend the twist); qdot becomes the one whose J qdot is nearest
// u (P's J and u as the law has them: weighted when the law is), every vector judged as the
// drive realizes it (clamped to the boxes). A candidate keeps every joint in its box but not the twist's
// direction: in the short transients where the acceleration boxes bind, a direction bent a
// little follows the twist better than the whole twist scaled down (docs/algorithms.md, "The
// bend"). When one is chosen, r->bent is set and r->scale becomes the share of u along J qdot,
// in [0, 1]. Cost: at most steps + 1 clamps, steps + 1 products J x and steps - 1 solves; a
// lone candidate held at a safety bound costs its clamp alone.
template <int N>
void bend_toward_twist(const PseudoInverse<N>& P, const Vec6& u, const VecN<N>& law,
                       const double* safe_lo, const double* safe_hi, const VecN<N>& last,
                       double dv, int steps, ExecutorScratch<N>* scratch, VecN<N>* qdot,
                       ExecutorResult* r) {
  const Jacobian<N>& J = P.jacobian();
  VecN<N>& c = scratch->bend;
  VecN<N>& best = scratch->bend_best;
  Vec6& Jc = scratch->bend_J;
  Vec6& Jbest = scratch->bend_J_best;
  double e_best = 0.0;
  bool judged = false, bent = false;
  c = law;
  for (int k = 0; k < steps; ++k) {  // bound: steps (Params: at most 8)
    if (k > 0) c += P.solve(u - Jc);  // (Jc: the last candidate's)
    const bool at_safety = clamp_to_joint_boxes<N>(safe_lo, safe_hi, last, dv, &c);
    // Only acceleration transients are bent: at a velocity or position limit SNS's direction
    // is the point (a clamped joint's share of the motion would go elsewhere). The last such
    // candidate needs no J x (nothing steps from it).
    if (at_safety && k + 1 == steps) break;
    jacobian_times<N, double>(J.data(), c.data(), Jc.data());
    if (at_safety) continue;
    if (!judged) {
      // Every vector is judged by what the drive makes of it within the period: its clamp to
      // the joint boxes (qdot itself, unless the boxes were widened to reach 0). Computed at
      // the first candidate that may compete (best and Jbest as scratch until one wins).
      best = *qdot;
      (void)clamp_to_joint_boxes<N>(safe_lo, safe_hi, last, dv, &best);
      jacobian_times<N, double>(J.data(), best.data(), Jbest.data());
      e_best = (Jbest - u).squaredNorm();
      judged = true;
    }
    const double e = (Jc - u).squaredNorm();
    if (e < e_best) {
      e_best = e;
      best = c;
      Jbest = Jc;
      bent = true;
    }
  }
  if (!bent) return;
  *qdot = best;
  r->bent = true;
  const double uu = u.squaredNorm();
  const double along = uu > 0.0 ? Jbest.dot(u) / uu : 1.0;
  r->scale = along < 0.0 ? 0.0 : (along > 1.0 ? 1.0 : along);
}

// The executor on a law's task part J^+ u and nullspace part, within each joint's safety box
// [safe_lo, safe_hi] intersected with the acceleration box last +- dv (the safety box alone
// for a joint where that is empty; each widened to reach 0 when no scale fits them). P is the
// factorization the task part used (its damping is the law's). Always returns a feasible
// result inside the safety boxes. The fast path (Controller::execute) and the rollouts that
// step the executor (PrediKCS::step_once) call this one definition. bend_steps > 0: then
// bend_toward_twist when the twist was scaled.
// Cost: at most three sns_execute calls (and the bend's).
template <int N>
ExecutorResult execute_in_boxes(const PseudoInverse<N>& P, const Vec6& u, const VecN<N>& task,
                                const VecN<N>& null, const double* safe_lo,
                                const double* safe_hi, const VecN<N>& last, double dv,
                                int max_iterations, int bend_steps, ExecutorScratch<N>* scratch,
                                VecN<N>* qdot) {
  double lo[N], hi[N];
  for (int j = 0; j < N; ++j)  // bound: N joints
    joint_box(safe_lo[j], safe_hi[j], last(j), dv, &lo[j], &hi[j]);
  // No scale of the law's own task part fits the acceleration boxes (the arm moves too fast to
  // follow the twist at any scale, or to stop, within one period): go to the widened boxes
  // below at once, rather than after a run that saturates joints in boxes it cannot meet.
  // O(N).
  double s0 = 0.0, s1 = 1.0;
  for (int j = 0; j < N && s0 <= s1; ++j) {  // bound: N joints
    double a = 0.0, b = -1.0;
    (void)executor_detail::scale_interval(0.0, task(j), lo[j] - kBoxTolerance,
                                          hi[j] + kBoxTolerance, &a, &b);
    s0 = a > s0 ? a : s0;
    s1 = b < s1 ? b : s1;
  }
  ExecutorResult r;
  r.feasible = false;
  if (s0 <= s1) r = sns_execute<N>(P, u, task, null, lo, hi, max_iterations, scratch, qdot);
  if (!r.feasible) {
    // The acceleration boxes exclude every scaled solution: each box is widened to reach 0, so
    // that a joint may brake harder than the limit (the drive's own limit then acts) and the
    // twist is scaled down as little as that allows. These boxes contain 0: always feasible.
    for (int j = 0; j < N; ++j) {  // bound: N joints
      lo[j] = lo[j] < 0.0 ? lo[j] : 0.0;
      hi[j] = hi[j] > 0.0 ? hi[j] : 0.0;
      lo[j] = lo[j] > safe_lo[j] ? lo[j] : safe_lo[j];
      hi[j] = hi[j] < safe_hi[j] ? hi[j] : safe_hi[j];
    }
    r = sns_execute<N>(P, u, task, null, lo, hi, max_iterations, scratch, qdot);
  }
  if (!r.feasible) {  // cannot happen (the safety boxes contain 0), but stay safe
    qdot->setZero();
    r.scale = 0.0;
    r.null_scale = 0.0;
  }
  // A nullspace term that the acceleration boxes cannot take away in one period (the arm is
  // moving in the nullspace faster than it may brake): the task part alone does not fit them,
  // and the attempt above scaled the twist or left them. Keep the whole nullspace term and fit
  // the task in the boxes shifted by it (still inside the safety boxes); take that when it
  // scales the twist less. Cost: one more sns_execute, only when the twist was scaled.
  if (r.scale < 1.0 && null.cwiseAbs().maxCoeff() > 0.0) {
    double* sl = scratch->shifted_lo;
    double* sh = scratch->shifted_hi;
    for (int j = 0; j < N; ++j) {  // bound: N joints
      double l, h;
      joint_box(safe_lo[j], safe_hi[j], last(j), dv, &l, &h);
      sl[j] = l - null(j);
      sh[j] = h - null(j);
    }
    VecN<N>& q2 = scratch->alt;
    ExecutorResult r2 =
        sns_execute<N>(P, u, task, VecN<N>::Zero(), sl, sh, max_iterations, scratch, &q2);
    if (r2.feasible && r2.scale > r.scale) {
      q2 += null;  // (q2 is scratch: nothing else reads it after this call)
      bool inside = true;
      for (int j = 0; j < N; ++j)  // bound: N joints
        inside = inside && q2(j) >= safe_lo[j] && q2(j) <= safe_hi[j];
      if (inside) {
        *qdot = q2;
        r2.null_scale = 1.0;
        r = r2;
      }
    }
  }
  if (bend_steps > 0 && r.scale < 1.0) {
    VecN<N>& law = scratch->alt;  // (free again: the attempt above is done with it)
    law = task + null;
    bend_toward_twist<N>(P, u, law, safe_lo, safe_hi, last, dv, bend_steps, scratch, qdot, &r);
  }
  return r;
}

}  // namespace pks
