// SPDX-License-Identifier: MIT
// The study's measures (section 4.3.3) on tiny trajectories computed by hand: eq. 22, Local
// Error, Path Distance, Joint Distance (continuous joints wrapped), idle steps, the High Error
// threshold (95th percentile, numpy's linear rule) and the Fig. 6 bins.
#include <cmath>
#include <cstdio>
#include <vector>

#include "pks_robots/fetch_gripper.hpp"
#include "pks_study/metrics.hpp"

#include "pks_cmocka.h"  // last: see the header

using pks_study::Sample;
using pks_study::Vec7;

namespace {

pks::Mat3 rz(double a) {
  pks::Mat3 R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}

void near(double a, double b, double tol, const char* what) {
  if (!(std::fabs(a - b) <= tol)) {
    print_error("%s: %.17g, expected %.17g\n", what, a, b);
    fail();
  }
}

void test_eq22(void** state) {
  (void)state;
  pks::Pose a, b;
  b.p = pks::Vec3(0.03, 0.04, 0.0);  // 5 cm
  b.R = rz(0.3);
  near(pks::pose_distance(a, b), 2.67 * 0.05 + 0.3, 1e-15, "2.67 m + 1.0 rad");
}

void test_hand_trajectory(void** state) {
  (void)state;
  const pks::JointType* types = pks::robots::fetch_gripper::kModel.joint_types;
  std::vector<Sample> s(4);
  std::vector<pks::Pose> p(4);
  s[0].t = 0.0;
  s[0].u << 0.05, 0, 0, 0, 0, 0;
  s[1].t = 0.5;
  s[1].q(0) = 0.1;
  s[1].q(4) = 3.1;  // forearm_roll, continuous
  s[1].u << 0, 0, 0, 0, 0, 0.2;
  p[1].p = pks::Vec3(0.02, 0, 0);
  p[1].R = rz(0.1);
  s[2].t = 1.0;
  s[2].q = s[1].q;
  s[2].q(4) = -3.1;  // 0.083 rad across the wrap, not 6.2
  p[2].p = p[1].p;
  p[2].R = rz(0.15);
  s[3] = s[2];  // no command and stationary: idle
  s[3].t = 1.5;
  p[3] = p[2];
  const pks_study::TrajectoryMetrics m = pks_study::measure_poses(s, p, types);
  // 0 -> 1: ideal (0.025, 0, 0), identity; reached (0.02, 0, 0), Rz(0.1).
  const double e0 = 2.67 * 0.005 + 0.1;
  // 1 -> 2: ideal Rz(0.2 * 0.5) Rz(0.1) = Rz(0.2); reached Rz(0.15).
  const double e1 = 0.05;
  assert_int_equal(m.errors.size(), 2);
  assert_int_equal(m.idle, 1);
  near(m.errors[0], e0, 1e-12, "error 0");
  near(m.errors[1], e1, 1e-12, "error 1");
  near(m.local_error, e0 * e0 + e1 * e1, 1e-12, "Local Error");
  near(m.path, (2.67 * 0.02 + 0.1) + 0.05, 1e-12, "Path Distance");
  near(m.joint, 0.1 + 3.1 + (2.0 * pks::kPi - 6.2), 1e-12, "Joint Distance");
}

void test_not_idle_when_moving(void** state) {
  (void)state;
  // No command, but the arm still moves (decelerating): an action with error = the motion.
  const pks::JointType* types = pks::robots::fetch_gripper::kModel.joint_types;
  std::vector<Sample> s(2);
  std::vector<pks::Pose> p(2);
  s[1].t = 0.05;
  s[1].q(1) = 0.01;
  p[1].p = pks::Vec3(0.0, 0.0, 0.002);
  const pks_study::TrajectoryMetrics m = pks_study::measure_poses(s, p, types);
  assert_int_equal(m.errors.size(), 1);
  assert_int_equal(m.idle, 0);
  near(m.errors[0], 2.67 * 0.002, 1e-15, "stopping error");
}

void test_measure_uses_fk(void** state) {
  (void)state;
  const pks::RobotModel& robot = pks::robots::fetch_gripper::kModel;
  std::vector<Sample> s(3);
  std::vector<pks::Pose> p(3);
  for (int k = 0; k < 3; ++k) {
    s[static_cast<size_t>(k)].t = 0.05 * k;
    s[static_cast<size_t>(k)].q << 0.02 * k, -1.0, 0, 0.95 + 0.01 * k, 0, 1.06, 0;
    s[static_cast<size_t>(k)].u << 0.0, 0.01, 0, 0, 0, 0;
    double rot[9];
    robot.fk(s[static_cast<size_t>(k)].q.data(), p[static_cast<size_t>(k)].p.data(), rot);
    p[static_cast<size_t>(k)].R = Eigen::Map<const pks::Mat3>(rot);
  }
  const pks_study::TrajectoryMetrics a = pks_study::measure(s, robot);
  const pks_study::TrajectoryMetrics b = pks_study::measure_poses(s, p, robot.joint_types);
  assert_true(a.local_error == b.local_error && a.path == b.path && a.joint == b.joint);
  near(a.joint, 2 * (0.02 + 0.01), 1e-15, "joint distance");
}

void test_percentile_and_hea(void** state) {
  (void)state;
  near(pks_study::percentile({4, 1, 3, 2}, 95.0), 3.85, 1e-15, "95th of 1..4");  // numpy: 3.85
  near(pks_study::percentile({5}, 95.0), 5.0, 0.0, "single");
  near(pks_study::percentile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}, 50.0), 6.0, 0.0, "median");
  const std::vector<double> x = {1, 2}, y = {3, 4};
  const double thr = pks_study::hea_threshold({&x, &y});
  near(thr, 3.85, 1e-15, "threshold over all trajectories");
  assert_int_equal(pks_study::count_above({1.0, 3.85, 4.0}, thr), 1);  // strictly above
  // Twenty equal errors and one large one: only the large one is a High Error Action.
  std::vector<double> z(20, 0.01);
  z.push_back(1.0);
  assert_int_equal(pks_study::count_above(z, pks_study::hea_threshold({&z})), 1);
}

void test_bins(void** state) {
  (void)state;
  const std::vector<double> e = {1, 2, 3, 4};
  const std::vector<double> b2 = pks_study::binned_squared_error(e, 2);
  near(b2[0], 2.5, 0.0, "bin 0");
  near(b2[1], 12.5, 0.0, "bin 1");
  const std::vector<double> b8 = pks_study::binned_squared_error(e, 8);
  const double want[8] = {1, 1, 4, 4, 9, 9, 16, 16};
  for (int i = 0; i < 8; ++i) near(b8[static_cast<size_t>(i)], want[i], 0.0, "fewer actions than bins");
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_eq22),           cmocka_unit_test(test_hand_trajectory),
      cmocka_unit_test(test_not_idle_when_moving), cmocka_unit_test(test_measure_uses_fk),
      cmocka_unit_test(test_percentile_and_hea),   cmocka_unit_test(test_bins),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
