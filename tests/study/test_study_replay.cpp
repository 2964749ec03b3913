// SPDX-License-Identifier: MIT
// pks-replay's core (tools/replay/replay.cpp) on the real sample recording: the twist stream at
// its recorded timing through every controller, deterministic, with PrediKCS on the line
// operator model, and the real arm's own trajectory measured the same way.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "replay.hpp"

#include "pks_cmocka.h"  // last: see the header

namespace {

const std::string kBag = std::string(PKS_SHARED_DIR) + "/data/fetch-teleop/sample_bags_baseline.bag";

void test_replay_sample(void** state) {
  (void)state;
  const pks_replay::Recording rec = pks_replay::load_recording(kBag);
  assert_int_equal(rec.t.size(), 320);
  assert_true(rec.t[0] == 0.0 && std::fabs(rec.t.back() - 3.586) < 0.01);
  assert_true(rec.median_interval_s > 0.008 && rec.median_interval_s < 0.012);  // ~100 Hz
  pks_replay::ReplayOptions opt;
  opt.budget_steps_per_s = 20000.0;  // small: this also runs under ASan
  for (const pks_study::ControllerSpec& spec : pks_study::default_controllers()) {
    const pks_replay::ReplayResult a = pks_replay::replay(rec, spec, opt);
    std::printf("%-20s local error %.5f, %zu actions, path %.3f, %d control steps, gap %.3f\n",
                spec.label.c_str(), a.metrics.local_error, a.metrics.errors.size(), a.metrics.path,
                a.control_steps, a.max_joint_gap);
    assert_true(std::isfinite(a.metrics.local_error) && std::isfinite(a.metrics.path));
    // One step per message plus the zero-twist steps of the pauses.
    assert_true(a.control_steps >= 320);
    // 20 Hz over ~3.8 s: every tick with a command is an action.
    assert_true(a.metrics.errors.size() >= 60 && a.metrics.errors.size() <= 80);
    assert_true(a.metrics.path > 0.0);
    if (spec.kind == "min-norm" || spec.kind == "predikcs-long") {
      const pks_replay::ReplayResult b = pks_replay::replay(rec, spec, opt);
      assert_true(a.metrics.errors == b.metrics.errors);
    }
  }
  const pks_replay::ReplayResult real = pks_replay::measure_recorded(rec, opt);
  std::printf("recorded (real arm): local error %.5f, %zu actions\n", real.metrics.local_error,
              real.metrics.errors.size());
  assert_true(real.metrics.errors.size() >= 60);
  assert_true(std::isfinite(real.metrics.local_error));
}

// PKS_STUDY_TRACE_DIR: one CSV per recording and controller, a header and a row per control
// step; the traced run gives the same errors as the untraced one.
void test_replay_trace(void** state) {
  (void)state;
  const pks_replay::Recording rec = pks_replay::load_recording(kBag);
  pks_replay::ReplayOptions opt;
  opt.budget_steps_per_s = 20000.0;
  const pks_study::ControllerSpec spec{"predikcs", "predikcs", {}};
  const pks_replay::ReplayResult plain = pks_replay::replay(rec, spec, opt);
  char dir[] = "/tmp/pks_replay_trace_XXXXXX";
  assert_non_null(mkdtemp(dir));
  assert_int_equal(setenv("PKS_STUDY_TRACE_DIR", dir, 1), 0);
  const pks_replay::ReplayResult traced = pks_replay::replay(rec, spec, opt);
  assert_int_equal(unsetenv("PKS_STUDY_TRACE_DIR"), 0);
  assert_true(plain.metrics.errors == traced.metrics.errors);
  const std::string f = std::string(dir) + "/sample_bags_baseline.bag_predikcs.csv";
  std::ifstream in(f);
  assert_true(in.good());
  std::string line;
  std::getline(in, line);
  assert_true(line.rfind("t,u0,u1,u2,u3,u4,u5,q0,", 0) == 0);
  assert_true(line.find(",task_scale,manipulability,flags") != std::string::npos);
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  assert_int_equal(rows, traced.control_steps);
  in.close();
  assert_int_equal(std::remove(f.c_str()), 0);
  assert_int_equal(rmdir(dir), 0);
}

void test_bad_file(void** state) {
  (void)state;
  try {
    (void)pks_replay::load_recording("/no/such.bag");
    fail();
  } catch (const std::runtime_error&) {
  }
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_replay_sample), cmocka_unit_test(test_replay_trace),
                                      cmocka_unit_test(test_bad_file)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
