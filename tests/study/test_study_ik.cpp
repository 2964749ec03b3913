// SPDX-License-Identifier: MIT
// Inverse kinematics (tools/study/src/ik.cpp): every pose the paper's scenarios use is reachable
// (the issue: "show with IK that every goal pose is reachable"), an out-of-reach pose is reported
// and refused, and the IK-target controller follows a twist from the start pose.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "pks/kinematics.hpp"
#include "pks_robots/fetch_gripper.hpp"
#include "pks_study/controllers.hpp"
#include "pks_study/sim.hpp"

#include "pks_cmocka.h"  // last: see the header

namespace {

const std::string kScenarios = std::string(PKS_SOURCE_DIR) + "/scenarios/";

void test_paper_poses_reachable(void** state) {
  (void)state;
  const char* files[] = {"fetch-paper.scenario", "fetch-cube-near.scenario", "fetch-cube-far.scenario"};
  for (const char* f : files) {
    const pks_study::Scenario sc = pks_study::load_scenario(kScenarios + f);
    const auto reach = pks_study::check_scenario_reachable(sc, true);
    assert_int_equal(reach.size(), 9);  // nine poses in each (the cube variants move two)
    const pks::RobotModel& robot = pks::robots::fetch_gripper::kModel;
    for (const auto& r : reach) {
      std::printf("%s %-12s IK error %.1e (%d starts)\n", f, r.name.c_str(), r.error, r.starts);
      assert_true(r.error < 1e-6);
      // The solution is within the joint limits and its FK is the pose.
      for (int j = 0; j < 7; ++j)
        assert_true(r.q(j) >= robot.lower[j] - 1e-12 && r.q(j) <= robot.upper[j] + 1e-12);
      pks::Pose p;
      double rot[9];
      robot.fk(r.q.data(), p.p.data(), rot);
      p.R = Eigen::Map<const pks::Mat3>(rot);
      assert_true(pks::pose_distance(p, sc.root_pose(r.name)) < 1e-6);
    }
  }
}

void test_unreachable_refused(void** state) {
  (void)state;
  const pks_study::Scenario sc = pks_study::load_scenario(kScenarios + "fetch-paper.scenario");
  pks_study::Scenario far = sc;
  for (auto& p : far.poses)
    if (p.name == "bin_place") p.world.p = pks::Vec3(2.0, 0.0, 0.5);  // 2 m: out of reach
  const auto reach = pks_study::check_scenario_reachable(far, false);
  bool seen = false;
  for (const auto& r : reach)
    if (r.name == "bin_place") {
      seen = true;
      assert_true(r.error > 0.5);
      assert_int_equal(r.starts, 16);
    }
  assert_true(seen);
  try {
    (void)pks_study::check_scenario_reachable(far, true);
    fail();
  } catch (const pks_study::ScenarioError& e) {
    assert_non_null(std::strstr(e.what(), "pose 'bin_place' is not reachable"));
  }
}

// Max-norm of J qdot - u after one cycle from the start pose.
double twist_error(const pks_study::ControllerSpec& spec, const double* u) {
  const pks::RobotModel& robot = pks::robots::fetch_gripper::kModel;
  pks_study::ControllerSetup s;
  s.spec = spec;
  s.robot = &robot;
  s.period_s = 0.1;
  auto c = pks_study::make_controller(s);
  double q[7] = {0, -1.0, 0, 0.95, 0, 1.06, 0}, v[7] = {0}, qdot[7];
  pks_study::CycleIn in{q, v, u, 0.0, 0.0, false, -1};
  c->step(in, qdot, nullptr);
  double J[42];
  robot.jacobian(q, J);
  double worst = 0.0;
  for (int r = 0; r < 6; ++r) {
    double x = 0.0;
    for (int j = 0; j < 7; ++j) x += J[6 * j + r] * qdot[j];
    worst = std::fmax(worst, std::fabs(x - u[r]));
  }
  return worst;
}

void test_ik_target_follows_twist(void** state) {
  (void)state;
  const double twists[3][6] = {{0.05, 0, -0.05, 0, 0, 0}, {0, 0.075, 0, 0, 0, 0}, {0, 0, 0, 0, 0.2, 0}};
  const pks_study::ControllerSpec dflt{"ik-target", "ik-target", {}};
  const pks_study::ControllerSpec pose_only{"ik-target", "ik-target", {{"ik_w_manip", 0.0}, {"ik_w_smooth", 0.0}}};
  for (const auto& u : twists) {
    double norm = 0.0;
    for (int i = 0; i < 6; ++i) norm = std::fmax(norm, std::fabs(u[i]));
    const double e = twist_error(dflt, u), e0 = twist_error(pose_only, u);
    std::printf("|J qdot - u|_max = %.4f (pose terms only: %.5f), |u|_max %.3f\n", e, e0, norm);
    // The smoothness and manipulability terms trade some tracking (the smoothness term acts like
    // damping, most on the rotation rows, weighted 1.0 against 2.67 on metres).
    assert_true(e < 0.15 * norm);
    // Without them, only the look-ahead's curvature (0.5 s of motion; second order in it)
    // separates the twist from the IK step.
    assert_true(e0 < 0.06 * norm);
  }
  // No command: no motion.
  const pks::RobotModel& robot = pks::robots::fetch_gripper::kModel;
  pks_study::ControllerSetup s;
  s.spec = dflt;
  s.robot = &robot;
  auto c = pks_study::make_controller(s);
  double q[7] = {0, -1.0, 0, 0.95, 0, 1.06, 0}, v[7] = {0}, qdot[7];
  const double zero[6] = {0, 0, 0, 0, 0, 0};
  pks_study::CycleIn in{q, v, zero, 0.0, 0.0, false, -1};
  c->step(in, qdot, nullptr);
  for (double x : qdot) assert_true(x == 0.0);
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_paper_poses_reachable),
      cmocka_unit_test(test_unreachable_refused),
      cmocka_unit_test(test_ik_target_follows_twist),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
