// SPDX-License-Identifier: MIT
// The generated robots: golden poses, URDF metadata, the registry, and self-consistency of the
// emitted code (fk_jacobian == fk + jacobian; Jacobian == central differences of fk). Every
// robot of robots/robots.txt and the tests/robots/fixtures/mixed.urdf fixture (generated at
// build time) link into this one binary, which is also the no-clash check for the namespaces.
// The KDL comparison lives in tests/kdl/.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "pks/lanes.hpp"
#include "pks_robots/fetch_gripper.hpp"
#include "pks_robots/fetch_wrist.hpp"
#include "pks_robots/kinova_gen3.hpp"
#include "pks_robots/mixed_fixture.hpp"
#include "pks_robots/registry.hpp"

#include "pks_cmocka.h"  // last: see the header

namespace {

constexpr unsigned kSeed = 20240611u;
constexpr int kMaxDof = 8;

const pks::RobotModel* const kEveryModel[] = {
    &pks::robots::fetch_gripper::kModel,
    &pks::robots::fetch_wrist::kModel,
    &pks::robots::kinova_gen3::kModel,
    &pks::robots::mixed_fixture::kModel,
};

bool near(double a, double b, double tol) { return std::fabs(a - b) <= tol; }

// Random q inside the limits (continuous joints in [-pi, pi]), so the checks visit the poses a
// controller sees.
void random_q(const pks::RobotModel& m, std::mt19937_64& rng, double* q) {
  for (int j = 0; j < m.dof; ++j) {
    double lo = m.lower[j], hi = m.upper[j];
    if (std::isinf(lo)) lo = -3.14159;
    if (std::isinf(hi)) hi = 3.14159;
    q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
}

void assert_zero_pose(const pks::RobotModel& m, double x, double y, double z) {
  const double q[kMaxDof] = {0, 0, 0, 0, 0, 0, 0, 0};
  double pos[3], rot[9];
  m.fk(q, pos, rot);
  std::printf("%s at q=0: %.17g %.17g %.17g\n", m.name, pos[0], pos[1], pos[2]);
  // One rounding of the folded offsets (0.34858 + 0.06 is 0.4085799999999999 in doubles).
  assert_true(near(pos[0], x, 1e-15));
  assert_true(near(pos[1], y, 1e-15));
  assert_true(near(pos[2], z, 1e-15));
  // Every origin on the Fetch arm has rpy 0, and sin(0) = 0, cos(0) = 1 exactly.
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) assert_true(rot[3 * c + r] == (r == c ? 1.0 : 0.0));
}

void test_fetch_gripper_zero_pose(void** state) {
  (void)state;
  // x: 0.119525 + 0.117 + 0.219 + 0.133 + 0.197 + 0.1245 + 0.1385 + 0.16645; z: 0.34858 + 0.06.
  assert_zero_pose(pks::robots::fetch_gripper::kModel, 1.214975, 0.0, 0.40858);
}

void test_fetch_wrist_zero_pose(void** state) {
  (void)state;
  // As fetch_gripper without the 0.16645 gripper offset (ARM.md: 0.96165 in base_link).
  assert_zero_pose(pks::robots::fetch_wrist::kModel, 1.048525, 0.0, 0.40858);
}

void test_fetch_gripper_metadata(void** state) {
  (void)state;
  const pks::RobotModel& m = pks::robots::fetch_gripper::kModel;
  static_assert(pks::robots::fetch_gripper::kDof == 7, "Fetch arm has 7 joints");
  assert_int_equal(m.dof, 7);
  assert_string_equal(m.name, "fetch_gripper");
  assert_string_equal(m.source, "shared/robots/fetch/fetch.urdf");
  assert_string_equal(m.root_link, "torso_lift_link");
  assert_string_equal(m.tip_link, "gripper_link");
  const char* const names[7] = {"shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint",
                                "elbow_flex_joint",   "forearm_roll_joint",  "wrist_flex_joint",
                                "wrist_roll_joint"};
  const pks::JointType R = pks::JointType::kRevolute, C = pks::JointType::kContinuous;
  const pks::JointType types[7] = {R, R, C, R, C, R, C};
  // ARM.md; the continuous joints have no position limits at all.
  const double inf = HUGE_VAL;
  const double lower[7] = {-1.6056, -1.221, -inf, -2.251, -inf, -2.16, -inf};
  const double upper[7] = {1.6056, 1.518, inf, 2.251, inf, 2.16, inf};
  const double velocity[7] = {1.256, 1.454, 1.571, 1.521, 1.571, 2.268, 2.268};
  for (int j = 0; j < 7; ++j) {
    assert_string_equal(m.joint_names[j], names[j]);
    assert_true(m.joint_types[j] == types[j]);
    assert_true(m.lower[j] == lower[j]);
    assert_true(m.upper[j] == upper[j]);
    assert_true(m.velocity[j] == velocity[j]);
  }
  const pks::RobotModel& w = pks::robots::fetch_wrist::kModel;
  assert_int_equal(w.dof, 7);
  assert_string_equal(w.tip_link, "wrist_roll_link");
  for (int j = 0; j < 7; ++j) assert_string_equal(w.joint_names[j], names[j]);
}

void test_kinova_metadata(void** state) {
  (void)state;
  const pks::RobotModel& m = pks::robots::kinova_gen3::kModel;
  assert_int_equal(m.dof, 7);
  assert_string_equal(m.root_link, "base_link");
  assert_string_equal(m.tip_link, "end_effector_link");
  assert_string_equal(m.source, "shared/robots/kinova_gen3/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf");
  const double bound[7] = {0, 2.24, 0, 2.57, 0, 2.09, 0};
  const double velocity[7] = {1.3963, 1.3963, 1.3963, 1.3963, 1.2218, 1.2218, 1.2218};
  for (int j = 0; j < 7; ++j) {
    char name[16];
    std::snprintf(name, sizeof name, "joint_%d", j + 1);
    assert_string_equal(m.joint_names[j], name);
    assert_true(m.velocity[j] == velocity[j]);
    if (j % 2 == 0) {  // joint_1, 3, 5, 7: continuous, <limit> has no lower/upper
      assert_true(m.joint_types[j] == pks::JointType::kContinuous);
      assert_true(std::isinf(m.lower[j]) && m.lower[j] < 0);
      assert_true(std::isinf(m.upper[j]) && m.upper[j] > 0);
    } else {
      assert_true(m.joint_types[j] == pks::JointType::kRevolute);
      assert_true(m.lower[j] == -bound[j]);
      assert_true(m.upper[j] == bound[j]);
    }
  }
  // Sanity of the zero pose: the arm stands straight up; its height is the sum of the z offsets
  // (0.15643 + 0.12838 + 0.21038 + 0.21038 + 0.20843 + 0.10593 + 0.10593 + 0.061525 = 1.187385) up
  // to the URDF's 1.5708 / 3.1416 being a few micro-radians off pi/2 and pi.
  const double q[7] = {0, 0, 0, 0, 0, 0, 0};
  double pos[3], rot[9];
  m.fk(q, pos, rot);
  std::printf("kinova_gen3 at q=0: %.17g %.17g %.17g\n", pos[0], pos[1], pos[2]);
  assert_true(near(pos[2], 1.187385, 1e-5));
  assert_true(std::fabs(pos[0]) < 1e-4);
}

void test_mixed_fixture_metadata(void** state) {
  (void)state;
  const pks::RobotModel& m = pks::robots::mixed_fixture::kModel;
  // 5 movable joints on the chain; side_joint, the mimic follower_joint and the floating
  // drone_joint are off it.
  assert_int_equal(m.dof, 5);
  const char* const names[5] = {"j1", "j2", "j3", "j6", "j7"};
  const pks::JointType types[5] = {pks::JointType::kRevolute, pks::JointType::kPrismatic,
                                   pks::JointType::kContinuous, pks::JointType::kRevolute,
                                   pks::JointType::kContinuous};
  for (int j = 0; j < 5; ++j) {
    assert_string_equal(m.joint_names[j], names[j]);
    assert_true(m.joint_types[j] == types[j]);
  }
  assert_true(m.lower[0] == -2.0 && m.upper[0] == 2.0 && m.velocity[0] == 1.5);
  assert_true(m.lower[1] == 0.0 && m.upper[1] == 0.5 && m.velocity[1] == 0.25);
  // j3's <limit> has no lower/upper; j7's reads lower="0" upper="0": both unbounded.
  for (int j : {2, 4}) {
    assert_true(std::isinf(m.lower[j]) && m.lower[j] < 0);
    assert_true(std::isinf(m.upper[j]) && m.upper[j] > 0);
  }
  assert_true(m.velocity[2] == 2.0 && m.velocity[4] == 3.0);
}

// Independent FK of mixed.urdf with Eigen, numbers transcribed from the fixture.
Eigen::Isometry3d origin(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

Eigen::Isometry3d revolve(double q, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(q, axis.normalized()).toRotationMatrix();
  return T;
}

Eigen::Isometry3d mixed_reference(const double* q) {
  Eigen::Isometry3d slide = Eigen::Isometry3d::Identity();
  slide.translation() = Eigen::Vector3d(1, 2, -2).normalized() * q[1];
  return origin(0.1, 0.2, 0.3, 0.1, -0.2, 0.3) *                                        // mount
         origin(0, 0, 0.2, 0.5, 0, -0.25) * revolve(q[0], Eigen::Vector3d(0, 1, 1)) *   // j1
         origin(0.1, 0, 0, 0, 1.5707963267948966, 0) * slide *                          // j2
         revolve(q[2], Eigen::Vector3d(1, 0, 0)) *                                      // j3
         origin(0, 0.05, 0, 0, 0, 1e-17) * origin(0.02, 0, 0, 0.3, 0, 0) *              // f1 f2
         origin(0.3, -0.1, 0.05, 0.2, 0.4, 0.6) * revolve(q[3], Eigen::Vector3d(0, 0, -1)) *  // j6
         origin(0.05, 0, 0.1, -0.3, 0.1, 2.5) * revolve(q[4], Eigen::Vector3d(0.3, -0.4, 0.5)) *  // j7
         origin(0.1, 0.02, -0.03, -0.1, 0.2, 0.05);                                     // tool
}

void test_mixed_fixture_against_reference(void** state) {
  (void)state;
  const pks::RobotModel& m = pks::robots::mixed_fixture::kModel;
  std::mt19937_64 rng(kSeed);
  std::printf("seed %u\n", kSeed);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    double q[kMaxDof], pos[3], rot[9];
    random_q(m, rng, q);
    m.fk(q, pos, rot);
    const Eigen::Isometry3d T = mixed_reference(q);
    for (int r = 0; r < 3; ++r) {
      worst = std::fmax(worst, std::fabs(pos[r] - T.translation()(r)));
      for (int c = 0; c < 3; ++c) worst = std::fmax(worst, std::fabs(rot[3 * c + r] - T.linear()(r, c)));
    }
  }
  std::printf("mixed fixture vs Eigen reference: max deviation %.3g\n", worst);
  assert_true(worst < 1e-12);
}

void test_fk_jacobian_matches_separate_calls(void** state) {
  (void)state;
  std::mt19937_64 rng(kSeed);
  std::printf("seed %u\n", kSeed);
  for (const pks::RobotModel* m : kEveryModel) {
    double worst = 0.0;
    for (int trial = 0; trial < 5000; ++trial) {
      double q[kMaxDof], p1[3], r1[9], J1[6 * kMaxDof], p2[3], r2[9], J2[6 * kMaxDof];
      random_q(*m, rng, q);
      m->fk(q, p1, r1);
      m->jacobian(q, J1);
      m->fk_jacobian(q, p2, r2, J2);
      for (int i = 0; i < 3; ++i) worst = std::fmax(worst, std::fabs(p1[i] - p2[i]));
      for (int i = 0; i < 9; ++i) worst = std::fmax(worst, std::fabs(r1[i] - r2[i]));
      for (int i = 0; i < 6 * m->dof; ++i) worst = std::fmax(worst, std::fabs(J1[i] - J2[i]));
    }
    std::printf("%s: fk_jacobian vs fk + jacobian max deviation %.3g\n", m->name, worst);
    // The three functions run the same emitted statements, so this is exact unless the compiler
    // fuses sin/cos differently in one of them.
    assert_true(worst <= 1e-15);
  }
}

// fk_jacobian_lanes computes kLanes joint vectors side by side; each lane must be fk_jacobian
// of its own q bit for bit (the PrediKCS rollout lanes rely on it: docs/design.md). Angles
// include the far range where sincos takes the libm fallback.
void test_fk_jacobian_lanes_bit_identical(void** state) {
  (void)state;
  constexpr int W = pks::lanes::kLanes;
  std::mt19937_64 rng(kSeed + 7);
  std::printf("seed %u\n", kSeed + 7);
  for (const pks::RobotModel* m : kEveryModel) {
    assert_non_null(m->fk_jacobian_lanes);
    long mismatches = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      double q[kMaxDof][W], ql[kMaxDof * W], pl[3 * W], rl[9 * W], Jl[6 * kMaxDof * W];
      for (int l = 0; l < W; ++l) {
        double one[kMaxDof];
        random_q(*m, rng, one);
        if (trial % 50 == 0 && l == 3) one[0] = 5e5;  // beyond the polynomial's range
        for (int j = 0; j < m->dof; ++j) q[j][l] = one[j];
      }
      for (int j = 0; j < m->dof; ++j)
        for (int l = 0; l < W; ++l) ql[j * W + l] = q[j][l];
      m->fk_jacobian_lanes(ql, pl, rl, Jl);
      for (int l = 0; l < W; ++l) {
        double one[kMaxDof], p[3], r[9], J[6 * kMaxDof];
        for (int j = 0; j < m->dof; ++j) one[j] = q[j][l];
        m->fk_jacobian(one, p, r, J);
        for (int i = 0; i < 3; ++i) mismatches += std::memcmp(&p[i], &pl[i * W + l], 8) != 0;
        for (int i = 0; i < 9; ++i) mismatches += std::memcmp(&r[i], &rl[i * W + l], 8) != 0;
        for (int i = 0; i < 6 * m->dof; ++i) mismatches += std::memcmp(&J[i], &Jl[i * W + l], 8) != 0;
      }
    }
    std::printf("%s: fk_jacobian_lanes vs fk_jacobian: %ld differing values\n", m->name, mismatches);
    assert_int_equal(mismatches, 0);
  }
}

// w from dR/dq R^T = [w]x, with dR from central differences.
void test_jacobian_matches_finite_differences(void** state) {
  (void)state;
  std::mt19937_64 rng(kSeed + 1);
  std::printf("seed %u\n", kSeed + 1);
  const double h = 1e-6;
  for (const pks::RobotModel* m : kEveryModel) {
    double worst = 0.0;
    for (int trial = 0; trial < 300; ++trial) {
      double q[kMaxDof], pos[3], rot[9], J[6 * kMaxDof];
      random_q(*m, rng, q);
      m->fk_jacobian(q, pos, rot, J);
      for (int j = 0; j < m->dof; ++j) {
        double qp[kMaxDof], qm[kMaxDof], pp[3], rp[9], pm[3], rm[9];
        std::memcpy(qp, q, sizeof q);
        std::memcpy(qm, q, sizeof q);
        qp[j] += h;
        qm[j] -= h;
        m->fk(qp, pp, rp);
        m->fk(qm, pm, rm);
        double dR[9];
        for (int i = 0; i < 9; ++i) dR[i] = (rp[i] - rm[i]) / (2 * h);
        // W = dR R^T (column-major products)
        double W[3][3];
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) {
            W[r][c] = 0;
            for (int k = 0; k < 3; ++k) W[r][c] += dR[3 * k + r] * rot[3 * k + c];
          }
        const double fd[6] = {(pp[0] - pm[0]) / (2 * h), (pp[1] - pm[1]) / (2 * h),
                              (pp[2] - pm[2]) / (2 * h), W[2][1], W[0][2], W[1][0]};
        for (int r = 0; r < 6; ++r) worst = std::fmax(worst, std::fabs(fd[r] - J[6 * j + r]));
        if (m->joint_types[j] == pks::JointType::kPrismatic) {
          // Linear column is the unit axis in root axes; the angular column is exactly 0.
          const double* c = &J[6 * j];
          assert_true(near(c[0] * c[0] + c[1] * c[1] + c[2] * c[2], 1.0, 1e-14));
          assert_true(c[3] == 0.0 && c[4] == 0.0 && c[5] == 0.0);
        } else {
          const double* w = &J[6 * j + 3];
          assert_true(near(w[0] * w[0] + w[1] * w[1] + w[2] * w[2], 1.0, 1e-14));
        }
      }
      // The rotation stays a rotation: R^T R = I.
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          double dot = 0;
          for (int k = 0; k < 3; ++k) dot += rot[3 * a + k] * rot[3 * b + k];
          assert_true(near(dot, a == b ? 1.0 : 0.0, 1e-14));
        }
    }
    std::printf("%s: Jacobian vs central differences max deviation %.3g\n", m->name, worst);
    assert_true(worst < 1e-8);
  }
}

void test_registry(void** state) {
  (void)state;
  assert_int_equal(pks::robots::kCount, 3);
  assert_ptr_equal(pks::robots::kAll[0], &pks::robots::fetch_gripper::kModel);
  assert_ptr_equal(pks::robots::kAll[1], &pks::robots::fetch_wrist::kModel);
  assert_ptr_equal(pks::robots::kAll[2], &pks::robots::kinova_gen3::kModel);
  assert_ptr_equal(pks::robots::find("fetch_gripper"), &pks::robots::fetch_gripper::kModel);
  assert_ptr_equal(pks::robots::find("fetch_wrist"), &pks::robots::fetch_wrist::kModel);
  assert_ptr_equal(pks::robots::find("kinova_gen3"), &pks::robots::kinova_gen3::kModel);
  assert_null(pks::robots::find("no_such_robot"));
  assert_null(pks::robots::find(""));
  assert_null(pks::robots::find("fetch"));           // a prefix is not a match
  assert_null(pks::robots::find("fetch_gripperX"));  // nor is a longer name
  assert_null(pks::robots::find("Fetch_gripper"));   // case matters
  assert_null(pks::robots::find(nullptr));
  // The fixture is built into this binary but is not a registered robot.
  assert_null(pks::robots::find("mixed_fixture"));
  for (int i = 0; i < pks::robots::kCount; ++i) {
    const pks::RobotModel* m = pks::robots::kAll[i];
    assert_true(m->fk != nullptr && m->jacobian != nullptr && m->fk_jacobian != nullptr &&
                m->fk_jacobian_lanes != nullptr);
    assert_true(m->dof >= 1 && m->dof <= kMaxDof);
  }
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fetch_gripper_zero_pose),
      cmocka_unit_test(test_fetch_wrist_zero_pose),
      cmocka_unit_test(test_fetch_gripper_metadata),
      cmocka_unit_test(test_kinova_metadata),
      cmocka_unit_test(test_mixed_fixture_metadata),
      cmocka_unit_test(test_mixed_fixture_against_reference),
      cmocka_unit_test(test_fk_jacobian_matches_separate_calls),
      cmocka_unit_test(test_fk_jacobian_lanes_bit_identical),
      cmocka_unit_test(test_jacobian_matches_finite_differences),
      cmocka_unit_test(test_registry),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
