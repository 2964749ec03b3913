// SPDX-License-Identifier: MIT
// pks-tune (tools/tune): the weights file round trip, the generated header, the study's
// `weights FILE` controller key, and the quick mode's determinism (same seed, same bytes).
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "pks_study/scenario.hpp"
#include "pks_tune/tune.hpp"
#include "pks_cmocka.h"

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void spit(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

void test_round_trip(void**) {
  pks_tune::Weights w;
  w.distance = -50.0;
  w.manipulability = pks_tune::round_sig(12.3456789, 4);
  w.joint_limit = pks_tune::round_sig(-0.000812345, 4);
  w.limit_zone = 0.2;
  assert_true(w.manipulability == 12.35);
  const std::string a = pks_tune::format_weights(w, {"a comment", "round 1: figures"});
  const pks_tune::Weights r = pks_tune::parse_weights(a, "test");
  assert_true(r.distance == w.distance && r.manipulability == w.manipulability &&
              r.joint_limit == w.joint_limit && r.limit_zone == w.limit_zone);
  assert_true(pks_tune::format_weights(r, {"a comment", "round 1: figures"}) == a);
  // Many values: 4 significant digits survive the file exactly.
  for (int i = 0; i < 2000; ++i) {
    const double x = pks_tune::round_sig(std::pow(10.0, -4.0 + 9.0 * i / 2000.0) * (i % 2 ? -1 : 1), 4);
    pks_tune::Weights v;
    v.manipulability = x;
    v.limit_zone = std::fabs(x) <= 10.0 ? std::fabs(x) : 0.1;
    const pks_tune::Weights u = pks_tune::parse_weights(pks_tune::format_weights(v, {}), "loop");
    assert_true(u.manipulability == x);
    assert_true(u.limit_zone == v.limit_zone);
  }
  // A bad file is refused.
  bool threw = false;
  try {
    pks_tune::parse_weights("pks-reward 1\ndistance -50\n", "bad");
  } catch (const std::exception&) {
    threw = true;
  }
  assert_true(threw);
  // The header holds the same numbers in pks_reward_t order.
  const std::string h = pks_tune::format_header(w, {"x"});
  assert_true(h.find("#define PKS_REWARD_TUNED_INIT { -50.0, 12.35, -0.0008123, 0.0, 0.2 }") != std::string::npos);
}

void test_study_weights_key(void**) {
  const std::string dir = PKS_BINARY_DIR;
  spit(dir + "/good.weights", "pks-reward 1\ndistance -40\nmanipulability 7.5\njoint_limit -1\nlimit_zone 0.2\n");
  spit(dir + "/bad.weights", "pks-reward 1\ndistance -40\nmanipulability 7.5\n");
  const std::string head = "pks-scenario 1\ninclude " + std::string(PKS_SOURCE_DIR) + "/scenarios/fetch-paper.scenario\n";
  const pks_study::Scenario sc = pks_study::parse_scenario(
      head + "controller t predikcs-long alpha 1 weights good.weights\n", "x.scenario", dir);
  const pks_study::ControllerSpec* t = nullptr;
  for (const auto& c : sc.controllers)
    if (c.label == "t") t = &c;
  assert_non_null(t);
  assert_int_equal(t->params.size(), 5);
  assert_string_equal(t->params[1].first.c_str(), "reward_distance");
  assert_true(t->params[1].second == -40.0);
  assert_true(t->params[2].second == 7.5 && t->params[3].second == -1.0 && t->params[4].second == 0.2);
  const char* bad[] = {"controller t predikcs-long weights bad.weights\n",
                       "controller t predikcs-long weights missing.weights\n",
                       "controller t predikcs-long reward_manipulability 3 weights good.weights\n"};
  for (const char* b : bad) {
    bool threw = false;
    try {
      pks_study::parse_scenario(head + b, "x.scenario", dir);
    } catch (const pks_study::ScenarioError& e) {
      threw = std::string(e.what()).find("x.scenario:") != std::string::npos;
    }
    assert_true(threw);
  }
}

pks_tune::TuneOptions quick(const std::string& out, std::uint64_t seed) {
  pks_tune::TuneOptions o;
  o.train = {std::string(PKS_SOURCE_DIR) + "/scenarios/tune-train-a.scenario"};
  o.out = out;
  o.seed = seed;
  pks_tune::set_quick(&o);  // what pks-tune --quick runs
  o.progress = false;
  o.jobs = 2;
  o.date = "2026-01-01";
  return o;
}

void test_quick_deterministic(void**) {
  const std::string a = std::string(PKS_BINARY_DIR) + "/quick-a", b = std::string(PKS_BINARY_DIR) + "/quick-b";
  mkdir(a.c_str(), 0777);
  mkdir(b.c_str(), 0777);
  const pks_tune::TuneResult ra = pks_tune::run_tune(quick(a, 7));
  pks_tune::TuneOptions ob = quick(b, 7);
  ob.jobs = 1;  // another schedule, the same result
  const pks_tune::TuneResult rb = pks_tune::run_tune(ob);
  assert_int_equal(ra.rounds.size(), 2);
  assert_true(ra.rounds[0].decisions > 0);
  const std::string wa = slurp(a + "/weights.txt"), wb = slurp(b + "/weights.txt");
  assert_true(!wa.empty());
  assert_true(wa == wb);
  assert_true(slurp(a + "/predikcs_reward_tuned.h") == slurp(b + "/predikcs_reward_tuned.h"));
  assert_true(wa.find("2026-01-01") != std::string::npos);
  assert_true(wa.find("# round 2:") != std::string::npos);
  // The file the study and the C ABI load.
  const pks_tune::Weights w = pks_tune::parse_weights(wa, "quick");
  assert_true(w.distance == -50.0);
  assert_true(w.manipulability == ra.final.manipulability && w.joint_limit == ra.final.joint_limit);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_study_weights_key),
      cmocka_unit_test(test_quick_deterministic),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
