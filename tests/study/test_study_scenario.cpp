// SPDX-License-Identifier: MIT
// The scenario file reader (tools/study/src/scenario.cpp): the shipped scenarios parse with the
// values they state, includes override by name, and every malformed file is refused with its
// file and line in the message.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "pks_config_table.h"
#include "pks_robots/fetch_gripper.hpp"
#include "pks_study/controllers.hpp"
#include "pks_study/scenario.hpp"

#include "pks_cmocka.h"  // last: see the header

using pks_study::Scenario;
using pks_study::ScenarioError;

namespace {

const std::string kScenarios = std::string(PKS_SOURCE_DIR) + "/scenarios/";

// A minimal valid scenario; tests append or replace lines.
const char* kBase =
    "pks-scenario 1\n"
    "robot fetch_gripper\n"
    "root_offset -0.086875 0 0.37743\n"
    "start_q 0 -1.0 0 0.95 0 1.06 0\n"
    "pose a 0.6 0 0.5 0 90 0\n"
    "pose b 0.6 0.1 0.5 0 90 0\n"
    "goal a\n"
    "task t\n"
    "  portion p\n"
    "    move m1 a\n"
    "    gripper g close 1.0\n"
    "    move m2 b tol_scale 2\n"
    "end\n";

void expect_error(const std::string& text, const char* needle, const char* label) {
  try {
    (void)pks_study::parse_scenario(text, "x.scenario", ".");
  } catch (const ScenarioError& e) {
    if (std::strstr(e.what(), needle) == nullptr) {
      print_error("%s: error \"%s\" lacks \"%s\"\n", label, e.what(), needle);
      fail();
    }
    return;
  }
  print_error("%s: parsed, expected an error with \"%s\"\n", label, needle);
  fail();
}

void test_base_parses(void** state) {
  (void)state;
  const Scenario sc = pks_study::parse_scenario(kBase, "x.scenario", ".");
  assert_int_equal(sc.tasks.size(), 1);
  assert_int_equal(sc.tasks[0].portions[0].phases.size(), 3);
  assert_true(sc.tasks[0].portions[0].phases[1].kind == pks_study::Phase::Kind::kGripper);
  assert_true(sc.tasks[0].portions[0].phases[1].close);
  assert_true(std::fabs(sc.tasks[0].portions[0].phases[2].tol_scale - 2.0) < 1e-15);
  assert_int_equal(sc.goals.size(), 1);
  // No controller lines: the seven.
  assert_int_equal(sc.controllers.size(), 7);
  // Pitch 90: the gripper's x axis points down; root pose = world - root_offset.
  const pks::Pose a = sc.root_pose("a");
  assert_true(std::fabs(a.R(2, 0) + 1.0) < 1e-12);
  assert_true(std::fabs(a.p(0) - (0.6 + 0.086875)) < 1e-12);
  assert_true(std::fabs(a.p(2) - (0.5 - 0.37743)) < 1e-12);
  assert_int_equal(sc.plant_ticks_per(sc.control_hz), 10);
}

void test_shipped_scenarios(void** state) {
  (void)state;
  const Scenario p = pks_study::load_scenario(kScenarios + "fetch-paper.scenario");
  assert_int_equal(p.tasks.size(), 2);
  assert_int_equal(p.goals.size(), 4);
  assert_int_equal(p.controllers.size(), 7);
  assert_int_equal(p.population.participants, 12);
  assert_true(p.control_hz == 10.0 && p.record_hz == 20.0 && p.budget_steps == 13000);
  assert_true(p.start_q.size() == 7 && p.start_q[1] == -1.0 && p.start_q[5] == 1.06);
  assert_true(std::fabs(p.find_pose("cube_grasp")->world.p(0) - 0.45) < 1e-15);
  // Includes override by name and keep everything else.
  const Scenario h = pks_study::load_scenario(kScenarios + "fetch-paper-100hz.scenario");
  assert_true(h.control_hz == 100.0 && h.budget_steps == 1300 && h.tasks.size() == 2);
  assert_int_equal(h.plant_ticks_per(h.control_hz), 1);
  const Scenario n = pks_study::load_scenario(kScenarios + "fetch-cube-near.scenario");
  const Scenario f = pks_study::load_scenario(kScenarios + "fetch-cube-far.scenario");
  assert_true(std::fabs(n.find_pose("cube_grasp")->world.p(0) - 0.35) < 1e-15);
  assert_true(std::fabs(f.find_pose("cube_grasp")->world.p(0) - 0.55) < 1e-15);
  assert_int_equal(n.poses.size(), p.poses.size());
  // The sensitivity scenarios keep the paper's operators and name their controllers.
  assert_int_equal(n.controllers.size(), 4);
  const Scenario a = pks_study::load_scenario(kScenarios + "fetch-paper-alpha.scenario");
  const Scenario r = pks_study::load_scenario(kScenarios + "fetch-paper-reward.scenario");
  assert_int_equal(a.controllers.size(), 6);
  assert_int_equal(r.controllers.size(), 5);
  assert_string_equal(a.controllers[3].label.c_str(), "predikcs-long-a0.5");
  assert_true(a.controllers[3].params[0].first == "alpha" && a.controllers[3].params[0].second == 0.5);
  assert_true(a.population.crossover.lo == p.population.crossover.lo &&
              r.population.delay.hi == p.population.delay.hi);
  const Scenario y = pks_study::load_scenario(kScenarios + "fetch-paper-hysteresis.scenario");
  assert_int_equal(y.controllers.size(), 7);
  assert_string_equal(y.controllers[3].label.c_str(), "predikcs-long-h10");
  assert_true(y.controllers[3].params[0].first == "best_hysteresis" &&
              y.controllers[3].params[0].second == 0.1);
  assert_true(y.population.noise.hi == p.population.noise.hi);
}

void test_errors(void** state) {
  (void)state;
  const std::string b = kBase;
  struct Case {
    std::string text;
    const char* needle;
  };
  const std::vector<Case> cases = {
      {"", "empty file"},
      {"robot fetch_gripper\n", "x.scenario:1: the first statement must be 'pks-scenario 1'"},
      {"pks-scenario 2\n", "unsupported scenario format version"},
      {b + "frobnicate 1\n", "x.scenario:14: unknown statement 'frobnicate'"},
      {b + "rate control abc\n", "x.scenario:14: bad number 'abc'"},
      {b + "rate control 0\n", "a rate must be in"},
      {b + "rate bogus 10\n", "unknown rate 'bogus'"},
      {b + "rate control 30\n", "whole multiple of the control rate"},
      {b + "caps 0.075\n", "'caps' takes 2 value(s), got 1"},
      {b + "budget_steps 1.5\n", "is not an integer"},
      {b + "budget_steps -3\n", "budget_steps must be >= 0"},
      {b + "attempts 0\n", "attempts must be in 1..10"},
      {b + "robot no_such_robot\n", "unknown robot 'no_such_robot'"},
      {b + "start_q 0 0 0\n", "start_q has 3 values"},
      {b + "start_q 0 -1.0 0 3.0 0 1.06 0\n", "outside its limits"},
      {b + "pose c 1 2 3 0 0\n", "'pose' takes NAME X Y Z ROLL PITCH YAW"},
      {b + "pose c! 1 2 3 0 0 0\n", "bad pose name 'c!'"},
      {b + "goal a\n", "goal 'a' listed twice"},
      {b + "goal nowhere\n", "goal names an undefined pose 'nowhere'"},
      {b + "task u\n  portion p\n    move m nowhere\nend\n", "x.scenario:16: undefined pose 'nowhere'"},
      {b + "task u\n  move m a\nend\n", "before the first 'portion'"},
      {b + "task u\nend\n", "task 'u' has no portion"},
      {b + "task u\n  portion p\nend\n", "portion 'p' has no phase"},
      {b + "task u\n  portion p\n    move m a\n", "x.scenario:14: task 'u' has no 'end'"},
      {b + "task u\n  portion p\n    gripper g squeeze 1\nend\n", "gripper takes 'close' or 'open'"},
      {b + "task u\n  portion p\n    move m a tol 2\nend\n", "unknown 'move' option 'tol'"},
      {b + "task u\n  portion p\n    robot x\nend\n", "unknown statement 'robot' inside task 'u'"},
      {b + "end\n", "'end' outside a task"},
      {b + "operator noise normal 0 1\n", "unknown distribution 'normal'"},
      {b + "operator noise uniform 0.3 0.1\n", "has lo > hi"},
      {b + "operator wobble fixed 1\n", "unknown operator parameter 'wobble'"},
      {b + "operator crossover fixed 0\n", "'crossover' must be > 0"},
      {b + "operator dead_zone fixed 1.0\n", "dead_zone must be < 1"},
      {b + "operator rotate_first 1.5\n", "rotate_first is a probability"},
      {b + "controller c warp-drive\n", "unknown controller kind 'warp-drive'"},
      {b + "controller c predikcs-long alpha\n", "'controller' takes LABEL KIND [KEY VALUE]"},
      {b + "controller c predikcs-long beta 2\n", "unknown controller parameter 'beta'"},
      {b + "controller c predikcs-long alpha 1 alpha 2\n", "given twice"},
      {b + "no_controller c\n", "no controller labelled 'c'"},
      {b + "include /no/such/file.scenario\n", "cannot open included file"},
      {b + "goal b\ngoal a2\n", "goal names an undefined pose 'a2'"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    char label[32];
    std::snprintf(label, sizeof label, "case %zu", i);
    expect_error(cases[i].text, cases[i].needle, label);
  }
  // More than eight goals (the profile's capacity).
  std::string many = b;
  for (int i = 0; i < 8; ++i) many += "pose g" + std::to_string(i) + " 0.6 0 0.5 0 90 0\ngoal g" + std::to_string(i) + "\n";
  expect_error(many, "at most 8 goals", "nine goals");
}

void test_include_cycle(void** state) {
  (void)state;
  const std::string path = std::string(PKS_BINARY_DIR) + "/cycle.scenario";
  {
    std::ofstream f(path);
    f << "pks-scenario 1\ninclude " << path << "\n";
  }
  try {
    (void)pks_study::load_scenario(path);
    fail();
  } catch (const ScenarioError& e) {
    assert_non_null(std::strstr(e.what(), "include cycle"));
  }
}

void test_overrides(void** state) {
  (void)state;
  // A later pose, task or controller of the same name replaces the earlier one in place.
  const std::string t = std::string(kBase) +
                        "pose a 0.7 0 0.5 0 90 0\n"
                        "task t\n  portion q\n    move only b\nend\n"
                        "controller x predikcs-long alpha 0.5\n"
                        "controller x predikcs-long alpha 1.0 budget_steps 100\n";
  const Scenario sc = pks_study::parse_scenario(t, "x.scenario", ".");
  assert_true(std::fabs(sc.find_pose("a")->world.p(0) - 0.7) < 1e-15);
  assert_int_equal(sc.poses.size(), 2);
  assert_int_equal(sc.tasks.size(), 1);
  assert_string_equal(sc.tasks[0].portions[0].name.c_str(), "q");
  assert_int_equal(sc.controllers.size(), 1);
  assert_int_equal(sc.controllers[0].params.size(), 2);
  assert_true(sc.controllers[0].params[0].second == 1.0);
}

}  // namespace

// A controller statement's keys are the C ABI's configuration table's
// (capi/config/pks_config_table.h): each parses, and a value outside its row reaches pks_init
// and is refused with the row's status.
void test_config_table_keys(void** state) {
  (void)state;
  static const pks_config_field_t rows[] = PKS_CONFIG_FIELDS_INIT;
  const std::vector<std::string> keys = pks_study::config_table_keys();
  assert_int_equal(keys.size(), sizeof(rows) / sizeof(rows[0]) - 1);  // all but period_s
  expect_error(std::string(kBase) + "controller c predikcs-long period_s 0.01\n",
               "unknown controller parameter 'period_s'", "period_s");
  for (const pks_config_field_t& r : rows) {
    const std::string key = r.key;
    if (key == "period_s") continue;
    const Scenario sc = pks_study::parse_scenario(
        std::string(kBase) + "controller c predikcs-long " + key + " 1\n", "x.scenario", ".");
    assert_int_equal(sc.controllers.size(), 1);
    if (r.kind == PKS_CFG_FLAG) continue;  // the study takes any non-zero number as 1
    pks_study::ControllerSetup s;
    s.spec = {"c", r.kind == PKS_CFG_REAL ? "predikct" : "predikcs-long",
              {{key, r.kind == PKS_CFG_REAL ? std::nan("") : r.max + 1}}};
    s.robot = &pks::robots::fetch_gripper::kModel;
    const pks_status_t want = r.kind == PKS_CFG_REAL  ? PKS_ERR_NOT_FINITE
                              : r.kind == PKS_CFG_INT ? PKS_ERR_CONFIG_INVALID
                                                      : PKS_ERR_BAD_ENUM;
    try {
      (void)pks_study::make_core_controller(s);
      fail_msg("%s: not refused", r.key);
    } catch (const std::runtime_error& e) {
      if (std::strstr(e.what(), pks_status_str(want)) == nullptr)
        fail_msg("%s: %s (want %s)", r.key, e.what(), pks_status_str(want));
    }
  }
  // Each key sets its row's field; PrediKCT's reward_* keys are its own reward's (the table's
  // tree_reward_* rows), every other kind's PrediKCS's.
  pks_config_t base;
  assert_int_equal(pks_config_default(&base, PKS_PRESET_PREDIKCT, "fetch_gripper"), PKS_OK);
  for (const char* kind : {"predikct", "predikcs-long"})
    for (const pks_config_field_t& r : rows) {
      std::string key = r.key;
      if (key == "period_s") continue;
      const bool tree_reward = key.rfind("tree_reward_", 0) == 0;
      if (std::strcmp(kind, "predikct") == 0 && tree_reward) key = key.substr(5);
      else if (std::strcmp(kind, "predikct") == 0 && key.rfind("reward_", 0) == 0) continue;
      pks_config_t cfg = base;
      const double v = r.kind == PKS_CFG_REAL ? 0.125 : r.kind == PKS_CFG_FLAG ? 1.0 : r.min + 1;
      pks_study::apply_config({"c", kind, {{key, v}}}, &cfg);
      double got;
      if (r.kind == PKS_CFG_REAL) {
        std::memcpy(&got, reinterpret_cast<const unsigned char*>(&cfg) + r.offset, sizeof(got));
      } else {
        std::int32_t i;
        std::memcpy(&i, reinterpret_cast<const unsigned char*>(&cfg) + r.offset, sizeof(i));
        got = i;
      }
      if (got != v) fail_msg("%s %s: field %s is %g, not %g", kind, key.c_str(), r.field, got, v);
    }
  pks_config_t cfg = base;
  pks_study::apply_config({"c", "predikct", {{"reward_distance", 3.0}}}, &cfg);
  assert_true(cfg.predikct.reward.distance == 3.0 &&
              cfg.predikcs.reward.distance == base.predikcs.reward.distance);
  cfg = base;
  pks_study::apply_config({"c", "predikcs", {{"reward_distance", 3.0}}}, &cfg);
  assert_true(cfg.predikcs.reward.distance == 3.0 &&
              cfg.predikct.reward.distance == base.predikct.reward.distance);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_base_parses),    cmocka_unit_test(test_shipped_scenarios),
      cmocka_unit_test(test_errors),         cmocka_unit_test(test_include_cycle),
      cmocka_unit_test(test_overrides),      cmocka_unit_test(test_config_table_keys),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
