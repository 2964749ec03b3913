// SPDX-License-Identifier: MIT
// The PrediKCS rollout lanes (core/include/pks/rollout_lanes.hpp) against the one-rollout-at-a-
// time search, bit for bit: two controllers, one on the desktop profile (lanes) and one on the
// same profile with lanes turned off, get the same inputs and step budgets over many cycles.
// Every output, every search counter and the rng state must be identical. The runs cover both
// Fetch tips' chain and the Kinova (continuous joints), damping near singularities, velocity
// reversals in the plant, k above the lane count, resets and budgets that end a batch midway
// (settle()). Also: the lane helpers against their scalar originals, and Eigen's summation order.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>

#include "pks/controller.hpp"
#include "pks/lanes.hpp"
#include "pks/rollout_lanes.hpp"
#include "pks/voronoi.hpp"
#include "pks_robots/fetch_gripper.hpp"
#include "pks_robots/kinova_gen3.hpp"

#include "pks_cmocka.h"

using namespace pks;

namespace {

struct ProfileScalar : ProfileDesktop {
  static constexpr bool kRolloutLanes = false;
};
constexpr int N = 7;
using Vec = VecN<N>;
using LaneCtl = Controller<ProfileDesktop>;
using ScalarCtl = Controller<ProfileScalar>;

template <class C>
void set_goals(C* c) {
  Pose g[4];
  const double pts[4][3] = {{0.75, 0.0, -0.55}, {0.3, 0.6, -0.5}, {0.8, -0.4, 0.1}, {0.2, 0.7, 0.1}};
  Mat3 down;
  down << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  for (int i = 0; i < 4; ++i) {
    g[i].p = Vec3(pts[i][0], pts[i][1], pts[i][2]);
    g[i].R = i % 2 == 0 ? down : Mat3::Identity();
  }
  c->operator_model().set_goals(g, 4);
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Case {
  const char* name;
  const RobotModel* robot;
  Params p;
  Vec q0;
  int cycles;
};

// Runs one case; returns the lane batches the lane controller computed.
std::uint64_t compare(const Case& cs, std::uint64_t seed) {
  std::printf("%s: %d cycles, seed %llu\n", cs.name, cs.cycles, static_cast<unsigned long long>(seed));
  std::unique_ptr<LaneCtl> a(new LaneCtl());
  std::unique_ptr<ScalarCtl> b(new ScalarCtl());
  assert_true(a->init(cs.p, cs.robot) == CoreStatus::kOk);
  assert_true(b->init(cs.p, cs.robot) == CoreStatus::kOk);
  set_goals(a.get());
  set_goals(b.get());
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Vec q = cs.q0;
  Vec v = Vec::Zero();
  double t = 0.1;
  long mismatches = 0;
  for (int i = 0; i < cs.cycles; ++i) {
    StepInput<N> in;
    in.q = q;
    in.v = v;
    in.twist.setZero();
    const double r = u01(g);
    if (r > 0.1) {  // mostly a gamepad command; sometimes none
      for (int k = 0; k < 3; ++k) in.twist(k) = 0.075 * (2.0 * u01(g) - 1.0);
      if (r > 0.8) in.twist(3 + (i % 3)) = 0.2 * (2.0 * u01(g) - 1.0);
    }
    in.twist_time_s = t;
    in.now_s = t;
    in.gripper_event = u01(g) < 0.05;
    Budget bud;
    // Budgets that end batches anywhere: a batch of 8 rollouts of L steps is 8 L units.
    bud.steps = static_cast<std::int64_t>(u01(g) * 900.0);
    StepOutput<N> oa, ob;
    a->step(in, bud, &oa);
    b->step(in, bud, &ob);
    for (int j = 0; j < N; ++j) mismatches += !same(oa.qdot(j), ob.qdot(j));
    mismatches += oa.flags != ob.flags;
    mismatches += oa.search_units != ob.search_units;
    if (u01(g) < 0.2) {  // idle-time search between cycles
      Budget idle;
      idle.steps = static_cast<std::int64_t>(u01(g) * 400.0);
      mismatches += a->search(idle) != b->search(idle);
    }
    if (u01(g) < 0.02) {
      a->reset();
      b->reset();
    }
    for (int j = 0; j < N; ++j) {
      v(j) = oa.qdot(j);
      q(j) += cs.p.period_s * oa.qdot(j);
    }
    t += cs.p.period_s;
  }
  const SearchStats& sa = a->predikcs().stats();
  const SearchStats& sb = b->predikcs().stats();
  mismatches += sa.rollout_steps != sb.rollout_steps;
  mismatches += sa.rollouts != sb.rollouts;
  mismatches += sa.arms_completed != sb.arms_completed;
  mismatches += sa.arms_dropped != sb.arms_dropped;
  mismatches += sa.arms_expired != sb.arms_expired;
  mismatches += sa.reevaluations != sb.reevaluations;
  mismatches += sa.voo_uniform != sb.voo_uniform;
  mismatches += sa.voo_gaussian != sb.voo_gaussian;
  mismatches += sa.voo_cell_misses != sb.voo_cell_misses;
  Vec ta, tb;
  double va = 0.0, vb = 0.0;
  const bool ha = a->predikcs().best(&ta, &va), hb = b->predikcs().best(&tb, &vb);
  mismatches += ha != hb;
  if (ha && hb) {
    mismatches += !same(va, vb);
    for (int j = 0; j < N; ++j) mismatches += !same(ta(j), tb(j));
  }
  // The two searches must leave the shared generator in the same state too.
  a->predikcs().settle(&a->rng());
  mismatches += a->rng().next_u64() != b->rng().next_u64();
  std::printf("  %llu arms, %llu rollout steps, %llu lane batches (%llu ended early), "
              "%llu arms with rollouts ahead, %llu of %llu Gaussian draws guessed, "
              "%ld mismatches\n",
              static_cast<unsigned long long>(sa.arms_completed),
              static_cast<unsigned long long>(sa.rollout_steps),
              static_cast<unsigned long long>(sa.lane_batches),
              static_cast<unsigned long long>(sa.lane_settles),
              static_cast<unsigned long long>(sa.lane_ahead),
              static_cast<unsigned long long>(sa.voo_guessed),
              static_cast<unsigned long long>(sa.voo_gaussian), mismatches);
  assert_int_equal(mismatches, 0);
  assert_int_equal(sb.lane_batches, 0);
  // Not vacuous: the lanes ran, and batches were ended midway.
  assert_true(sa.lane_batches > 50);
  assert_true(sa.lane_settles > 5);
  // Where an arm's last batch has free lanes, the next arm's first rollouts are mostly taken
  // from them (pks/rollout_lanes.hpp, "ahead").
  if (cs.p.k % lanes::kLanes != 0) {
    assert_true(sa.lane_ahead > sa.arms_completed / 4);
    assert_true(sa.voo_guessed > sa.voo_gaussian / 4);  // and the guessed VOO draws replayed
  }
  return sa.lane_batches;
}

Vec fetch_start() {
  Vec q;
  q << 0, -1.0, 0, 0.95, 0, 1.06, 0;
  return q;
}

void test_fetch_long_preset(void** state) {
  (void)state;
  Case c{"fetch, long-horizon preset", &robots::fetch_gripper::kModel,
         preset_params(Preset::kPrediKCSLong), fetch_start(), 300};
  c.p.seed = 11;
  compare(c, 101);
}

void test_fetch_on_robot_and_short(void** state) {
  (void)state;
  Case c{"fetch, on-robot preset", &robots::fetch_gripper::kModel,
         preset_params(Preset::kPrediKCSOnRobot), fetch_start(), 200};
  c.p.seed = 12;
  compare(c, 102);
  Case s{"fetch, short-horizon preset", &robots::fetch_gripper::kModel,
         preset_params(Preset::kPrediKCSShort), fetch_start(), 200};
  s.p.seed = 13;
  compare(s, 103);
}

// Near the elbow singularity with damping from a high threshold, a low acceleration limit (the
// plant ramps, and reverses velocity within a step), and k = 16: two batches per arm.
void test_fetch_singular_ramps_two_batches(void** state) {
  (void)state;
  Case c{"fetch, stretched arm, damping, slow plant, k 16", &robots::fetch_gripper::kModel,
         preset_params(Preset::kPrediKCSLong), Vec::Zero(), 200};
  c.q0 << 0.3, 0.0, 0.0, 0.02, 0.0, 0.01, 0.0;
  c.p.seed = 14;
  c.p.k = 16;
  c.p.damping_max = 0.2;
  c.p.damping_manip_threshold = 0.08;
  c.p.accel_limit = 0.3;
  c.p.plant_substep_s = 0.03;
  compare(c, 104);
}

void test_kinova_continuous_joints(void** state) {
  (void)state;
  Case c{"kinova gen3 (continuous joints), long-horizon preset", &robots::kinova_gen3::kModel,
         preset_params(Preset::kPrediKCSLong), Vec::Zero(), 200};
  c.q0 << 3.0, 0.3, -3.1, 1.5, 6.0, 0.8, -7.0;
  c.p.seed = 15;
  c.p.k = 5;
  compare(c, 105);
}

// VOO's cell test: the lane scan (blocks of kLanes slots, started from the block that last
// found a closer slot) and the scalar ring scan against a brute-force answer from
// Chain::difference, on the Kinova (continuous joints wrapped), over a window with dead slots,
// a ring that wraps, and candidates drawn around the best target as VOO draws them. Whether x is
// in the cell must not depend on where the lane scan starts.
void test_voronoi_cells(void** state) {
  (void)state;
  constexpr int kSlots = 64;
  constexpr int W = lanes::kLanes;
  Chain<N> chain;
  assert_true(chain.init(&robots::kinova_gen3::kModel));
  std::unique_ptr<VoronoiCells<N, kSlots, true>> cells(new VoronoiCells<N, kSlots, true>());
  cells->init(chain);
  std::mt19937_64 gen(91);
  std::uniform_real_distribution<double> uni(-4.0, 4.0);
  std::normal_distribution<double> n01;
  Vec target[kSlots];
  bool live[kSlots];
  long inside = 0, outside = 0, outside_not_block0 = 0;
  for (int round = 0; round < 200; ++round) {
    for (int s = 0; s < kSlots; ++s) {  // a new window
      for (int j = 0; j < N; ++j) target[s](j) = uni(gen);
      live[s] = gen() % 5 != 0;
      cells->set_target(s, target[s]);
      cells->set_alive(s, live[s]);
    }
    const int first = static_cast<int>(gen() % kSlots), count = 1 + static_cast<int>(gen() % kSlots);
    const int best = (first + static_cast<int>(gen() % static_cast<unsigned>(count))) % kSlots;
    auto in_ring = [&](int s) { return (s - first + kSlots) % kSlots < count; };
    for (int s = 0; s < kSlots; ++s) {  // the lane scan reads every slot: dead outside the ring
      if (!in_ring(s)) {
        live[s] = false;
        cells->set_alive(s, false);
      }
    }
    for (int it = 0; it < 200; ++it) {
      Vec x;
      const double sigma = it % 3 == 0 ? 2.0 : 0.3;
      for (int j = 0; j < N; ++j) x(j) = target[best](j) + sigma * n01(gen);
      const double db = chain.difference(x, target[best]).squaredNorm();
      bool ref = true, closer_in_block0 = false;
      for (int s = 0; s < kSlots; ++s) {
        if (s == best || !live[s] || !(chain.difference(x, target[s]).squaredNorm() < db)) continue;
        ref = false;
        if (s / W == 0) closer_in_block0 = true;
      }
      const bool lane = cells->in_cell(x, target[best], best, first, count, true);
      const bool scalar = cells->in_cell(x, target[best], best, first, count, false);
      if (lane != ref || scalar != ref) {
        std::printf("voronoi: round %d query %d: reference %d, lane scan %d, scalar scan %d\n",
                    round, it, ref, lane, scalar);
        fail();
      }
      if (ref) {
        ++inside;
      } else {
        ++outside;
        if (!closer_in_block0) ++outside_not_block0;
      }
    }
  }
  std::printf("voronoi: %ld candidates inside the cell, %ld outside (%ld with no closer slot in "
              "the first block)\n", inside, outside, outside_not_block0);
  assert_true(inside > 1000 && outside > 1000 && outside_not_block0 > 500);
}

// The helpers against the scalar functions they stand for.
void test_lane_helpers(void** state) {
  (void)state;
  using lanes::V;
  constexpr int W = lanes::kLanes;
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> wide(-40.0, 40.0);
  long bad = 0;
  for (int it = 0; it < 20000; ++it) {
    double x[W], y[W];
    for (int l = 0; l < W; ++l) {
      x[l] = wide(g) * (it % 3 == 0 ? 1e-3 : 1.0);
      y[l] = wide(g);
    }
    if (it % 7 == 1) x[1] = wide(g) * 1.2e4;  // sincos's reduction at large k, either sign, and past its range
    if (it % 97 == 0) x[2] = kPi;  // the range test's edges
    if (it % 89 == 0) x[3] = -kPi;
    // atan2's special cases: signed zeros, ratios beyond 2^60 either way, the interval edges.
    // NaN and infinities too (atan2's guards run only where some lane needs one).
    const double special[] = {0.0, -0.0, 1e-300, -1e-300, 1e300, -1e300, 0.4375, 0.6875, 1.1875, 2.4375, -1.0,
                              NAN, HUGE_VAL, -HUGE_VAL};
    constexpr int kSpecial = sizeof(special) / sizeof(special[0]);
    if (it % 5 == 0) {
      x[4] = special[it % kSpecial];
      y[5] = special[(it / 5) % kSpecial];
      x[6] = special[(it / 7) % kSpecial];
      y[6] = special[(it / 3) % kSpecial];
      y[7] = x[7] * special[(it / 11) % kSpecial];
    }
    const V vx = lanes::load(x), vy = lanes::load(y);
    const V w = lanes::wrap_angle(vx), a = lanes::vabs(vx), s = lanes::vsqrt(lanes::vabs(vy));
    double yt[W];  // vtrunc's domain: |x| < 2^63 (the plant never passes more)
    for (int l = 0; l < W; ++l) yt[l] = std::fabs(y[l]) < 1e18 ? y[l] : 0.5;
    const V t = lanes::vtrunc(lanes::load(yt)), at = lanes::vatan2(vy, vx);
    V sn, cs;
    lanes::vsincos(vx, &sn, &cs);
    for (int l = 0; l < W; ++l) {
      bad += !same(w[l], wrap_angle(x[l]));
      bad += !same(a[l], std::fabs(x[l]));
      bad += !same(s[l], std::sqrt(std::fabs(y[l])));
      bad += !same(t[l], static_cast<double>(static_cast<long>(yt[l])));
      bad += !same(at[l], math::atan2(y[l], x[l]));
      double ss, cc;
      math::sincos(x[l], &ss, &cc);
      bad += !same(sn[l], ss) + !same(cs[l], cc);
    }
    // pack: the set lanes in order (into memory the vector came from, as normals_from_rng does).
    const unsigned b = static_cast<unsigned>(g()) & ((1u << W) - 1u);
    double buf[2 * W];
    std::uint16_t idx[W];
    for (int l = 0; l < W; ++l) buf[W / 2 + l] = y[l];
    const int c = lanes::pack(b, lanes::load(buf + W / 2), 100 * it % 60000, buf, idx);
    int e = 0;
    for (int l = 0; l < W; ++l) {
      if (!((b >> l) & 1u)) continue;
      bad += !same(buf[e], y[l]) + (idx[e] != 100 * it % 60000 + l);
      ++e;
    }
    bad += c != e;
  }
  std::printf("lane helpers vs scalar: %ld differing values\n", bad);
  assert_int_equal(bad, 0);
}

// The lanes' normals and log against Rng::normal_from_bits and math::log, over random words and
// the words at the tails' edges.
void test_lane_normals_and_log(void** state) {
  (void)state;
  std::mt19937_64 g(9);
  long bad = 0;
  for (int it = 0; it < 20000; ++it) {
    std::uint64_t w[13];
    for (int i = 0; i < 13; ++i) w[i] = g();
    if (it % 7 == 0) w[3] = 0;                      // u = 2^-54, the smallest
    if (it % 11 == 0) w[4] = ~0ULL;                 // u just below 1
    if (it % 13 == 0) w[5] = static_cast<std::uint64_t>(0.02425 * 0x1.0p64);  // the tail's edge
    if (it % 17 == 0) w[1] = 0xffffffffULL << 11;    // a low half of all ones
    if (it % 19 == 0) w[2] = 1ULL << 43;             // the high half's lowest bit alone
    double n[13];
    LaneOps<N>::normals(w, 13, n);  // one full group and one padded group
    for (int i = 0; i < 13; ++i) {
      bad += !same(n[i], Rng::normal_from_bits(w[i]));
      bad += !std::isfinite(n[i]);  // the top word once gave inf / inf
    }
    // The words' top 53 bits as doubles, by both conversions (the AVX2 variant's halves and the
    // native one), against the scalar cast.
    lanes::Mask wm, tm;
    __builtin_memcpy(&wm, w, sizeof wm);
    for (int l = 0; l < lanes::kLanes; ++l) tm[l] = static_cast<std::int64_t>(w[l] >> 11);
    const lanes::V t1 = lanes::top53(wm), t2 = lanes::u53_to_double(tm);
    for (int l = 0; l < lanes::kLanes; ++l) {
      const double ref = static_cast<double>(w[l] >> 11);
      bad += !same(t1[l], ref);
      bad += !same(t2[l], ref);
    }
    double x[lanes::kLanes];
    for (int l = 0; l < lanes::kLanes; ++l) x[l] = Rng::uniform_open(w[l]) * (it % 2 ? 1.0 : 1e-10);
    const lanes::V lg = lanes::vlog(lanes::load(x));
    for (int l = 0; l < lanes::kLanes; ++l) bad += !same(lg[l], math::log(x[l]));
  }
  // The tail formula on the zeros that AVX-512's pack leaves past the packed lanes (computed,
  // then discarded, by normals_from_rng): finite.
  const lanes::V tz = LaneOps<N>::tail_value(lanes::splat(0.0));
  for (int l = 0; l < lanes::kLanes; ++l) bad += !std::isfinite(tz[l]);
  std::printf("lane normals and log vs scalar: %ld differing values\n", bad);
  assert_int_equal(bad, 0);
}

// rotation_log<V> against rotation_log(Mat3) per lane, and the scalar one against the Eigen
// formula it replaced (s.norm(), trace(), th / (2 sn) s) and against rotation_exp: random
// rotations, tiny ones (the series) and ones at and near pi (the axis from the diagonal), mixed
// within one vector.
Vec3 eigen_rotation_log(const Mat3& R) {
  const Vec3 s(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double sn = 0.5 * s.norm();
  const double cs = 0.5 * (R.trace() - 1.0);
  const double th = math::atan2(sn, cs);
  if (sn < 1e-9 && cs < 0.0) return rotation_log_near_pi(R, th);
  if (sn < 1e-12) return 0.5 * s;
  return (th / (2.0 * sn)) * s;
}
void test_rotation_log_lanes(void** state) {
  (void)state;
  constexpr int W = lanes::kLanes;
  std::mt19937_64 g(10);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  long bad = 0, near_pi = 0, tiny = 0;
  double worst = 0.0;
  for (int it = 0; it < 5000; ++it) {
    double R[9][W];
    Mat3 Rs[W];
    for (int l = 0; l < W; ++l) {
      Vec3 axis(n01(g), n01(g), n01(g));
      axis.normalize();
      const int kind = static_cast<int>(g() % 4);
      const double th = kind == 0   ? kPi * u01(g)
                        : kind == 1 ? kPi - 1e-11 * u01(g)  // at and near pi
                        : kind == 2 ? 1e-13 * u01(g)        // the series
                                    : kPi;
      Rs[l] = rotation_exp(Vec3(th * axis));
      for (int i = 0; i < 9; ++i) R[i][l] = Rs[l].data()[i];
    }
    lanes::V M[9], w[3];
    for (int i = 0; i < 9; ++i) M[i] = lanes::load(R[i]);
    rotation_log<lanes::V>(M, w);
    for (int l = 0; l < W; ++l) {
      const Vec3 ws = rotation_log(Rs[l]), we = eigen_rotation_log(Rs[l]);
      for (int i = 0; i < 3; ++i) bad += !same(w[i][l], ws(i)) + !same(ws(i), we(i));
      const Vec3 sk(Rs[l](2, 1) - Rs[l](1, 2), Rs[l](0, 2) - Rs[l](2, 0), Rs[l](1, 0) - Rs[l](0, 1));
      near_pi += 0.5 * sk.norm() < 1e-9 && Rs[l].trace() < 1.0;
      tiny += 0.5 * sk.norm() < 1e-12 && Rs[l].trace() > 1.0;
      const double err = (rotation_exp(ws) - Rs[l]).cwiseAbs().maxCoeff();
      if (err > worst) worst = err;
    }
  }
  std::printf("rotation_log lanes vs scalar vs Eigen: %ld differing values (%ld near pi, %ld tiny), "
              "worst |exp(log R) - R| %.3g\n", bad, near_pi, tiny, worst);
  assert_int_equal(bad, 0);
  assert_true(near_pi > 1000 && tiny > 1000);  // both rare branches ran in many vectors
  assert_true(worst < 1e-9);
}

// Halves<0, n> is the order Eigen's fixed-size products and norms sum in.
void test_halves_is_eigen_order(void** state) {
  (void)state;
  std::mt19937_64 g(8);
  std::normal_distribution<double> n01;
  long bad = 0;
  for (int it = 0; it < 20000; ++it) {
    Eigen::Matrix<double, 6, 7> J;
    Eigen::Matrix<double, 7, 1> z;
    Eigen::Matrix<double, 6, 1> x;
    for (int i = 0; i < 42; ++i) J.data()[i] = n01(g) * std::exp(3.0 * n01(g));
    for (int i = 0; i < 7; ++i) z(i) = n01(g) * std::exp(3.0 * n01(g));
    for (int i = 0; i < 6; ++i) x(i) = n01(g) * std::exp(3.0 * n01(g));
    const Eigen::Matrix<double, 6, 1> Jz = J * z;
    const Eigen::Matrix<double, 7, 1> Jtx = J.transpose() * x;
    for (int r = 0; r < 6; ++r) {
      double t[7];
      for (int k = 0; k < 7; ++k) t[k] = J(r, k) * z(k);
      bad += !same(Jz(r), lanes::Halves<0, 7>::of(t));
    }
    for (int k = 0; k < 7; ++k) {
      double t[6];
      for (int r = 0; r < 6; ++r) t[r] = J(r, k) * x(r);
      bad += !same(Jtx(k), lanes::Halves<0, 6>::of(t));
    }
    double sq[6];
    for (int i = 0; i < 6; ++i) sq[i] = x(i) * x(i);
    bad += !same(x.squaredNorm(), lanes::Halves<0, 6>::of(sq));
  }
  std::printf("Halves vs Eigen: %ld differing sums\n", bad);
  assert_int_equal(bad, 0);
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lane_helpers),
      cmocka_unit_test(test_voronoi_cells),
      cmocka_unit_test(test_halves_is_eigen_order),
      cmocka_unit_test(test_lane_normals_and_log),
      cmocka_unit_test(test_rotation_log_lanes),
      cmocka_unit_test(test_fetch_long_preset),
      cmocka_unit_test(test_fetch_on_robot_and_short),
      cmocka_unit_test(test_fetch_singular_ramps_two_batches),
      cmocka_unit_test(test_kinova_continuous_joints),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
