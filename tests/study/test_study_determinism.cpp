// SPDX-License-Identifier: MIT
// A short study run is deterministic: the same seed gives bit-identical results whether it runs
// on one worker thread or two (every trial's generators depend on seed, participant, task and
// attempt only), and another seed gives other results. A traced run (PKS_STUDY_TRACE_DIR)
// gives the same results and one row per control cycle.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <unistd.h>

#include "pks_study/sim.hpp"

#include "pks_cmocka.h"  // last: see the header

namespace {

const char* kShort =
    "pks-scenario 1\n"
    "robot fetch_gripper\n"
    "root_offset -0.086875 0 0.37743\n"
    "start_q 0 -1.0 0 0.95 0 1.06 0\n"
    "pose a 0.75 0.10 0.75 0 58 0\n"
    "pose b 0.75 0.10 0.75 0 58 20\n"
    "goal a\n"
    "goal b\n"
    "task t\n"
    "  portion p\n"
    "    move m1 a\n"
    "    gripper g close 0.3\n"
    "    move m2 b\n"
    "end\n"
    "participants 2\n"
    "operator crossover uniform 0.5 0.9\n"
    "operator noise uniform 0.05 0.2\n"
    "budget_steps 200\n"
    "controller min-norm min-norm\n"
    "controller predikcs-long predikcs-long\n"
    "controller ik-target ik-target\n"
    "controller predikct predikct\n";

bool same(const pks_study::StudyResult& a, const pks_study::StudyResult& b) {
  if (a.trials.size() != b.trials.size() || a.hea_threshold != b.hea_threshold) return false;
  for (size_t i = 0; i < a.trials.size(); ++i) {
    const pks_study::TrialResult &x = a.trials[i], &y = b.trials[i];
    if (x.participant != y.participant || x.controller != y.controller || x.success != y.success ||
        x.time_s != y.time_s || x.metrics.path != y.metrics.path ||
        x.metrics.joint != y.metrics.joint || x.metrics.local_error != y.metrics.local_error ||
        x.metrics.errors != y.metrics.errors || x.search_units != y.search_units ||
        a.hea[i] != b.hea[i])
      return false;
  }
  return true;
}

pks_study::Scenario short_scenario() { return pks_study::parse_scenario(kShort, "short.scenario", "."); }

// Seed 42, no progress line.
pks_study::StudyOptions short_options() {
  pks_study::StudyOptions o;
  o.seed = 42;
  o.progress = false;
  return o;
}

void test_deterministic(void** state) {
  (void)state;
  const pks_study::Scenario sc = short_scenario();
  pks_study::StudyOptions o = short_options();
  std::printf("seed %llu\n", static_cast<unsigned long long>(o.seed));
  o.jobs = 1;
  const pks_study::StudyResult a = pks_study::run_study(sc, o);
  o.jobs = 2;
  const pks_study::StudyResult b = pks_study::run_study(sc, o);
  assert_int_equal(a.trials.size(), 2 * 1 * 4);
  for (const auto& t : a.trials) {
    std::printf("participant %d controller %d: success %d, %.2f s, local error %.6f, %lld units\n",
                t.participant, t.controller, t.success, t.time_s, t.metrics.local_error,
                static_cast<long long>(t.search_units));
    assert_true(t.success);
    assert_true(t.metrics.errors.size() > 0);
  }
  // PrediKCS spent its budget: 200 units per 10 Hz cycle.
  assert_true(a.trials[1].search_units > 40 * 200);  // ~5 s at 10 Hz, 200 units per cycle
  assert_true(same(a, b));
  o.seed = 43;
  const pks_study::StudyResult c = pks_study::run_study(sc, o);
  assert_false(same(a, c));
}

// PKS_STUDY_TRACE_DIR: one CSV per attempt with a header and a row per control cycle; the
// results are those of the untraced run.
void test_trace(void** state) {
  (void)state;
  const pks_study::Scenario sc = short_scenario();
  pks_study::StudyOptions o = short_options();
  o.jobs = 2;
  const pks_study::StudyResult plain = pks_study::run_study(sc, o);
  char dir[] = "/tmp/pks_trace_XXXXXX";
  assert_non_null(mkdtemp(dir));
  assert_int_equal(setenv("PKS_STUDY_TRACE_DIR", dir, 1), 0);
  const pks_study::StudyResult traced = pks_study::run_study(sc, o);
  assert_int_equal(unsetenv("PKS_STUDY_TRACE_DIR"), 0);
  assert_true(same(plain, traced));
  for (const auto& t : traced.trials) {
    const std::string label = sc.controllers[static_cast<size_t>(t.controller)].label;
    const std::string f = std::string(dir) + "/p" + std::to_string(t.participant) + "_t_" + label + "_a0.csv";
    std::ifstream in(f);
    assert_true(in.good());
    std::string line;
    int rows = -1;  // the header
    bool header_ok = false;
    while (std::getline(in, line)) {
      if (rows < 0) header_ok = line.rfind("t,phase,q0,", 0) == 0 && line.find(",flags") != std::string::npos;
      ++rows;
    }
    std::printf("%s: %d rows, %d cycles\n", f.c_str(), rows, t.cycles);
    assert_true(header_ok);
    assert_true(t.cycles > 0);
    assert_int_equal(rows, t.cycles);  // one successful attempt: its cycles are the trial's
    std::remove(f.c_str());
  }
  assert_int_equal(rmdir(dir), 0);
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_deterministic),
                                     cmocka_unit_test(test_trace)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
