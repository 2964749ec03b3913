// SPDX-License-Identifier: MIT
// The gamepad operator model (pks/operator_model.hpp, kGamepad): it commands one mode at a time;
// its commands, integrated in a closed loop with apply_twist (no robot), reach the pre-pose and
// then the goal along the approach axis; its goal inference puts the belief on the goal a
// mode-only trajectory heads for. Controls with the goal model show that each check can fail.
#include <cmath>
#include <cstdio>

#include "pks/operator_model.hpp"
#include "pks/params.hpp"
#include "pks/pose.hpp"
#include "pks/rng.hpp"

#include "pks_cmocka.h"

using pks::Mat3;
using pks::Pose;
using pks::Vec3;
using pks::Vec6;
using Model = pks::OperatorModel<8>;

namespace {

// Gripper x axis pointing down (toward the floor), as the study's grasp poses.
const Mat3 kDown = (Mat3() << 0, 0, 1, 0, 1, 0, -1, 0, 0).finished();

Model make(pks::OperatorModelKind kind, const Pose* goals, int n, bool linear_last = false) {
  pks::Params p;
  p.op_model = kind;
  Model m;
  m.configure(p);
  m.reset_commands();
  assert_true(m.set_goals(goals, n));
  // The operator has used both modes: 0.075 m/s and 0.2 rad/s (the study's caps).
  const Pose here;
  const Vec6 lin = (Vec6() << 0.075, 0, 0, 0, 0, 0).finished();
  const Vec6 ang = (Vec6() << 0, 0, 0, 0, 0.2, 0).finished();
  m.observe(here, linear_last ? ang : lin);
  m.observe(here, linear_last ? lin : ang);
  return m;
}

Pose random_pose(pks::Rng* rng) {
  Pose p;
  p.p = Vec3(rng->uniform() - 0.5, rng->uniform() - 0.5, rng->uniform() - 0.5);
  p.R = pks::rotation_exp(Vec3(rng->normal(), rng->normal(), rng->normal()));
  return p;
}

// Metres behind the goal along its approach axis, and off that axis.
void approach_coords(const Pose& ee, const Pose& g, double* back, double* off) {
  const Vec3 a = g.R.col(0), d = ee.p - g.p;
  *back = -d.dot(a);
  *off = (d + *back * a).norm();
}

}  // namespace

static void test_gamepad_commands_one_mode(void** s) {
  (void)s;
  pks::Rng rng(7);
  int linear = 0, angular = 0, mixed_goal_model = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Pose goals[3];
    for (Pose& g : goals) g = random_pose(&rng);
    // The operator's last mode alternates; with the default switch ratio the model keeps it.
    const Model gp = make(pks::OperatorModelKind::kGamepad, goals, 3, trial % 2 == 0);
    const Model gm = make(pks::OperatorModelKind::kGoal, goals, 3);
    const Pose ee = random_pose(&rng);
    const int goal = gp.sample_goal(&rng);
    assert_true(goal >= 0 && goal < 3);
    const Vec6 u = gp.sample_command(ee, goal, &rng);
    const double nv = u.head<3>().norm(), nw = u.tail<3>().norm();
    assert_true(nv == 0.0 || nw == 0.0);  // one mode, exactly
    assert_true(nv > 0.0 || nw > 0.0);    // far from the goal: it moves
    // At the speed last used in that mode (or less, near the waypoint).
    assert_true(nv <= 0.075 + 1e-12 && nw <= 0.2 + 1e-12);
    linear += nv > 0.0;
    angular += nw > 0.0;
    const Vec6 v = gm.sample_command(ee, goal, &rng);
    mixed_goal_model += v.head<3>().norm() > 0.0 && v.tail<3>().norm() > 0.0;
  }
  std::printf("gamepad: %d linear, %d angular commands; goal model: %d of 2000 mixed\n", linear,
              angular, mixed_goal_model);
  assert_true(linear > 200 && angular > 200);  // both modes occur
  assert_true(mixed_goal_model > 1900);        // the control: the goal model mixes them
}

// The closed loop: the model's own commands, applied for 1 s each (the rollout step).
struct LoopResult {
  double min_to_prepose = 1e9;
  int prepose_step = -1, near_goal_step = -1, reached_step = -1;
  double back_near = 0.0, off_near = 0.0;
  int switches = 0;
};

static LoopResult closed_loop(const Model& m, const Pose& goal, Pose ee, std::uint64_t seed) {
  pks::Rng rng(seed);
  Pose pre = goal;
  pre.p -= 0.1 * goal.R.col(0);
  LoopResult r;
  int mode = -1;
  for (int k = 0; k < 300; ++k) {  // bound: 300 steps of 1 s
    const double dp = (ee.p - pre.p).norm();
    if (dp < r.min_to_prepose) r.min_to_prepose = dp;
    if (r.prepose_step < 0 && dp < 0.05) r.prepose_step = k;
    const double dg = (ee.p - goal.p).norm();
    if (r.near_goal_step < 0 && dg < 0.03) {
      r.near_goal_step = k;
      approach_coords(ee, goal, &r.back_near, &r.off_near);
    }
    if (dg < 0.005 && pks::rotation_angle(ee.R, goal.R) < 0.02) {
      r.reached_step = k;
      break;
    }
    const Vec6 u = m.sample_command(ee, 0, &rng);
    const bool lin = u.head<3>().norm() > 0.0, ang = u.tail<3>().norm() > 0.0;
    const int md = lin ? 0 : ang ? 1 : -1;
    if (md >= 0 && mode >= 0 && md != mode) ++r.switches;
    if (md >= 0) mode = md;
    ee = pks::apply_twist(ee, u, 1.0);
  }
  return r;
}

static void test_gamepad_reaches_prepose_then_goal(void** s) {
  (void)s;
  Pose goal;
  goal.p = Vec3(0.6, 0.0, -0.3);
  goal.R = kDown;  // approach from above: the pre-pose is 0.1 m above the goal
  Pose start;
  start.p = goal.p + Vec3(-0.3, 0.1, -0.05);  // beside the goal, a little below it
  start.R = pks::rotation_exp(Vec3(0.3, -0.4, 0.2)) * kDown;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Model gp = make(pks::OperatorModelKind::kGamepad, &goal, 1);
    const LoopResult r = closed_loop(gp, goal, start, seed);
    if (seed == 1)
      std::printf("gamepad: pre-pose (within 0.05 m) at step %d, near the goal at %d (%.3f m back, "
                  "%.3f m off the axis), reached at %d, %d mode switches\n",
                  r.prepose_step, r.near_goal_step, r.back_near, r.off_near, r.reached_step,
                  r.switches);
    assert_true(r.prepose_step >= 0);
    assert_true(r.near_goal_step > r.prepose_step);
    // It arrives from above, on the approach axis, not from the side or from below.
    assert_true(r.back_near > 0.01 && r.off_near < 0.5 * r.back_near + 1e-9);
    assert_true(r.reached_step > r.near_goal_step);
    assert_true(r.switches >= 1);  // both the position and the orientation were fixed
  }
  // The control: the goal model heads straight for the goal and arrives from the side.
  const Model gm = make(pks::OperatorModelKind::kGoal, &goal, 1);
  const LoopResult c = closed_loop(gm, goal, start, 1);
  std::printf("goal model: closest to the pre-pose %.3f m, near the goal %.3f m back, %.3f m off\n",
              c.min_to_prepose, c.back_near, c.off_near);
  assert_true(c.min_to_prepose > 0.05);
  assert_false(c.back_near > 0.01 && c.off_near < 0.5 * c.back_near);
}

// Three goals with their own approach axes; the gamepad model's own noise-free-ish trajectory
// toward each (commands at 10 Hz, each observed as the controller observes them) puts most of the
// belief on that goal.
static void test_gamepad_inference(void** s) {
  (void)s;
  Pose goals[3];
  goals[0].p = Vec3(0.6, 0.0, -0.3);
  goals[0].R = kDown;
  goals[1].p = Vec3(0.6, 0.0, -0.1);
  goals[1].R = Mat3::Identity();  // approach along +x: pre-pose 0.1 m in front (x = 0.5)
  goals[2].p = Vec3(0.4, 0.4, -0.2);
  goals[2].R = pks::rotation_exp(Vec3(0, 0, 1.2));
  Pose start;
  start.p = Vec3(0.3, 0.0, -0.1);
  start.R = pks::rotation_exp(Vec3(0.0, 0.6, 0.0));
  for (int target = 0; target < 3; ++target) {
    Model op = make(pks::OperatorModelKind::kGamepad, goals, 3);
    Model drive = make(pks::OperatorModelKind::kGamepad, goals, 3);
    pks::Rng rng(100 + static_cast<std::uint64_t>(target));
    Pose ee = start;
    int linear = 0, angular = 0;
    for (int k = 0; k < 600; ++k) {  // bound: 60 s at 10 Hz
      Vec6 u = drive.sample_command(ee, target, &rng);
      if (u.norm() == 0.0) break;  // reached
      linear += u.head<3>().norm() > 0.0;
      angular += u.tail<3>().norm() > 0.0;
      op.observe(ee, u);
      drive.observe(ee, u);
      ee = pks::apply_twist(ee, u, 0.1);
    }
    std::printf("target %d: belief %.3f %.3f %.3f after %d linear and %d angular commands\n",
                target, op.goal_probability(0), op.goal_probability(1), op.goal_probability(2),
                linear, angular);
    assert_true(linear > 0 && angular > 0);
    assert_true(op.goal_probability(target) > 0.8);
  }
}

// uses_goals / lanes_compatible: the lanes are for the goal model only.
static void test_lanes_compatible(void** s) {
  (void)s;
  Pose g;
  const Model gp = make(pks::OperatorModelKind::kGamepad, &g, 1);
  const Model gm = make(pks::OperatorModelKind::kGoal, &g, 1);
  const Model ln = make(pks::OperatorModelKind::kLine, &g, 1);
  const Model none = make(pks::OperatorModelKind::kGamepad, &g, 0);
  assert_true(gp.uses_goals() && !gp.lanes_compatible());
  assert_true(gm.uses_goals() && gm.lanes_compatible());
  assert_true(!ln.uses_goals() && !ln.lanes_compatible());
  assert_true(!none.uses_goals() && !none.lanes_compatible());
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_gamepad_commands_one_mode),
      cmocka_unit_test(test_gamepad_reaches_prepose_then_goal),
      cmocka_unit_test(test_gamepad_inference),
      cmocka_unit_test(test_lanes_compatible),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
