// SPDX-License-Identifier: MIT
// Runs thousands of cycles of every controller with allocation trapped: any malloc, calloc,
// realloc or free (operator new ends in malloc) while armed fails the test. Also proves that the
// guard itself works. Not run under ASan (ASan owns malloc): label no-asan.
#include <cstdio>
#include <cstdlib>

#include "alloc_guard.h"
#include "controller_fixture.hpp"

#include "pks_cmocka.h"

using namespace pks;
using namespace pks_test;

static void test_guard_detects_allocation(void** s) {
  (void)s;
  pks_alloc_guard_arm();
  void* volatile p = std::malloc(64);
  std::free(p);
  assert_int_equal(pks_alloc_guard_disarm(), 2);
}

static void run_without_allocating(Preset preset, int cycles, bool sns = false,
                                   bool gamepad = false) {
  pks::Params p = pks::preset_params(preset);
  p.seed = 42;
  p.sns = p.sns || sns;  // the executor with every algorithm
  if (gamepad) p.op_model = pks::OperatorModelKind::kGamepad;  // its scalar rollouts
  std::unique_ptr<Ctl> c(new Ctl());  // the test allocates the state; the library must not
  assert_true(c->init(p, fetch()) == pks::CoreStatus::kOk);
  set_test_goals(c.get());
  Gen g(42);
  Vec q;
  q << 0, -1.0, 0, 0.95, 0, 1.06, 0;
  Budget b;
  b.steps = 200;
  pks_alloc_guard_arm();
  for (int i = 0; i < cycles; ++i) {
    StepInput<N> in;
    in.q = q;
    in.v = Vec::Zero();
    in.twist = g.twist();
    in.now_s = in.twist_time_s = 0.1 * (i + 1);
    in.gripper_event = i % 97 == 0;
    StepOutput<N> out;
    c->step(in, b, &out);
    c->search(b);
    q += 0.1 * out.qdot;
  }
  const size_t n = pks_alloc_guard_disarm();
  std::printf("preset %d%s%s: %d cycles, %zu allocations\n", static_cast<int>(preset),
              sns ? " (sns)" : "", gamepad ? " (gamepad model)" : "", cycles, n);
  assert_int_equal(n, 0);
}

static void test_no_allocation(void** s) {
  (void)s;
  const Preset all[] = {Preset::kMinNorm, Preset::kDamped, Preset::kGradientProjection,
                        Preset::kPrediKCT, Preset::kPrediKCSShort, Preset::kPrediKCSLong,
                        Preset::kPrediKCSOnRobot, Preset::kMinNormSns, Preset::kDampedSns,
                        Preset::kServoLike};
  for (Preset p : all) run_without_allocating(p, p == Preset::kPrediKCT ? 500 : 3000);
  for (Preset p : all) run_without_allocating(p, p == Preset::kPrediKCT ? 200 : 1000, true);
  // The gamepad operator model where an operator model runs (PrediKCT and PrediKCS).
  const Preset searched[] = {Preset::kPrediKCT, Preset::kPrediKCSShort, Preset::kPrediKCSLong,
                             Preset::kPrediKCSOnRobot};
  for (Preset p : searched) run_without_allocating(p, p == Preset::kPrediKCT ? 200 : 1000, false, true);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_guard_detects_allocation),
      cmocka_unit_test(test_no_allocation),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
