// SPDX-License-Identifier: MIT
// The constraint-aware executor (core/include/pks/executor.hpp, Saturation in the Null Space):
// the study's Task 1 trap, property tests at volume against an independent oracle, and the
// controller-level guarantees of the presets that use it (min-norm-sns, damped-sns, servo-like).
//
// The oracle of the maximal task scale is a different formulation solved by a different method:
// Eigen's JacobiSVD (not the core's LDL^T) gives J's minimum-norm solution a0 = J^+ u and its
// nullspace vector n (7 joints, a 6-D twist: one degree of redundancy), so every solution of
// J qdot = s u is s a0 + t n; for a given s the feasible t form an interval (one per joint,
// intersected), and since the feasible (s, t) set is convex and contains (0, 0) when every box
// contains 0, the largest feasible s is found by bisection to 1e-13.
//
// Usage: test_executor [cases]   (default 100000 per property; the ASan build runs fewer)
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "controller_fixture.hpp"
#include "pks/executor.hpp"

#include "pks_cmocka.h"

using namespace pks;
using namespace pks_test;

static long g_cases = 100000;

static Jacobian<N> jacobian_at(const Vec& q) {
  Jacobian<N> J;
  fetch()->jacobian(q.data(), J.data());
  return J;
}

// ---------------------------------------------------------------------------------------------
// The oracle (see the top of the file).
struct Oracle {
  Vec a0, n;
  bool ok = false;
};

static Oracle oracle_of(const Jacobian<N>& J, const Vec6& u) {
  Oracle o;
  Eigen::JacobiSVD<Eigen::Matrix<double, 6, N>> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  if (!(sv(5) > 1e-6 * sv(0))) return o;
  o.a0 = svd.solve(u);
  o.n = svd.matrixV().col(N - 1);
  o.ok = true;
  return o;
}

// Is there a t with lo <= s a0 + t n <= hi?
static bool feasible_at(const Oracle& o, double s, const double* lo, const double* hi) {
  double tlo = -HUGE_VAL, thi = HUGE_VAL;
  for (int j = 0; j < N; ++j) {
    const double p = s * o.a0(j), d = o.n(j);
    if (std::fabs(d) < 1e-14) {
      if (p < lo[j] || p > hi[j]) return false;
      continue;
    }
    double t1 = (lo[j] - p) / d, t2 = (hi[j] - p) / d;
    if (t1 > t2) std::swap(t1, t2);
    tlo = std::max(tlo, t1);
    thi = std::min(thi, t2);
  }
  return tlo <= thi;
}

static double oracle_max_scale(const Oracle& o, const double* lo, const double* hi) {
  if (feasible_at(o, 1.0, lo, hi)) return 1.0;
  double a = 0.0, b = 1.0;  // feasible at a (boxes contain 0), not at b
  for (int i = 0; i < 60 && b - a > 1e-13; ++i) {
    const double m = 0.5 * (a + b);
    (feasible_at(o, m, lo, hi) ? a : b) = m;
  }
  return a;
}

// ---------------------------------------------------------------------------------------------
// Task 1's trap (docs/study.md): the cube 0.45 m in front, gripper down, the elbow at its
// upper limit (2.251 rad); the operator pushes. Min-norm's law drives the elbow past the limit,
// the guard clamps that joint alone and the end effector goes elsewhere; SNS holds the elbow at
// its bound and re-solves with the other six.
//   (a) A twist the other six joints can make (the elbow column's own motion, which the six
//       reproduce with the nullspace shifted): min-norm asks the elbow for it; SNS keeps it all.
//   (b) Straight toward the base, gripper held down: with the elbow pinned, the six can do only
//       part of it; SNS executes exactly s u, direction kept, s the oracle's maximum, where the
//       clamp moves the end effector faster than commanded in another direction.
struct TrapRun {
  double err, scale, elbow;
};

static TrapRun trap_step(Preset preset, const Vec& q, const Vec6& u) {
  auto c = make(preset, 1);
  assert_non_null(c.get());
  StepOutput<N> out;
  // Two cycles: the second starts from the first's output (the acceleration box is then
  // around a moving arm; the position limit is what binds).
  c->step(input(q, Vec::Zero(), u, 1.0), steps(0), &out);
  c->step(input(q, out.qdot, u, 1.1), steps(0), &out);
  const Jacobian<N> J = jacobian_at(q);
  assert_true(q(3) + out.qdot(3) * c->params().period_s <= fetch()->upper[3]);
  TrapRun r;
  r.err = (J * out.qdot - out.task_scale * u).norm();
  r.scale = out.task_scale;
  r.elbow = out.qdot(3);
  return r;
}

static void test_task1_trap(void** s) {
  (void)s;
  const RobotModel* m = fetch();
  Vec q;
  q << 0.0, -0.742, 0.6, 2.185, 0.3, 0.127, 0.0;  // cube_above's arm, rolled
  q(3) = m->upper[3];
  const Jacobian<N> J = jacobian_at(q);
  // Above min-norm-sns's damping band (so its solves are exact: J qdot = s u to rounding).
  assert_true(manipulability<N>(J) > preset_params(Preset::kMinNormSns).damping_manip_threshold);
  const Oracle o = oracle_of(J, Vec6::Zero());
  assert_true(o.ok);
  // (a) u = n_3 J e_3, made by the six as -(n - n_3 e_3) with the elbow still, scaled so that
  // none of them needs more than 0.3 rad/s (inside the first cycles' acceleration boxes).
  Vec w = -(o.n - o.n(3) * Vec::Unit(3));
  if (o.n(3) < 0.0) w = -w;
  w *= 0.3 / w.cwiseAbs().maxCoeff();
  Vec6 u = J * w;
  ChainEval<N> ev;
  Chain<N> ch;
  assert_true(ch.init(m));
  ch.evaluate(q, 0.05, 0.01, &ev);
  const double elbow_law = ev.P.solve(u)(3);
  std::printf("(a) the six joints' velocities: %.3f %.3f %.3f %.3f %.3f %.3f %.3f\n", w(0), w(1),
              w(2), w(3), w(4), w(5), w(6));
  const TrapRun a0 = trap_step(Preset::kMinNorm, q, u), a1 = trap_step(Preset::kMinNormSns, q, u);
  std::printf("(a) |u| %.3g: min-norm's law asks the elbow for %.3g rad/s; clamp: |J qdot - u| "
              "%.3g; sns: scale %.3f, |J qdot - s u| %.3g, elbow %.3g\n", u.norm(), elbow_law,
              a0.err, a1.scale, a1.err, a1.elbow);
  assert_true(elbow_law > 0.005);
  assert_true(a0.err > 0.2 * u.norm());
  assert_true(a1.scale == 1.0 && a1.err < 1e-9);
  // (b) toward the base.
  u << -0.075, 0.0, 0.0, 0.0, 0.0, 0.0;
  const TrapRun b0 = trap_step(Preset::kMinNorm, q, u), b1 = trap_step(Preset::kMinNormSns, q, u);
  double lo[N], hi[N];
  for (int j = 0; j < N; ++j) {  // the boxes of the second cycle, as the controller makes them
    lo[j] = -m->velocity[j];
    hi[j] = m->velocity[j];
  }
  hi[3] = 0.0;
  const double s_opt = oracle_max_scale(oracle_of(J, u), lo, hi);
  std::printf("(b) toward the base: clamp |J qdot - u| %.3g (|u| %.3g); sns scale %.3f (oracle "
              "%.3f, velocity and position boxes), |J qdot - s u| %.3g\n", b0.err, u.norm(),
              b1.scale, s_opt, b1.err);
  assert_true(b0.err > u.norm());  // the clamp's end effector goes elsewhere, faster
  assert_true(b1.err < 1e-9);      // SNS: exactly s u
  assert_true(b1.scale > 0.0 && b1.scale <= s_opt + 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Random executor problems: states within the limits, gamepad twists and large ones, boxes that
// are velocity limits narrowed at random, position limits within the period, and (in half the
// cases) acceleration boxes around a random last output.
struct Problem {
  Jacobian<N> J;
  Vec6 u;
  double lo[N], hi[N];
  bool contains_zero;
};

static Problem random_problem(Gen& g, bool accel) {
  const RobotModel* m = fetch();
  Problem p;
  Vec q = g.q_within_limits();
  // Undamped, as the controller is wherever the manipulability is at least m0 = 0.01.
  for (int i = 0; i < 1000 && manipulability<N>(jacobian_at(q)) < 0.01; ++i) q = g.q_within_limits();
  p.J = jacobian_at(q);
  p.u = g.twist() * (g.u(0, 1) < 0.5 ? 1.0 : g.u(1.0, 40.0));
  const double T = 0.1;
  Vec last;
  for (int j = 0; j < N; ++j) last(j) = g.u(-1, 1) * m->velocity[j];
  p.contains_zero = true;
  for (int j = 0; j < N; ++j) {
    const double v = m->velocity[j] * g.u(0.05, 1.0);
    p.lo[j] = -v;
    p.hi[j] = v;
    if (m->joint_types[j] != JointType::kContinuous) {
      p.hi[j] = std::min(p.hi[j], std::max(0.0, (m->upper[j] - q(j)) / T));
      p.lo[j] = std::max(p.lo[j], std::min(0.0, (m->lower[j] - q(j)) / T));
    }
    if (g.u(0, 1) < 0.1) p.hi[j] = 0.0;  // at a limit
    if (accel) {
      const double dv = g.u(0.05, 0.6);
      const double alo = std::max(p.lo[j], last(j) - dv), ahi = std::min(p.hi[j], last(j) + dv);
      if (alo <= ahi) {
        p.lo[j] = alo;
        p.hi[j] = ahi;
      }
      if (p.lo[j] > 0.0 || p.hi[j] < 0.0) p.contains_zero = false;
    }
  }
  return p;
}

static void test_executor_properties(void** s) {
  (void)s;
  const std::uint64_t seed = 2026121701;
  std::printf("executor properties: %ld cases, seed %llu\n", g_cases,
              static_cast<unsigned long long>(seed));
  Gen g(seed);
  static ExecutorScratch<N> scratch;
  long full = 0, scaled = 0, compared = 0, greedy_short = 0, infeasible = 0, not_zero = 0;
  double worst_task_err = 0.0, worst_scale_gap = 0.0, worst_greedy_gap = 0.0, worst_box = 0.0;
  for (long i = 0; i < g_cases; ++i) {
    const bool accel = (i % 2) == 1;
    const Problem p = random_problem(g, accel);
    if (!p.contains_zero) ++not_zero;
    Vec qdot;
    const ExecutorResult r =
        sns_execute<N>(p.J, 0.0, p.u, Vec::Zero(), p.lo, p.hi, 8, &scratch, &qdot);
    if (!r.feasible) {
      ++infeasible;
      assert_false(p.contains_zero);  // only boxes that exclude 0 can be infeasible
      continue;
    }
    assert_true(r.scale >= 0.0 && r.scale <= 1.0);
    assert_true(r.factorizations <= 2);
    for (int j = 0; j < N; ++j) {
      assert_true(std::isfinite(qdot(j)));
      assert_true(qdot(j) >= p.lo[j] && qdot(j) <= p.hi[j]);  // every box, exactly
    }
    // The task, scaled with its direction kept: J qdot = s u.
    const double e = (p.J * qdot - r.scale * p.u).norm() / std::max(1.0, p.u.norm());
    worst_task_err = std::max(worst_task_err, e);
    if (r.scale == 1.0) ++full; else ++scaled;
    // Maximality against the oracle.
    if (p.contains_zero) {
      const Oracle o = oracle_of(p.J, p.u);
      if (!o.ok) continue;
      ++compared;
      const double s_opt = oracle_max_scale(o, p.lo, p.hi);
      worst_scale_gap = std::max(worst_scale_gap, std::fabs(s_opt - r.scale));
      // Algorithm 1 alone (no last pass): how often its greedy choice misses the maximum.
      Vec q2;
      const ExecutorResult r2 =
          sns_execute<N>(p.J, 0.0, p.u, Vec::Zero(), p.lo, p.hi, 8, &scratch, &q2, false);
      if (r2.scale < s_opt - 1e-6) ++greedy_short;
      worst_greedy_gap = std::max(worst_greedy_gap, s_opt - r2.scale);
    }
    (void)worst_box;
  }
  std::printf("  full twist %ld, scaled %ld, infeasible %ld (boxes excluding 0: %ld)\n", full,
              scaled, infeasible, not_zero);
  std::printf("  worst |J qdot - s u| / max(1, |u|) %.3g; maximal scale vs the oracle: %ld "
              "compared, worst gap %.3g\n", worst_task_err, compared, worst_scale_gap);
  std::printf("  Algorithm 1 alone (no last pass) below the maximum in %ld of %ld (worst gap %.3g)\n",
              greedy_short, compared, worst_greedy_gap);
  assert_true(worst_task_err < 1e-9);
  assert_true(worst_scale_gap < 1e-6);
  assert_true(compared > g_cases / 20);  // the oracle's maximality check was exercised
  assert_true(scaled > g_cases / 20 && full > g_cases / 20);  // both branches exercised
}

// The bend (Params::sns_bend_steps, bend_toward_twist): on random cycles whose acceleration
// boxes bind (the arm at rest or moving, 0.01-0.1 s of a 4 rad/s^2 limit), undamped and damped,
// with and without a nullspace term, execute_in_boxes with 1 and 3 bend steps against 0:
// without a scaled twist the output is the same bits; with one, every joint stays in its box
// (joint_box: the safety box within the acceleration box) and none at a bound of its safety
// box (only the acceleration boxes bend the twist), the twist error |J qdot - u| is never
// larger than that of SNS's output as the drive realizes it (clamped to those boxes) and is
// smaller in some of the cases (else the bend would do nothing),
// and the reported scale is in [0, 1].
static void test_executor_bend(void** s) {
  (void)s;
  const std::uint64_t seed = 2026122301;
  const RobotModel* m = fetch();
  Gen g(seed);
  static ExecutorScratch<N> sc;
  long scaled = 0, bent[2] = {0, 0};
  double gain[2] = {0.0, 0.0}, worst_box = 0.0;
  const long cases = g_cases / 4;
  for (long i = 0; i < cases; ++i) {
    Vec q = g.q_within_limits();
    for (int k = 0; k < 1000 && manipulability<N>(jacobian_at(q)) < 0.01; ++k) q = g.q_within_limits();
    const double damping2 = (i % 3) == 0 ? 0.0025 : 0.0;
    PseudoInverse<N> P;
    assert_true(P.factor(jacobian_at(q), damping2));
    const Vec6 u = g.twist() * g.u(0.5, 4.0);
    const double dv = 4.0 * g.u(0.01, 0.1);
    Vec last = Vec::Zero();
    if (i % 2) for (int j = 0; j < N; ++j) last(j) = g.u(-0.5, 0.5) * m->velocity[j];
    double slo[N], shi[N];
    for (int j = 0; j < N; ++j) {  // velocity limits, narrowed in a fifth of the cases
      const double v = m->velocity[j] * ((i % 5) == 4 ? g.u(0.02, 0.3) : 1.0);
      shi[j] = std::max(v, std::fabs(last(j)));
      slo[j] = -shi[j];
    }
    Vec z = Vec::Zero();
    if (i % 4 >= 2) for (int j = 0; j < N; ++j) z(j) = g.u(-0.3, 0.3);
    const Vec task = P.solve(u), null = P.project_nullspace(z);
    Vec q0, qb;
    const ExecutorResult r0 = execute_in_boxes<N>(P, u, task, null, slo, shi, last, dv, 8, 0, &sc, &q0);
    // SNS's output as the drive realizes it (its clamp to the joint boxes: the same vector
    // unless the boxes were widened to reach 0), which is what the bend compares against.
    // (The box written here, not the core's joint_box: the acceleration box within the
    // velocity limit, or the limit alone where they do not meet.)
    auto realize = [&](Vec x) {
      for (int j = 0; j < N; ++j) {
        double lo = std::max(slo[j], last(j) - dv), hi = std::min(shi[j], last(j) + dv);
        if (!(lo <= hi)) lo = slo[j], hi = shi[j];
        x(j) = std::min(hi, std::max(lo, x(j)));
      }
      return x;
    };
    const Vec q0r = realize(q0);
    const double e0 = (P.jacobian() * q0r - u).norm();
    const int steps[2] = {1, 3};
    for (int b = 0; b < 2; ++b) {
      const ExecutorResult rb =
          execute_in_boxes<N>(P, u, task, null, slo, shi, last, dv, 8, steps[b], &sc, &qb);
      assert_true(rb.scale >= 0.0 && rb.scale <= 1.0);
      if (r0.scale == 1.0) {
        assert_true(qb == q0);  // nothing to bend: the same bits
        continue;
      }
      const Vec qbr = realize(qb);  // (a bent output is inside the boxes already: the same)
      const double eb = (P.jacobian() * qbr - u).norm();
      assert_true(eb <= e0);
      if (qb != q0) {
        ++bent[b];
        gain[b] += (e0 - eb) / e0;
        for (int j = 0; j < N; ++j) {
          double lo = std::max(slo[j], last(j) - dv), hi = std::min(shi[j], last(j) + dv);
          if (!(lo <= hi)) lo = slo[j], hi = shi[j];
          assert_true(std::isfinite(qb(j)));
          worst_box = std::max(worst_box, std::max(qb(j) - hi, lo - qb(j)));
          assert_true(qb(j) >= lo && qb(j) <= hi);
          // Only the acceleration boxes bend: no joint held at a velocity limit.
          assert_false((qb(j) == hi && hi == shi[j]) || (qb(j) == lo && lo == slo[j]));
        }
      }
    }
    if (r0.scale < 1.0) ++scaled;
  }
  std::printf("bend: %ld cases, seed %llu; twist scaled in %ld; bent with 1 step %ld (mean error "
              "-%.0f%%), with 3 steps %ld (-%.0f%%)\n", cases,
              static_cast<unsigned long long>(seed), scaled, bent[0],
              bent[0] ? 100.0 * gain[0] / static_cast<double>(bent[0]) : 0.0, bent[1],
              bent[1] ? 100.0 * gain[1] / static_cast<double>(bent[1]) : 0.0);
  assert_true(scaled > cases / 10);
  assert_true(bent[0] > scaled / 10 && bent[1] >= bent[0]);  // (20% and 27% at this seed)
}

// With a nullspace term: the task is kept exactly (the term lives in the free joints' nullspace)
// and the boxes hold; with damping, the boxes hold.
static void test_executor_nullspace_and_damping(void** s) {
  (void)s;
  const std::uint64_t seed = 2026121702;
  std::printf("executor with a nullspace term / damping: %ld cases, seed %llu\n", g_cases,
              static_cast<unsigned long long>(seed));
  Gen g(seed);
  static ExecutorScratch<N> scratch;
  double worst = 0.0;
  long full_null = 0, shortened = 0;
  for (long i = 0; i < g_cases; ++i) {
    const Problem p = random_problem(g, (i % 2) == 1);
    Vec z;
    for (int j = 0; j < N; ++j) z(j) = g.u(-1, 1) * g.u(0, 1);
    PseudoInverse<N> P;
    const bool damped = (i % 3) == 0;
    const double damping2 = damped ? 0.05 * 0.05 * g.u(0, 1) : 0.0;
    if (!P.factor(p.J, damping2)) continue;
    const Vec null = P.project_nullspace(z);
    Vec qdot;
    const ExecutorResult r =
        sns_execute<N>(p.J, damping2, p.u, null, p.lo, p.hi, 8, &scratch, &qdot);
    if (!r.feasible) continue;
    for (int j = 0; j < N; ++j) assert_true(qdot(j) >= p.lo[j] && qdot(j) <= p.hi[j]);
    assert_true(r.null_scale >= 0.0 && r.null_scale <= 1.0);
    if (!damped && oracle_of(p.J, p.u).ok) {
      worst = std::max(worst, (p.J * qdot - r.scale * p.u).norm() / std::max(1.0, p.u.norm()));
      if (r.null_scale == 1.0) ++full_null; else ++shortened;
    }
  }
  std::printf("  undamped: nullspace term whole %ld, shortened %ld; worst |J qdot - s u| %.3g\n",
              full_null, shortened, worst);
  assert_true(worst < 1e-9);
  assert_true(full_null > 0 && shortened > 0);
}

// ---------------------------------------------------------------------------------------------
// Controller-level: the presets that use the executor keep every output guarantee, and their
// output is the executor's on the same boxes (the acceleration box around the last output
// included, wherever the executor found a scale for it).
static void controller_run(Preset preset, long cycles, std::uint64_t seed, int budget) {
  std::printf("preset %d, %ld cycles, seed %llu\n", static_cast<int>(preset), cycles,
              static_cast<unsigned long long>(seed));
  Params prm;
  auto c = make(preset, seed, &prm);
  assert_non_null(c.get());
  set_test_goals(c.get());
  Gen g(seed);
  const Chain<N>& ch = c->chain();
  const double T = prm.period_s, dv = prm.accel_limit * prm.period_s;
  Vec q = g.q_within_limits(), last = Vec::Zero();
  double now = 0.0, worst_task = 0.0;
  long accel_held = 0, accel_cases = 0, scaled = 0, halted = 0;
  for (long i = 0; i < cycles; ++i) {
    if (i % 50 == 0) {
      q = g.q_within_limits();
      c->set_last_output(Vec::Zero());
      last.setZero();
    }
    now += T;
    Vec6 u = g.twist() * (g.u(0, 1) < 0.8 ? 1.0 : g.u(1.0, 20.0));
    StepInput<N> in = input(q, last, u, now);
    const double r = g.u(0, 1);
    if (r < 0.02) in.twist.setZero();
    if (r > 0.98) in.twist_time_s = now - 1.0;
    StepOutput<N> out;
    c->step(in, steps(budget), &out);
    for (int j = 0; j < N; ++j) {
      assert_true(std::isfinite(out.qdot(j)));
      assert_true(std::fabs(out.qdot(j)) <= ch.velocity()[j]);
      if (ch.bounded(j) && q(j) >= ch.lower()[j] && q(j) <= ch.upper()[j]) {
        const double next = q(j) + out.qdot(j) * T;
        assert_true(next <= ch.upper()[j] && next >= ch.lower()[j]);
      }
    }
    assert_true(out.task_scale >= 0.0 && out.task_scale <= 1.0);
    assert_true((out.task_scale < 1.0) == ((out.flags & kFlagTwistScaled) != 0));
    if (out.task_scale < 1.0) ++scaled;
    if (out.task_scale == 0.0) ++halted;
    const bool active = !(out.flags & (kFlagStale | kFlagZeroTwist));
    if (active && prm.sns) {
      // The output is the executor's on the boxes the test makes itself: the safety box
      // (velocity limit, position limit within the period) intersected with the acceleration
      // box around the last output, and it lies inside them whenever the executor found a scale
      // for them (else inside the safety boxes, checked above).
      ++accel_cases;
      double slo[N], shi[N], lo[N], hi[N];
      for (int j = 0; j < N; ++j) {
        shi[j] = ch.velocity()[j];
        slo[j] = -ch.velocity()[j];
        if (ch.bounded(j)) {
          shi[j] = std::min(shi[j], std::max(0.0, (ch.upper()[j] - q(j)) / T));
          slo[j] = std::max(slo[j], std::min(0.0, (ch.lower()[j] - q(j)) / T));
          for (int k = 0; k < 8 && shi[j] > 0.0 && q(j) + shi[j] * T > ch.upper()[j]; ++k)
            shi[j] = std::nextafter(shi[j], 0.0);
          for (int k = 0; k < 8 && slo[j] < 0.0 && q(j) + slo[j] * T < ch.lower()[j]; ++k)
            slo[j] = std::nextafter(slo[j], 0.0);
        }
        lo[j] = std::max(slo[j], last(j) - dv);
        hi[j] = std::min(shi[j], last(j) + dv);
        if (!(lo[j] <= hi[j])) {
          lo[j] = slo[j];
          hi[j] = shi[j];
        }
      }
      ChainEval<N> ev;
      ch.evaluate(q, prm.damping_max, prm.damping_manip_threshold, &ev);
      const Jacobian<N> J0 = ev.J();  // kept: the damped refactor replaces P's
      if (prm.algorithm == Algorithm::kDamped) ev.P.factor(J0, prm.damping * prm.damping);
      static ExecutorScratch<N> sc;
      Vec want;
      const ExecutorResult er = sns_execute<N>(J0, ev.P.damping2(), in.twist, Vec::Zero(), lo,
                                               hi, prm.sns_max_iterations, &sc, &want);
      // The controller skips these boxes when no scale of the law's own J^+ u fits them.
      const Vec a0 = ev.P.solve(in.twist);
      double s0 = 0.0, s1 = 1.0;
      for (int j = 0; j < N; ++j) {
        const double l = lo[j] - 1e-12, h = hi[j] + 1e-12;
        if (a0(j) > 0.0) s0 = std::max(s0, l / a0(j)), s1 = std::min(s1, h / a0(j));
        else if (a0(j) < 0.0) s0 = std::max(s0, h / a0(j)), s1 = std::min(s1, l / a0(j));
        else if (!(0.0 >= l && 0.0 <= h)) s1 = -1.0;
      }
      if (er.feasible && s0 <= s1) {
        ++accel_held;
        assert_true(want == out.qdot);  // bit for bit
        for (int j = 0; j < N; ++j) assert_true(out.qdot(j) >= lo[j] && out.qdot(j) <= hi[j]);
      }
      // Undamped min-norm: J qdot = s u.
      if (prm.algorithm == Algorithm::kMinNorm && !(out.flags & kFlagNearSingular)) {
        const Jacobian<N> J = jacobian_at(q);
        worst_task = std::max(worst_task, (J * out.qdot - out.task_scale * in.twist).norm() /
                                              std::max(1.0, in.twist.norm()));
      }
    }
    last = out.qdot;
    q = q + out.qdot * T;
  }
  std::printf("  twist scaled in %ld cycles (halted %ld); acceleration boxes feasible (output = "
              "the executor's, inside them) in %ld of %ld active cycles; worst |J qdot - s u| "
              "(undamped min-norm) %.3g\n", scaled, halted, accel_held, accel_cases, worst_task);
  if (prm.sns) assert_true(accel_held > accel_cases / 2);
  assert_true(worst_task < 1e-9);
}

static void test_controller_min_norm_sns(void** s) {
  (void)s;
  controller_run(Preset::kMinNormSns, g_cases, 21, 0);
}
static void test_controller_damped_sns(void** s) {
  (void)s;
  controller_run(Preset::kDampedSns, g_cases, 22, 0);
}
static void test_controller_servo_like(void** s) {
  (void)s;
  controller_run(Preset::kServoLike, g_cases, 23, 0);
}

// SNS on the algorithms with a nullspace term (fewer cycles: their law costs more per cycle).
static void sns_on(Preset preset, long cycles, std::uint64_t seed, int budget) {
  Params p = preset_params(preset);
  p.seed = seed;
  p.sns = true;
  std::unique_ptr<Ctl> c(new Ctl());
  assert_true(c->init(p, fetch()) == CoreStatus::kOk);
  set_test_goals(c.get());
  Gen g(seed);
  const Chain<N>& ch = c->chain();
  Vec q = g.q_within_limits();
  double now = 0.0;
  long with_null = 0;
  for (long i = 0; i < cycles; ++i) {
    if (i % 50 == 0) q = g.q_within_limits();
    now += p.period_s;
    StepOutput<N> out;
    c->step(input(q, Vec::Zero(), g.twist(), now), steps(budget), &out);
    for (int j = 0; j < N; ++j) {
      assert_true(std::isfinite(out.qdot(j)));
      assert_true(std::fabs(out.qdot(j)) <= ch.velocity()[j]);
      if (ch.bounded(j) && q(j) >= ch.lower()[j] && q(j) <= ch.upper()[j]) {
        const double next = q(j) + out.qdot(j) * p.period_s;
        assert_true(next <= ch.upper()[j] && next >= ch.lower()[j]);
      }
    }
    if (!(out.flags & kFlagNoTarget)) ++with_null;
    q = q + out.qdot * p.period_s;
  }
  std::printf("preset %d with sns: %ld cycles, seed %llu, %ld with a nullspace term\n",
              static_cast<int>(preset), cycles, static_cast<unsigned long long>(seed), with_null);
}

static void test_sns_other_algorithms(void** s) {
  (void)s;
  sns_on(Preset::kGradientProjection, g_cases, 31, 0);
  sns_on(Preset::kPrediKCSLong, g_cases / 10, 32, 200);
  sns_on(Preset::kPrediKCT, g_cases / 100, 33, 0);
}

// The paper's presets do not use the executor, and SNS is opt-in.
static void test_presets(void** s) {
  (void)s;
  for (int i = 0; i < kPresetCount; ++i) {
    const Params p = preset_params(static_cast<Preset>(i));
    const bool new_one = i >= static_cast<int>(Preset::kMinNormSns);
    const bool recommended = i == static_cast<int>(Preset::kPrediKCS);
    assert_true(p.sns == (i == static_cast<int>(Preset::kMinNormSns) ||
                          i == static_cast<int>(Preset::kDampedSns) || recommended));
    assert_true(p.rollout_executor == recommended);
    assert_true((p.law_damping > 0.0) == recommended);
    assert_true((p.best_confidence > 0.0) == recommended);
    assert_true((p.pull_speed_max > 0.0) == recommended);
    assert_true((p.pull_accel_share > 0.0) == recommended);
    assert_true((p.servo_cond_halt > 0.0) == (i == static_cast<int>(Preset::kServoLike)));
    if (!new_one) assert_true(p.servo_limit_margin == 0.0 && p.damping_max == 0.05);
  }
}

// The servo-like rules: halted at a joint-limit margin when moving toward the limit; slowed
// near the elbow singularity (stretched elbow), not away from it.
static void test_servo_like(void** s) {
  (void)s;
  auto c = make(Preset::kServoLike, 1);
  assert_non_null(c.get());
  const RobotModel* m = fetch();
  Vec q;
  q << 0.0, -0.742, 0.0, 2.185, 0.0, 0.127, 0.0;
  q(3) = m->upper[3] - 0.05;  // within the 0.1 rad margin
  Vec6 u;
  u << -0.075, 0.0, 0.0, 0.0, 0.0, 0.0;
  StepOutput<N> out;
  c->step(input(q, Vec::Zero(), u, 1.0), steps(0), &out);
  std::printf("servo-like at the elbow margin: scale %.3f, |qdot| %.3g\n", out.task_scale,
              out.qdot.norm());
  assert_true(out.task_scale == 0.0 && out.qdot.isZero(0.0));
  // A stretched arm: elbow nearly straight, reaching forward, pushing further forward.
  Vec qs;
  qs << 0.0, 0.0, 0.0, 0.02, 0.0, 0.3, 0.0;
  u << 0.075, 0.0, 0.0, 0.0, 0.0, 0.0;
  PseudoInverse<N> P;
  P.factor(jacobian_at(qs), 0.0);
  const double kappa = condition_number<N>(P);
  Eigen::JacobiSVD<Eigen::Matrix<double, 6, N>> svd(jacobian_at(qs));
  const double kappa_svd = svd.singularValues()(0) / svd.singularValues()(5);
  std::printf("condition number %.4g (SVD %.4g)\n", kappa, kappa_svd);
  assert_true(std::fabs(kappa - kappa_svd) < 0.01 * kappa_svd);
  c->step(input(qs, Vec::Zero(), u, 2.0), steps(0), &out);
  std::printf("servo-like stretched, pushing out: scale %.3f flags 0x%x\n", out.task_scale,
              out.flags);
  assert_true(out.task_scale < 1.0);
}

int main(int argc, char** argv) {
  if (argc > 1) g_cases = std::strtol(argv[1], nullptr, 10);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_presets),
      cmocka_unit_test(test_task1_trap),
      cmocka_unit_test(test_executor_properties),
      cmocka_unit_test(test_executor_nullspace_and_damping),
      cmocka_unit_test(test_executor_bend),
      cmocka_unit_test(test_controller_min_norm_sns),
      cmocka_unit_test(test_controller_damped_sns),
      cmocka_unit_test(test_controller_servo_like),
      cmocka_unit_test(test_sns_other_algorithms),
      cmocka_unit_test(test_servo_like),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
