// Intrusive tests of core/ math that needs no robot: angle wrapping, pose distance,
// pseudoinverse and nullspace properties on random Jacobians.
#include <cmath>
#include <cstdio>
#include <random>

#include "pks/kinematics.hpp"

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
  for (int k = -50; k <= 50; ++k) {
    const double w = wrap_angle(0.3 + k * kTwoPi);
    assert_true(std::fabs(w - 0.3) < 1e-12);
    assert_true(w >= -kPi && w <= kPi);
  }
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_joint_difference_negative_unwrap),
      cmocka_unit_test(test_pose_distance),
      cmocka_unit_test(test_pinv_and_nullspace_random),
      cmocka_unit_test(test_singular_jacobian),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
