// SPDX-License-Identifier: MIT
// Intrusive tests of the controllers: output guarantees over random states (property tests),
// determinism, and one test per defect of the authors' code (../shared/notes).
//
// Usage: test_controllers [cycles-per-controller]   (default 100000; the ASan build runs fewer)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "controller_fixture.hpp"

#include "pks_cmocka.h"

using namespace pks;
using namespace pks_test;

static long g_cycles = 100000;

// Checks every guarantee of one output; returns the nullspace leak |J qdot - J J^+ u| as a
// fraction of its bound, or -1 where the leak is not measured (the flags or boxes below).
// With the executor (sns), the leak is measured only where no box binds (every joint strictly
// inside its velocity, position and acceleration box, the twist not scaled): elsewhere the
// executor holds joints and the law's J^+ u is not what it must produce. `prev` is the last
// output (the acceleration box's centre).
static double check_output(const Ctl& c, const StepInput<N>& in, const StepOutput<N>& out,
                           const Vec& prev = Vec::Zero(), double zmax = 0.0) {
  const Chain<N>& ch = c.chain();
  for (int j = 0; j < N; ++j) {
    assert_true(std::isfinite(out.qdot(j)));
    assert_true(std::fabs(out.qdot(j)) <= ch.velocity()[j] * (1.0 + 1e-12));
    if (ch.bounded(j) && in.q(j) >= ch.lower()[j] && in.q(j) <= ch.upper()[j]) {
      const double next = in.q(j) + out.qdot(j) * c.params().period_s;
      assert_true(next <= ch.upper()[j] + 1e-12 && next >= ch.lower()[j] - 1e-12);
    }
  }
  const std::uint32_t unclean = kFlagSaturated | kFlagNearSingular | kFlagStale | kFlagZeroTwist |
                                kFlagAccelLimited | kFlagOutsideLimits;
  if (out.flags & unclean) return -1.0;
  if (c.params().sns) {
    if (out.task_scale < 1.0 ||
        (out.flags & (kFlagTwistScaled | kFlagTwistBent | kFlagNullspaceScaled)))
      return -1.0;
    const double T = c.params().period_s, dv = c.params().accel_limit * T, m = 1e-9;
    for (int j = 0; j < N; ++j) {
      const double v = out.qdot(j);
      if (std::fabs(v) >= ch.velocity()[j] - m || std::fabs(v - prev(j)) >= dv - m) return -1.0;
      if (ch.bounded(j) && (in.q(j) + v * T >= ch.upper()[j] - m || in.q(j) + v * T <= ch.lower()[j] + m))
        return -1.0;
    }
  }
  ChainEval<N> ev;
  ch.evaluate(in.q, 0.0, 0.0, &ev);
  const Jacobian<N> J = ev.J();  // kept: the refactors below replace P's
  // The task-space part of the law: J^+ u, with the damped baseline's own fixed damping.
  if (c.params().algorithm == Algorithm::kDamped)
    ev.P.factor(J, c.params().damping * c.params().damping);
  // The recommended PrediKCS: its law is damped too, and weighted (law_angular_weight w: the
  // damped solve of W J qdot = W u, W = diag(1, 1, 1, w, w, w)).
  const double w = c.params().law_damping > 0.0 ? c.params().law_angular_weight : 1.0;
  Vec6 u = in.twist;
  if (c.params().law_damping > 0.0) {
    Jacobian<N> Jw = J;
    Jw.bottomRows<3>() *= w;
    u.tail<3>() *= w;
    ev.P.factor(Jw, c.params().law_damping * c.params().law_damping);
  }
  const Vec6 want = J * ev.P.solve(u);
  // The bound: rounding (1e-9) for an exact projection; with the damped law (law_damping
  // lambda) its twice-projected nullspace term leaks (lambda^2 (J J^T + lambda^2 I)^-1)^2 J z,
  // whose norm is at most max_sigma sigma (lambda^2 / (sigma^2 + lambda^2))^2 |z| =
  // (3 sqrt(3) / 16) lambda |z| (at sigma = lambda / sqrt(3)), z the capped pull. With the
  // nullspace change limit the term mixes this cycle's pull with the last ones (each projected,
  // which does not lengthen it): zmax is the largest pull since the controller last dropped its
  // nullspace term (a zero or stale twist).
  // The weighted law's leak is that bound in W's coordinates: at most 1 / min(w, 1) times it in
  // J's.
  double bound = 1e-9;
  const double lam = c.params().law_damping;
  if (lam > 0.0) bound += 3.0 * std::sqrt(3.0) / 16.0 * lam * zmax / (w < 1.0 ? w : 1.0);
  return (J * out.qdot - want).norm() / bound;  // must stay below 1
}

static void property_run(Preset preset, long cycles, std::uint64_t seed) {
  std::printf("preset %d, %ld cycles, seed %llu\n", static_cast<int>(preset), cycles,
              static_cast<unsigned long long>(seed));
  auto c = make(preset, seed);
  assert_non_null(c.get());
  set_test_goals(c.get());
  Gen g(seed);
  double worst_leak = 0.0;
  long measured = 0, with_target = 0;
  double now = 0.0;
  Vec q = g.q_within_limits();
  Vec prev = Vec::Zero();
  double zmax = 0.0;
  for (long i = 0; i < cycles; ++i) {
    // Runs of 50 coherent cycles (the state follows the output, so the search window's
    // alignment holds and nullspace targets are in use), each from a fresh random state.
    if (i % 50 == 0) q = g.q_within_limits();
    now += c->params().period_s;
    StepInput<N> in = input(q, g.twist(), now);
    const double r = g.u(0, 1);
    if (r < 0.02) in.twist.setZero();
    if (r > 0.98) in.twist_time_s = now - 1.0;  // stale
    in.gripper_event = g.u(0, 1) < 0.01;
    StepOutput<N> out;
    c->step(in, steps(static_cast<std::int64_t>(g.u(0, 400))), &out);
    if (!(out.flags & kFlagNoTarget) && (out.target - q).squaredNorm() > 0.0) ++with_target;
    if (c->params().algorithm == Algorithm::kPrediKCS && !(out.flags & kFlagNoTarget)) {
      const double z = c->predikcs().pull(out.target, q).norm();
      zmax = z > zmax ? z : zmax;
    }
    const double leak = check_output(*c, in, out, prev, zmax);
    prev = out.qdot;
    if (out.flags & (kFlagStale | kFlagZeroTwist)) zmax = 0.0;
    if (leak >= 0.0) ++measured;  // the leak was measured on this output
    worst_leak = leak > worst_leak ? leak : worst_leak;
    if (in.twist.squaredNorm() == 0.0 && !(out.flags & kFlagStale))
      assert_true(out.qdot.squaredNorm() == 0.0);  // no nullspace drift when the operator stops
    q = q + out.qdot * c->params().period_s;
  }
  std::printf("  outputs whose leak was measured %ld, with a nullspace target %ld, worst nullspace twist leak / its bound %.3g\n",
              measured, with_target, worst_leak);
  if (preset == Preset::kPrediKCSShort || preset == Preset::kPrediKCSLong)
    assert_true(with_target > cycles / 2);
  assert_true(measured > cycles / 10);  // the leak bound was exercised, not vacuous
  assert_true(worst_leak < 1.0);  // every leak within its bound (check_output)
}

static void test_property_min_norm(void** s) { (void)s; property_run(Preset::kMinNorm, g_cycles, 11); }
static void test_property_damped(void** s) { (void)s; property_run(Preset::kDamped, g_cycles, 12); }
static void test_property_gradient(void** s) {
  (void)s;
  property_run(Preset::kGradientProjection, g_cycles, 13);
}
static void test_property_predikct(void** s) {
  (void)s;
  property_run(Preset::kPrediKCT, g_cycles, 14);
}
static void test_property_predikcs_short(void** s) {
  (void)s;
  property_run(Preset::kPrediKCSShort, g_cycles, 15);
}
static void test_property_predikcs_long(void** s) {
  (void)s;
  property_run(Preset::kPrediKCSLong, g_cycles, 16);
}
static void test_property_predikcs_recommended(void** s) {
  (void)s;
  property_run(Preset::kPrediKCS, g_cycles / 4, 17);  // scalar rollouts through the executor
}

// Same seed, inputs and step budgets: bit-identical outputs. A different seed differs.
static void run_trace(Preset preset, std::uint64_t seed, double* trace, int cycles) {
  auto c = make(preset, seed);
  set_test_goals(c.get());
  Gen g(99);
  Vec q;
  q << 0, -1.0, 0, 0.95, 0, 1.06, 0;  // the authors' start pose
  for (int i = 0; i < cycles; ++i) {
    StepOutput<N> out;
    c->step(input(q, g.twist(), 0.1 * (i + 1)), steps(300), &out);
    for (int j = 0; j < N; ++j) trace[i * N + j] = out.qdot(j);
    q += 0.1 * out.qdot;
  }
}

static void test_determinism(void** s) {
  (void)s;
  const int cycles = 200;
  static double a[200 * N], b[200 * N], d[200 * N];
  const Preset presets[] = {Preset::kPrediKCSLong, Preset::kPrediKCT, Preset::kPrediKCS};
  for (Preset p : presets) {
    run_trace(p, 7, a, cycles);
    run_trace(p, 7, b, cycles);
    run_trace(p, 8, d, cycles);
    assert_memory_equal(a, b, sizeof(a));
    assert_memory_not_equal(a, d, sizeof(a));
  }
}

// Hysteresis on the best arm: counts target switches over a fixed closed loop. With a huge
// margin the target changes only when the incumbent leaves the window; 0.1 switches less than
// the paper's plain argmax (0), which switches often on noisy estimates.
static int count_switches(double hysteresis, int cycles, int* unexplained = nullptr,
                          double confidence = 0.0) {
  pks::Params p = pks::preset_params(Preset::kPrediKCSLong);
  p.seed = 5;
  p.best_hysteresis = hysteresis;
  p.best_confidence = confidence;
  std::unique_ptr<Ctl> c(new Ctl());
  assert_true(c->init(p, fetch()) == pks::CoreStatus::kOk);
  set_test_goals(c.get());
  Vec6 u;
  u << 0.05, 0.0, -0.03, 0, 0, 0;
  Vec q;
  q << 0, -1.0, 0, 0.95, 0, 1.06, 0;
  int switches = 0;
  if (unexplained) *unexplained = 0;
  for (int i = 0; i < cycles; ++i) {
    StepOutput<N> out;
    c->step(input(q, u, 0.1 * (i + 1)), steps(2000), &out);
    Vec next;
    // The search that followed this cycle's output chose the next cycle's target.
    if (!(out.flags & kFlagNoTarget) && c->predikcs().best(&next, nullptr) && next != out.target) {
      ++switches;
      if (unexplained && c->predikcs().target_alive(out.target)) ++*unexplained;
    }
    q += 0.1 * out.qdot;
  }
  return switches;
}

static void test_best_hysteresis(void** s) {
  (void)s;
  const int cycles = 60;
  int plain_unexplained = -1;
  const int plain = count_switches(0.0, cycles, &plain_unexplained);
  const int some = count_switches(0.1, cycles);
  int unexplained = -1;
  const int huge = count_switches(1e6, cycles, &unexplained);
  std::printf("target switches in %d cycles: hysteresis 0: %d, 0.1: %d, 1e6: %d (%d while the "
              "incumbent's target was still in the window)\n", cycles, plain, some, huge, unexplained);
  // The paper's argmax flips often, between targets that are both still in the window (so the
  // check below can fail).
  assert_true(plain > 10);
  assert_true(plain_unexplained > 0);
  assert_true(some < plain);
  // A huge margin: the target changes only when no arm with it is left in the window.
  assert_true(huge < some);
  assert_int_equal(unexplained, 0);
}

// Confidence-aware commitment: an arm displaces the incumbent only when better by z standard
// errors. More confidence asked, fewer switches; with a huge z the target changes only when the
// incumbent's arm has left the window (as with a huge hysteresis).
static void test_best_confidence(void** s) {
  (void)s;
  const int cycles = 60;
  const int plain = count_switches(0.0, cycles);
  const int z1 = count_switches(0.0, cycles, nullptr, 1.0);
  int unexplained = -1;
  const int huge = count_switches(0.0, cycles, &unexplained, 1e6);
  std::printf("target switches in %d cycles: confidence 0: %d, 1: %d, 1e6: %d (%d while the "
              "incumbent's target was still in the window)\n", cycles, plain, z1, huge, unexplained);
  assert_true(plain > 10);
  assert_true(z1 < plain);
  assert_true(huge <= z1);
  assert_int_equal(unexplained, 0);
}

// The recommended preset's rollouts run through the executor, one at a time: no lane batch, and
// where no box binds (a small twist far from the limits) the executor's law is eq. 10's damped
// law with the twice-projected nullspace term: the same values as without the executor, up to
// the order of the floating-point operations.
static void test_rollouts_through_executor(void** s) {
  (void)s;
  Vec q;
  q << 0, -1.0, 0, 0.95, 0, 1.06, 0;
  Vec6 u;
  u << 0.01, 0.0, -0.005, 0, 0, 0;
  double values[2];
  for (int e = 0; e < 2; ++e) {
    pks::Params p = pks::preset_params(Preset::kPrediKCS);
    p.seed = 3;
    p.rollout_executor = e == 1;
    p.pull_speed_max = 0.05;  // far from every velocity box
    p.h = 1.0;                // three rollout steps: far from every position box
    p.tau = 0.5;
    std::unique_ptr<Ctl> c(new Ctl());
    assert_true(c->init(p, fetch()) == pks::CoreStatus::kOk);
    set_test_goals(c.get());
    StepOutput<N> out;
    for (int i = 0; i < 5; ++i) c->step(input(q, u, 0.1 * (i + 1)), steps(3000), &out);
    assert_int_equal(c->predikcs().stats().lane_batches, 0);
    Vec target = q;
    target(2) += 0.3;
    pks::Rng r(11);
    values[e] = c->predikcs().evaluate_target(target, 7, &r);
  }
  // rollout_executor alone turns the lanes off (the other law changes above do too): the paper's
  // long-horizon preset uses lane batches on this profile, and none with the executor.
  if (Profile::kRolloutLanes) {
    for (int e = 0; e < 2; ++e) {
      pks::Params p = pks::preset_params(Preset::kPrediKCSLong);
      p.seed = 3;
      p.rollout_executor = e == 1;
      std::unique_ptr<Ctl> c(new Ctl());
      assert_true(c->init(p, fetch()) == pks::CoreStatus::kOk);
      set_test_goals(c.get());
      StepOutput<N> out;
      for (int i = 0; i < 3; ++i) c->step(input(q, u, 0.1 * (i + 1)), steps(500), &out);
      const auto batches = c->predikcs().stats().lane_batches;
      std::printf("long-horizon preset, rollout_executor %d: %llu lane batches\n", e,
                  static_cast<unsigned long long>(batches));
      if (e == 0) assert_true(batches > 0);
      else assert_int_equal(batches, 0);
    }
  }
  std::printf("value without / with the executor: %.12g / %.12g\n", values[0], values[1]);
  assert_true(std::isfinite(values[0]));
  assert_true(std::fabs(values[0] - values[1]) <= 1e-9 * (1.0 + std::fabs(values[0])));
}

// The Voronoi scan's fast distance is Chain::difference(a, b).squaredNorm() bit for bit,
// continuous joints (wrapped) included, far beyond +-pi.
static void test_voronoi_distance_exact(void** s) {
  (void)s;
  auto c = make(Preset::kPrediKCSLong, 1);
  Gen g(2024);
  long differ = 0;
  for (int i = 0; i < 100000; ++i) {
    const Vec a = g.q_within_limits(), b = g.q_within_limits();
    const double ref = c->chain().difference(a, b).squaredNorm();
    const double got = c->predikcs().voronoi_dist2(a, b);
    if (std::memcmp(&ref, &got, sizeof ref) != 0) ++differ;
  }
  std::printf("voronoi distance: %ld of 100000 differ from squaredNorm()\n", differ);
  assert_int_equal(differ, 0);
}

// Empty window: no arm yet -> exactly min-norm, flagged.
static void test_empty_window(void** s) {
  (void)s;
  auto kcs = make(Preset::kPrediKCSLong, 1);
  auto mn = make(Preset::kMinNorm, 1);
  Vec q;
  q << 0, -1.0, 0, 0.95, 0, 1.06, 0;
  Vec6 u;
  u << 0.05, 0, -0.05, 0, 0, 0;
  StepOutput<N> o1, o2;
  kcs->step(input(q, u, 0.1), steps(0), &o1);
  mn->step(input(q, u, 0.1), steps(0), &o2);
  assert_true(o1.flags & kFlagNoTarget);
  assert_memory_equal(o1.qdot.data(), o2.qdot.data(), sizeof(double) * N);
  assert_int_equal(kcs->predikcs().alive_arms(), 0);
}

// Zero twist: zero output even with a nullspace target; stale twist: ramp to rest within the
// acceleration limit, nullspace included.
static void test_zero_and_stale_twist(void** s) {
  (void)s;
  Params p;
  auto c = make(Preset::kPrediKCSLong, 3, &p);
  set_test_goals(c.get());
  Vec q;
  q << 0, -1.0, 0, 0.95, 0, 1.06, 0;
  Vec6 u;
  u << 0.075, 0.0, -0.075, 0, 0, 0;
  StepOutput<N> out;
  double t = 0.0;
  for (int i = 0; i < 20; ++i) {
    t += 0.1;
    c->step(input(q, u, t), steps(2000), &out);
    q += 0.1 * out.qdot;
  }
  assert_false(out.flags & kFlagNoTarget);
  t += 0.1;
  c->step(input(q, Vec6::Zero(), t), steps(100), &out);
  assert_true(out.flags & kFlagZeroTwist);
  assert_true(out.qdot.squaredNorm() == 0.0);
  // Moving again, then the operator stream stops: the twist goes stale.
  for (int i = 0; i < 5; ++i) {
    t += 0.1;
    c->step(input(q, u, t), steps(100), &out);
    q += 0.1 * out.qdot;
  }
  Vec prev = out.qdot;
  assert_true(prev.norm() > 0.05);
  const double last_twist_t = t;
  const double dv = p.accel_limit * p.period_s;
  int k = 0;
  for (; k < 100; ++k) {
    t += 0.1;
    StepInput<N> in = input(q, u, t);
    in.twist_time_s = last_twist_t;
    c->step(in, steps(50), &out);
    if (t - last_twist_t > p.stale_timeout_s) {
      assert_true(out.flags & kFlagStale);
      for (int j = 0; j < N; ++j) assert_true(std::fabs(out.qdot(j) - prev(j)) <= dv + 1e-12);
    }
    prev = out.qdot;
    q += 0.1 * out.qdot;
    if (out.qdot.squaredNorm() == 0.0) break;
  }
  assert_true(k < 100);  // came to rest
}

// Alignment indices at both ends of a rollout, and the window's oldest slot at exactly tau.
static void test_window_edges(void** s) {
  (void)s;
  Params p;
  auto c = make(Preset::kPrediKCSLong, 5, &p);
  set_test_goals(c.get());
  Vec q;
  q << 0, -1.0, 0, 0.95, 0, 1.06, 0;
  Vec6 u;
  u << 0.05, 0.0, 0.0, 0, 0, 0;
  StepOutput<N> out;
  // Arms generated during the first cycle only (t = 0.1), then no more search.
  c->step(input(q, u, 0.1), steps(20000), &out);
  const auto& kcs = c->predikcs();
  const int born = kcs.alive_arms();
  assert_true(born > 5);
  assert_int_equal(kcs.stats().arms_expired, 0);
  // Same state at exactly t = 0.1 + tau: still in the window (an arm's age may equal tau).
  c->step(input(q, Vec6::Zero(), 0.1 + p.tau), steps(0), &out);
  assert_int_equal(kcs.stats().arms_expired, 0);
  // Re-scoring at that age uses alignment index round(3.0/1.0) = 3 and its neighbours 2 and 4;
  // with L = 15 rewards and H = 11, index 4 needs rewards 4..15: out of range, so it must not
  // be used (the original read past the end here). ASan would not see an in-struct overread;
  // the sizes make it explicit instead.
  assert_int_equal(kcs.sizes().steps, 15);
  assert_int_equal(kcs.sizes().horizon_steps, 11);
  assert_int_equal(kcs.sizes().align_states, 5);
  c->search(steps(born + 2));  // re-score every arm at age tau
  // One cycle later they are all expired, and counted.
  c->step(input(q, Vec6::Zero(), 0.2 + p.tau), steps(0), &out);
  assert_true(kcs.stats().arms_expired + kcs.stats().arms_dropped >= static_cast<std::uint64_t>(born));
  assert_true(kcs.stats().arms_expired > 0);
}

// Near the elbow singularity the damped law stays bounded where the undamped one spikes.
static void test_singularity_no_spike(void** s) {
  (void)s;
  auto c = make(Preset::kMinNorm, 1);
  const Chain<N>& ch = c->chain();
  Vec6 u;
  u << 0.075, 0, 0, 0, 0, 0;  // along the stretched arm: the singular direction
  double worst_damped = 0.0, worst_undamped = 0.0;
  for (int i = 0; i <= 400; ++i) {
    const double elbow = 0.4 * std::pow(10.0, -i / 100.0);  // 0.4 .. 4e-5 rad
    Vec q;
    q << 0, 0, 0, elbow, 0, 0, 0;
    ChainEval<N> ev;
    ch.evaluate(q, c->params().damping_max, c->params().damping_manip_threshold, &ev);
    worst_damped = std::fmax(worst_damped, ev.P.solve(u).cwiseAbs().maxCoeff());
    PseudoInverse<N> P;
    if (P.factor(ev.J(), 0.0)) worst_undamped = std::fmax(worst_undamped, P.solve(u).cwiseAbs().maxCoeff());
    StepOutput<N> out;
    c->step(input(q, u, 0.1 * (i + 1)), steps(0), &out);
    for (int j = 0; j < N; ++j) assert_true(std::fabs(out.qdot(j)) <= ch.velocity()[j]);
  }
  std::printf("max |qdot| approaching the elbow singularity: damped %.3g, undamped %.3g rad/s\n",
              worst_damped, worst_undamped);
  assert_true(worst_undamped > 7.8);  // the original's recorded spike is reproduced undamped
  assert_true(worst_damped < 2.0);
}

// A huge nullspace term is shortened, never clamped joint by joint: the end-effector twist is
// exactly the task's, the output stays inside the velocity and acceleration boxes, and with the
// option off the same law saturates and bends the twist (so the test can fail).
static void test_nullspace_scaling(void** s) {
  (void)s;
  for (int on = 1; on >= 0; --on) {
    Params p = preset_params(Preset::kGradientProjection);
    p.gradient_gain = 2000.0;  // a nullspace term of ~10 rad/s at this pose
    p.nullspace_within_limits = on != 0;
    std::unique_ptr<Ctl> c(new Ctl());
    assert_int_equal(static_cast<int>(c->init(p, fetch())), 0);
    Vec q;
    q << 0.3, -0.4, 0.8, 1.2, -0.5, 0.9, 0.2;  // not planar: the gradient has a nullspace part
    Vec6 u;
    u << 0.03, 0.02, -0.03, 0, 0, 0;
    StepOutput<N> out;
    Vec prev = Vec::Zero();
    double worst_leak = 0.0;
    int scaled = 0, saturated = 0;
    for (int i = 0; i < 30; ++i) {
      c->step(input(q, u, 0.1 * (i + 1)), steps(0), &out);
      ChainEval<N> ev;
      c->chain().evaluate(q, 0.0, 0.0, &ev);
      worst_leak = std::fmax(worst_leak, (ev.J() * out.qdot - u).norm());
      scaled += (out.flags & kFlagNullspaceScaled) ? 1 : 0;
      saturated += (out.flags & kFlagSaturated) ? 1 : 0;
      if (on) {
        // Where the task part alone respects the acceleration box, so does the output.
        ChainEval<N> evd;
        c->chain().evaluate(q, p.damping_max, p.damping_manip_threshold, &evd);
        const Vec task = evd.P.solve(u);
        const double dv = p.accel_limit * p.period_s;
        for (int j = 0; j < N; ++j) {
          assert_true(std::fabs(out.qdot(j)) <= c->chain().velocity()[j] + 1e-12);
          if (std::fabs(task(j) - prev(j)) <= dv) assert_true(std::fabs(out.qdot(j) - prev(j)) <= dv + 1e-9);
        }
      }
      prev = out.qdot;  // q held: the gradient stays large, so the velocity box keeps binding
    }
    std::printf("nullspace scaling %s: scaled %d, saturated %d, worst twist error %.3g\n",
                on ? "on" : "off", scaled, saturated, worst_leak);
    if (on) {
      assert_true(scaled > 20);
      assert_int_equal(saturated, 0);
      assert_true(worst_leak < 1e-9);
    } else {
      assert_true(saturated > 20);
      assert_true(worst_leak > 1e-3);
    }
  }
}

static void test_profile_refusals(void** s) {
  (void)s;
  Params p = preset_params(Preset::kPrediKCSLong);
  p.k = Profile::kMaxRollouts + 1;
  Ctl* c = new Ctl();
  assert_int_equal(static_cast<int>(c->init(p, fetch())), static_cast<int>(CoreStatus::kConfigExceedsProfile));
  p = preset_params(Preset::kPrediKCSLong);
  p.h = 100.0;
  assert_int_equal(static_cast<int>(c->init(p, fetch())), static_cast<int>(CoreStatus::kConfigExceedsProfile));
  p = preset_params(Preset::kPrediKCT);
  p.tree_depth = Profile::kMaxTreeDepth + 1;
  assert_int_equal(static_cast<int>(c->init(p, fetch())), static_cast<int>(CoreStatus::kConfigExceedsProfile));
  // Ranges and NaN are the C ABI's configuration table now, not the core's (tests/capi:
  // m_inf_alpha, m_gamma); the core checks only what depends on the profile. A horizon far too
  // long for any profile (or not finite) is refused before its sizes become integers.
  p = preset_params(Preset::kPrediKCSLong);
  p.h = 1e300;
  assert_int_equal(static_cast<int>(c->init(p, fetch())), static_cast<int>(CoreStatus::kConfigExceedsProfile));
  p.h = std::nan("");
  assert_int_equal(static_cast<int>(c->init(p, fetch())), static_cast<int>(CoreStatus::kConfigExceedsProfile));
  // The mcu profile refuses the long-horizon preset's window at k = 16 but takes the presets.
  auto* m = new Controller<ProfileMcu>();
  assert_int_equal(static_cast<int>(m->init(preset_params(Preset::kPrediKCSLong), fetch())), 0);
  assert_int_equal(static_cast<int>(m->init(preset_params(Preset::kPrediKCT), fetch())),
                   static_cast<int>(CoreStatus::kConfigExceedsProfile));  // depth 4 > 3
  delete m;
  delete c;
}

int main(int argc, char** argv) {
  if (argc > 1) g_cycles = std::strtol(argv[1], nullptr, 10);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_empty_window),
      cmocka_unit_test(test_zero_and_stale_twist),
      cmocka_unit_test(test_window_edges),
      cmocka_unit_test(test_singularity_no_spike),
      cmocka_unit_test(test_profile_refusals),
      cmocka_unit_test(test_nullspace_scaling),
      cmocka_unit_test(test_determinism),
      cmocka_unit_test(test_best_hysteresis),
      cmocka_unit_test(test_best_confidence),
      cmocka_unit_test(test_rollouts_through_executor),
      cmocka_unit_test(test_voronoi_distance_exact),
      cmocka_unit_test(test_property_min_norm),
      cmocka_unit_test(test_property_damped),
      cmocka_unit_test(test_property_gradient),
      cmocka_unit_test(test_property_predikcs_short),
      cmocka_unit_test(test_property_predikcs_long),
      cmocka_unit_test(test_property_predikcs_recommended),
      cmocka_unit_test(test_property_predikct),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
