// SPDX-License-Identifier: MIT
// Intrusive tests of core/ math that needs no robot: angle wrapping, pose distance,
// pseudoinverse and nullspace properties on random Jacobians.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "pks/kinematics.hpp"
#include "pks/math.hpp"

#include "pks_cmocka.h"  // last: see the header

using namespace pks;

static void test_joint_difference_negative_unwrap(void** state) {
  (void)state;
  // The original's defect: a -6.0 rad raw difference unwrapped to 12.28 rad. The shortest
  // signed difference is 2 pi - 6.0 = +0.2832.
  const double d = joint_difference(-3.0, 3.0, JointType::kContinuous);
  assert_true(std::fabs(d - (kTwoPi - 6.0)) < 1e-15);
  assert_true(std::fabs(joint_difference(3.0, -3.0, JointType::kContinuous) + (kTwoPi - 6.0)) < 1e-15);
  // Bounded joints are never wrapped.
  assert_true(joint_difference(-3.0, 3.0, JointType::kRevolute) == -6.0);
  // The fast wrap agrees with the exact remainder.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1e4, 1e4);
  for (int i = 0; i < 100000; ++i) {
    const double x = i % 2 ? U(rng) : U(rng) * 1e-3;
    const double w = wrap_angle(x);
    assert_true(w >= -kPi && w <= kPi);
    const double e = std::remainder(x, kTwoPi);
    assert_true(std::fabs(w - e) < 1e-11 || std::fabs(std::fabs(w - e) - kTwoPi) < 1e-11);
  }
  for (int k = -50; k <= 50; ++k) {
    const double w = wrap_angle(0.3 + k * kTwoPi);
    assert_true(std::fabs(w - 0.3) < 1e-12);
    assert_true(w >= -kPi && w <= kPi);
  }
}

// pks::math::sincos within 2 ulp of glibc's correctly rounded sin and cos.
static void test_sincos_accuracy(void** state) {
  (void)state;
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 1000000; ++i) {
    const double scale = i % 3 == 0 ? 3.9e5 : (i % 3 == 1 ? 10.0 : 1e-3);
    const double x = U(rng) * scale;
    double s, c;
    math::sincos(x, &s, &c);
    const double es = std::sin(x), ec = std::cos(x);
    const double us = std::fabs(s - es) / (std::nextafter(std::fabs(es), 1e300) - std::fabs(es));
    const double uc = std::fabs(c - ec) / (std::nextafter(std::fabs(ec), 1e300) - std::fabs(ec));
    worst = std::fmax(worst, std::fmax(us, uc));
  }
  std::printf("sincos: worst %.2f ulp over 1e6 arguments up to 3.9e5 rad\n", worst);
  assert_true(worst <= 2.0);
  double s, c;
  math::sincos(1e7, &s, &c);  // beyond the reduction's range: libm fallback
  assert_true(s == std::sin(1e7) && c == std::cos(1e7));
}

// pks::math::exp, log and atan2 within 1 ulp of glibc, and their special cases.
static double ulps(double a, double e) {
  if (a == e) return 0.0;
  return std::fabs(a - e) / (std::nextafter(std::fabs(e), 1e308) - std::fabs(e));
}

static void test_exp_log_atan2(void** state) {
  (void)state;
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double we = 0, wl = 0, wa = 0;
  for (int i = 0; i < 1000000; ++i) {
    const double x = i % 2 ? -745.0 + 1454.0 * U(rng) : 20.0 * (U(rng) - 0.5);
    we = std::fmax(we, ulps(math::exp(x), std::exp(x)));
    const double y = i % 3 ? std::exp(1400.0 * (U(rng) - 0.5)) : 3.0 * U(rng) + 1e-300;
    wl = std::fmax(wl, ulps(math::log(y), std::log(y)));
    const double a = (U(rng) - 0.5) * std::exp(40.0 * (U(rng) - 0.5));
    const double b = (U(rng) - 0.5) * std::exp(40.0 * (U(rng) - 0.5));
    wa = std::fmax(wa, ulps(math::atan2(a, b), std::atan2(a, b)));
  }
  std::printf("exp %.2f, log %.2f, atan2 %.2f ulp (worst over 1e6 arguments)\n", we, wl, wa);
  assert_true(we <= 1.0 && wl <= 1.0 && wa <= 1.0);
  assert_true(math::exp(0.0) == 1.0 && math::log(1.0) == 0.0);
  assert_true(math::exp(800.0) == HUGE_VAL && math::exp(-800.0) == 0.0);
  assert_true(math::log(0.0) == -HUGE_VAL && std::isnan(math::log(-1.0)));
  assert_true(ulps(math::log(4.9e-324), std::log(4.9e-324)) <= 1.0);  // subnormal
  assert_true(ulps(math::log(1.7e-310), std::log(1.7e-310)) <= 1.0);
  assert_true(math::atan2(0.0, -1.0) == std::atan2(0.0, -1.0));
  assert_true(math::atan2(-0.0, -1.0) == std::atan2(-0.0, -1.0));
  assert_true(math::atan2(1.0, 0.0) == std::atan2(1.0, 0.0));
  assert_true(math::atan2(0.0, 0.0) == 0.0);
}

static void test_pose_distance(void** state) {
  (void)state;
  const Vec3 p(0.1, 0.2, 0.3);
  const Quat r(Eigen::AngleAxisd(0.4, Vec3(0, 0, 1)));
  assert_true(pose_distance(p, r, p, r) == 0.0);
  const Vec3 p2 = p + Vec3(0.0, 0.0, 0.5);
  assert_true(std::fabs(pose_distance(p, r, p2, r) - 2.67 * 0.5) < 1e-15);
  const Quat r2 = r * Quat(Eigen::AngleAxisd(0.25, Vec3(1, 0, 0)));
  assert_true(std::fabs(pose_distance(p, r, p, r2) - 0.25) < 1e-14);
  // q and -q are the same rotation.
  Quat r3 = r;
  r3.coeffs() = -r3.coeffs();
  assert_true(pose_distance(p, r, p, r3) < 1e-15);
  // Tiny angles keep their digits (2 acos would give ~1e-8 noise here).
  const Quat r4 = r * Quat(Eigen::AngleAxisd(1e-9, Vec3(0, 1, 0)));
  assert_true(std::fabs(quaternion_angle(r, r4) - 1e-9) < 1e-18);
}

static void test_pinv_and_nullspace_random(void** state) {
  (void)state;
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> n01;
  for (int trial = 0; trial < 2000; ++trial) {
    Jacobian<7> J;
    for (int i = 0; i < J.size(); ++i) J(i) = n01(rng);
    PseudoInverse<7> P;
    assert_true(P.factor(J));
    Vec6 u;
    for (int i = 0; i < 6; ++i) u(i) = n01(rng);
    const VecN<7> qd = P.solve(u);
    assert_true((J * qd - u).norm() < 1e-10 * (1.0 + u.norm()));
    VecN<7> z;
    for (int i = 0; i < 7; ++i) z(i) = n01(rng);
    const VecN<7> zn = P.project_nullspace(z);
    assert_true((J * zn).norm() < 1e-10 * (1.0 + z.norm()));
    // Idempotent, and orthogonal to the row space (min-norm solution is orthogonal to it).
    assert_true((P.project_nullspace(zn) - zn).norm() < 1e-10 * (1.0 + z.norm()));
    assert_true(std::fabs(zn.dot(qd)) < 1e-9 * (1.0 + z.norm() * qd.norm()));
    // The one-solve form of eq. 10 equals the two-solve form, damped or not.
    const VecN<7> f1 = P.solve(u) + P.project_nullspace(z);
    assert_true((P.solve_with_nullspace(u, z) - f1).norm() < 1e-12 * (1.0 + f1.norm()));
    // Explicit matrix agrees with solve(), and J J^+ = I.
    const JacobianPinv<7> Jp = P.matrix();
    assert_true((Jp * u - qd).norm() < 1e-10 * (1.0 + qd.norm()));
    assert_true(((J * Jp) - Mat6::Identity()).norm() < 1e-9);
    // Manipulability equals sqrt(det(J J^T)).
    const double m_ref = std::sqrt((J * J.transpose()).determinant());
    assert_true(std::fabs(P.manipulability() - m_ref) < 1e-9 * m_ref);
  }
}

static void test_singular_jacobian(void** state) {
  (void)state;
  Jacobian<7> J = Jacobian<7>::Zero();
  J(0, 0) = 1.0;  // rank 1
  PseudoInverse<7> P;
  assert_false(P.factor(J, 0.0));
  assert_true(manipulability<7>(J) == 0.0);
  // Damping makes it well-posed and bounded: |J^T (JJ^T + l^2)^-1 u| <= |u| / (2 l).
  assert_true(P.factor(J, 0.01));
  Vec6 u = Vec6::Ones();
  assert_true(P.solve(u).norm() <= u.norm() / (2.0 * 0.1) + 1e-12);
}

static bool same_bits(const double* a, const double* b, int n) {
  return std::memcmp(a, b, sizeof(double) * static_cast<size_t>(n)) == 0;
}

// jacobian_times / jacobian_transpose_times give Eigen's own products' bits (the library's
// builds are all EIGEN_DONT_VECTORIZE, as this test's), signed zeros and exact zeros included.
template <int N>
static void check_products_bits(std::mt19937_64* rng) {
  std::normal_distribution<double> n01;
  std::uniform_int_distribution<int> pick(0, 5);
  auto draw = [&]() {
    const int k = pick(*rng);
    return k == 0 ? 0.0 : (k == 1 ? -0.0 : n01(*rng) * std::ldexp(1.0, pick(*rng) * 7 - 14));
  };
  for (int trial = 0; trial < 3000; ++trial) {
    Jacobian<N> J;
    VecN<N> x;
    Vec6 y;
    for (int i = 0; i < J.size(); ++i) J(i) = draw();
    for (int i = 0; i < N; ++i) x(i) = draw();
    for (int i = 0; i < 6; ++i) y(i) = draw();
    const Vec6 a = jacobian_times<N>(J, x), ea = J * x;
    const VecN<N> b = jacobian_transpose_times<N>(J, y), eb = J.transpose() * y;
    assert_true(same_bits(a.data(), ea.data(), 6));
    assert_true(same_bits(b.data(), eb.data(), N));
  }
}

static void check_mat3_bits(std::mt19937_64* rng) {
  std::normal_distribution<double> n01;
  std::uniform_int_distribution<int> pick(0, 5);
  for (int trial = 0; trial < 3000; ++trial) {
    Mat3 A, B;
    for (int i = 0; i < 9; ++i) {
      const int k = pick(*rng);
      A(i) = k == 0 ? 0.0 : (k == 1 ? -0.0 : n01(*rng));
      B(i) = k == 2 ? -0.0 : n01(*rng) * std::ldexp(1.0, pick(*rng) * 5 - 12);
    }
    const Mat3 C = mat3_times(A, B), E = A * B;
    assert_true(same_bits(C.data(), E.data(), 9));
    // rotation_exp's b * (K * K), which Eigen evaluates as (b K) K.
    const double b = n01(*rng);
    const Mat3 bA = b * A;
    const Mat3 F = mat3_times(bA, A), G = b * (A * A);
    assert_true(same_bits(F.data(), G.data(), 9));
  }
}

static void test_products_match_eigen_bits(void** state) {
  (void)state;
  std::mt19937_64 rng(777);
  check_products_bits<6>(&rng);
  check_products_bits<7>(&rng);
  check_products_bits<8>(&rng);
  check_mat3_bits(&rng);
}

// refactor(d2) after factor(J, e2) gives factor(J, d2)'s bits, also after a failed factor.
static void test_refactor_bits(void** state) {
  (void)state;
  std::mt19937_64 rng(4242);
  std::normal_distribution<double> n01;
  for (int trial = 0; trial < 2000; ++trial) {
    Jacobian<7> J;
    for (int i = 0; i < J.size(); ++i) J(i) = n01(rng);
    if (trial % 4 == 0) J.row(trial % 6).setZero();  // singular: the undamped factor fails
    const double d2 = trial % 3 == 0 ? 0.0 : 1e-3 * (1 + trial % 7);
    PseudoInverse<7> A, B;
    const bool ok_a = A.factor(J, d2);
    B.factor(J, 0.0);
    const bool ok_b = B.refactor(d2);
    assert_true(ok_a == ok_b);
    if (!ok_a) continue;
    Vec6 u;
    VecN<7> z;
    for (int i = 0; i < 6; ++i) u(i) = n01(rng);
    for (int i = 0; i < 7; ++i) z(i) = n01(rng);
    const VecN<7> sa = A.solve(u), sb = B.solve(u);
    const VecN<7> pa = A.project_nullspace(z), pb = B.project_nullspace(z);
    const double ma = A.manipulability(), mb = B.manipulability();
    assert_true(same_bits(sa.data(), sb.data(), 7));
    assert_true(same_bits(pa.data(), pb.data(), 7));
    assert_true(same_bits(&ma, &mb, 1));
    assert_true(A.damping2() == B.damping2());
  }
}

// refactor_weighted(w, d2) after factor(J) solves as factor(W J, d2) does, W = diag(1,1,1,w,w,w)
// (to rounding: W J J^T W is formed from the kept J J^T); the undamped weighted solve of W u is
// J's own minimum-norm solve of u (W J qdot = W u is J qdot = u), and the damped one keeps the
// nullspace of J.
static void test_refactor_weighted(void** state) {
  (void)state;
  std::mt19937_64 rng(2323);
  std::normal_distribution<double> n01;
  double worst_w = 0.0, worst_u = 0.0, worst_n = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    Jacobian<7> J;
    for (int i = 0; i < J.size(); ++i) J(i) = n01(rng);
    const double w = 0.2 + 0.1 * (trial % 9), d2 = trial % 2 ? 0.0 : 2.5e-3;
    Jacobian<7> WJ = J;
    WJ.bottomRows<3>() *= w;
    Vec6 u;
    VecN<7> z;
    for (int i = 0; i < 6; ++i) u(i) = n01(rng);
    for (int i = 0; i < 7; ++i) z(i) = n01(rng);
    Vec6 wu = u;
    wu.tail<3>() *= w;
    PseudoInverse<7> A, B, C;
    assert_true(A.factor(J, 0.0));
    assert_true(A.refactor_weighted(w, d2));
    assert_true(B.factor(WJ, d2));
    assert_true(C.factor(J, 0.0));
    const VecN<7> sa = A.solve(wu), sb = B.solve(wu);
    worst_w = std::fmax(worst_w, (sa - sb).norm() / (1.0 + sb.norm()));
    assert_true((sa - sb).norm() <= 1e-10 * (1.0 + sb.norm()));
    if (d2 == 0.0) {
      const VecN<7> sc = C.solve(u);
      worst_u = std::fmax(worst_u, (sa - sc).norm() / (1.0 + sc.norm()));
      assert_true((sa - sc).norm() <= 1e-9 * (1.0 + sc.norm()));
    }
    // The nullspace of W J is J's: the weighted projection against the weighted factor's own
    // (B), and undamped against J's (C).
    const VecN<7> pa = A.project_nullspace(z, 2), pb = B.project_nullspace(z, 2);
    worst_n = std::fmax(worst_n, (pa - pb).norm() / (1.0 + pb.norm()));
    assert_true((pa - pb).norm() <= 1e-10 * (1.0 + pb.norm()));
    if (d2 == 0.0) {
      const VecN<7> pc = C.project_nullspace(z, 2);
      assert_true((pa - pc).norm() <= 1e-9 * (1.0 + pc.norm()));
    }
  }
  std::printf("refactor_weighted: worst against factor(W J) %.2e, undamped against J's own %.2e, "
              "projection %.2e\n", worst_w, worst_u, worst_n);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_joint_difference_negative_unwrap),
      cmocka_unit_test(test_pose_distance),
      cmocka_unit_test(test_sincos_accuracy),
      cmocka_unit_test(test_exp_log_atan2),
      cmocka_unit_test(test_pinv_and_nullspace_random),
      cmocka_unit_test(test_singular_jacobian),
      cmocka_unit_test(test_products_match_eigen_bits),
      cmocka_unit_test(test_refactor_bits),
      cmocka_unit_test(test_refactor_weighted),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
