// SPDX-License-Identifier: MIT
// The simulated operator (tools/study/src/operator.cpp) on an easy scenario with the min-norm
// controller: it reaches every goal of the task within its tolerances, issues gamepad commands
// only (one mode at a time, per-axis caps), and emits the gripper events; the population draw is
// per participant and independent of anything else.
#include <cmath>
#include <cstdio>
#include <string>

#include "pks_robots/fetch_gripper.hpp"
#include "pks_study/sim.hpp"

#include "pks_cmocka.h"  // last: see the header

namespace {

// Short moves from the authors' start pose (gripper at (0.823, 0, 0.840) in base_link, x axis
// 58 degrees below the horizontal), where min-norm has no difficulty.
const char* kEasy =
    "pks-scenario 1\n"
    "robot fetch_gripper\n"
    "root_offset -0.086875 0 0.37743\n"
    "start_q 0 -1.0 0 0.95 0 1.06 0\n"
    "pose start_like 0.823 0.0 0.840 0 58 0\n"
    "pose fwd 0.75 0.10 0.75 0 58 0\n"
    "pose turned 0.75 0.10 0.75 0 58 20\n"
    "pose low 0.80 -0.05 0.70 0 58 20\n"
    "goal fwd\n"
    "goal low\n"
    "task easy\n"
    "  portion one\n"
    "    move a fwd\n"
    "    gripper g close 0.5\n"
    "    move b turned\n"
    "  portion two\n"
    "    move c low\n"
    "    gripper r open 0.5\n"
    "end\n"
    "participants 3\n"
    "operator crossover uniform 0.5 0.9\n"
    "operator noise uniform 0.05 0.2\n"
    "operator delay uniform 0.15 0.35\n"
    "controller min-norm min-norm\n";

void test_reaches_goals(void** state) {
  (void)state;
  const pks_study::Scenario sc = pks_study::parse_scenario(kEasy, "easy.scenario", ".");
  const pks::RobotModel& robot = pks::robots::fetch_gripper::kModel;
  const std::uint64_t seed = 7;
  std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
  for (int part = 0; part < 3; ++part) {
    const pks_study::OperatorParams op = pks_study::draw_operator(sc.population, seed, part);
    const pks_study::AttemptResult r =
        pks_study::run_attempt(sc, op, 0, sc.controllers[0], seed, part, 0);
    std::printf("participant %d: success %d in %.1f s, %d detours, %d mode switches\n", part,
                r.success, r.duration_s, r.detours, r.mode_switches);
    assert_true(r.success);
    assert_true(r.duration_s < 60.0);
    assert_int_equal(r.detours, 0);
    assert_int_equal(r.samples.size(), r.phase.size());
    // Every move target was reached within the operator's tolerance (x1.5 for the 20 Hz
    // sampling of a pose the operator judged at 100 Hz, seen with a delay).
    const char* targets[3] = {"fwd", "turned", "low"};
    const double scale[3] = {1, 1, 1};
    for (int k = 0; k < 3; ++k) {
      const pks::Pose g = sc.root_pose(targets[k]);
      double best = HUGE_VAL;
      for (const pks_study::Sample& s : r.samples) {
        pks::Pose p;
        double rot[9];
        robot.fk(s.q.data(), p.p.data(), rot);
        p.R = Eigen::Map<const pks::Mat3>(rot);
        const double dp = (p.p - g.p).norm() / (op.tol_pos * scale[k]);
        const double da = pks::rotation_angle(p.R, g.R) / (op.tol_ang * scale[k]);
        best = std::fmin(best, std::fmax(dp, da));
      }
      std::printf("  %s: closest approach %.2f tolerances\n", targets[k], best);
      assert_true(best <= 1.5);
    }
    // Gamepad commands: one mode at a time, per-axis caps.
    int lin = 0, ang = 0;
    for (const pks_study::Sample& s : r.samples) {
      const bool l = s.u.head<3>().squaredNorm() > 0.0, a = s.u.tail<3>().squaredNorm() > 0.0;
      assert_false(l && a);
      lin += l;
      ang += a;
      for (int i = 0; i < 3; ++i) {
        assert_true(std::fabs(s.u(i)) <= 0.075 + 1e-15);
        assert_true(std::fabs(s.u(3 + i)) <= 0.2 + 1e-15);
      }
    }
    assert_true(lin > 0 && ang > 0);
  }
}

void test_gripper_events(void** state) {
  (void)state;
  // The operator alone, on a pose that follows its commands exactly: two gripper events, in the
  // two gripper phases, and done at the end.
  const pks_study::Scenario sc = pks_study::parse_scenario(kEasy, "easy.scenario", ".");
  pks_study::OperatorParams op = pks_study::draw_operator(sc.population, 3, 0);
  op.delay = 0.0;
  pks_study::SimOperator o(op, sc, sc.tasks[0], 0.05, 11);
  pks::Pose p = sc.root_pose("start_like");
  int events = 0;
  bool done = false;
  for (int k = 0; k < 20 * 120 && !done; ++k) {
    const pks_study::OperatorCommand c = o.update(0.05 * k, p);
    if (c.gripper_event) {
      ++events;
      const std::string ph = o.phase_name();
      assert_true(ph == "one/g" || ph == "two/r" || ph == "two/c" || ph == "done");
    }
    p = pks::apply_twist(p, c.u, 0.05);
    done = c.done;
  }
  assert_true(done);
  assert_int_equal(events, 2);
}

void test_population_draw(void** state) {
  (void)state;
  const pks_study::Scenario sc = pks_study::parse_scenario(kEasy, "easy.scenario", ".");
  const pks_study::OperatorParams a = pks_study::draw_operator(sc.population, 5, 1);
  const pks_study::OperatorParams b = pks_study::draw_operator(sc.population, 5, 1);
  const pks_study::OperatorParams c = pks_study::draw_operator(sc.population, 5, 2);
  assert_true(a.crossover == b.crossover && a.noise == b.noise && a.delay == b.delay);
  assert_true(a.crossover != c.crossover);
  for (int i = 0; i < 50; ++i) {
    const pks_study::OperatorParams d = pks_study::draw_operator(sc.population, 9, i);
    assert_true(d.crossover >= 0.5 && d.crossover <= 0.9);
    assert_true(d.noise >= 0.05 && d.noise <= 0.2);
    assert_true(d.delay >= 0.15 && d.delay <= 0.35);
    assert_true(d.dwell == 0.6 && d.tol_pos == 0.015);  // fixed defaults
  }
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_reaches_goals),
      cmocka_unit_test(test_gripper_events),
      cmocka_unit_test(test_population_draw),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
