/* SPDX-License-Identifier: MIT */
/* Every entry point of the C ABI, for every preset and both profiles, with allocation trapped
 * (tests/common/alloc_guard.c): not one malloc, calloc, realloc or free, at init or per cycle.
 * The controller memory itself comes from the test, before the guard is armed. Not run under
 * ASan (it owns malloc): label no-asan. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "alloc_guard.h"
#include "capi_test_util.h"
#include "pks_cmocka.h"
#include "predikcs.h"

static int64_t fake_now(void* ctx) {
  int64_t* t = (int64_t*)ctx;
  *t += 500;
  return *t;
}

static void test_guard_detects_allocation(void** s) {
  void* volatile p;
  (void)s;
  pks_alloc_guard_arm();
  p = malloc(64);
  free(p);
  assert_int_equal(pks_alloc_guard_disarm(), 2);
}

static void run(pks_block_t* blk, int preset, int profile, int cycles) {
  pks_config_t cfg;
  pks_controller_t* c = NULL;
  int64_t t = 0;
  pks_pose_t goals[2];
  double q[PKS_MAX_DOF], J[6 * PKS_MAX_DOF], m, prob[PKS_MAX_GOALS];
  int32_t n;
  pks_diagnostics_t d;
  pks_robot_info_t info;
  pks_profile_info_t pi;
  pks_budget_t b = {100, 0}, timed = {1000000, 20000};
  size_t allocs;
  int i, j;
  memset(goals, 0, sizeof(goals));
  goals[0].pos_m[0] = 0.8;
  goals[0].quat_wxyz[0] = 1.0;
  goals[1].pos_m[1] = 0.6;
  goals[1].quat_wxyz[0] = 1.0;
  memcpy(q, kPksHomeQ, sizeof(q));

  pks_alloc_guard_arm();
  assert_int_equal(pks_config_default(&cfg, preset, "fetch_gripper"), PKS_OK);
  assert_int_equal(pks_config_fit_profile(&cfg, profile), PKS_OK);
  cfg.port.now_ns = fake_now;
  cfg.port.ctx = &t;
  assert_int_equal(pks_init(blk->mem, blk->size, &cfg, &c), PKS_OK);
  assert_int_equal(pks_set_goals(c, goals, 2), PKS_OK);
  for (i = 0; i < cycles; ++i) {
    pks_input_t in = pks_input_at(q, 0.05 * (i % 3 - 1), 0.1 * (i + 1));
    pks_output_t out;
    in.twist_ang_rad_s[2] = 0.1;
    in.gripper_events = i % 97 == 0;
    assert_int_equal(pks_step(c, &in, i % 2 ? &b : &timed, &out), PKS_OK);
    assert_int_equal(pks_search(c, &b, NULL), PKS_OK);
    for (j = 0; j < PKS_MAX_DOF; ++j) q[j] += out.qdot_rad_s[j] * cfg.period_s;
    if (i % 50 == 0) {
      in.q_rad[0] = NAN; /* the error path allocates nothing either */
      assert_int_equal(pks_step(c, &in, &b, &out), PKS_ERR_NOT_FINITE);
      assert_int_equal(pks_reset_belief(c), PKS_OK);
      assert_int_equal(pks_get_belief(c, prob, &n), PKS_OK);
      assert_int_equal(pks_get_diagnostics(c, &d), PKS_OK);
      assert_int_equal(pks_get_robot_info(c, &info), PKS_OK);
      assert_int_equal(pks_fk(c, q, &goals[0], NULL), PKS_OK);
      assert_int_equal(pks_jacobian(c, q, J), PKS_OK);
      assert_int_equal(pks_manipulability(c, q, &m), PKS_OK);
      /* A caller's nullspace target for the next 25 cycles (and its error path). */
      assert_int_equal(pks_set_nullspace_target(c, kPksHomeQ, PKS_MAX_DOF), PKS_OK);
      assert_int_equal(pks_set_nullspace_target(c, kPksHomeQ, 3), PKS_ERR_SIZE);
      (void)pks_status_str(PKS_ERR_NULL);
      (void)pks_profile_info(profile, &pi);
    }
    if (i % 50 == 25) assert_int_equal(pks_clear_nullspace_target(c), PKS_OK);
  }
  assert_int_equal(pks_clear_goals(c), PKS_OK);
  assert_int_equal(pks_reset(c), PKS_OK);
  allocs = pks_alloc_guard_disarm();
  printf("preset %d, profile %d: %d cycles, %zu allocations\n", preset, profile, cycles, allocs);
  assert_int_equal(allocs, 0);
}

static void test_no_allocation(void** s) {
  pks_block_t blk;
  int p, prof;
  (void)s;
  assert_int_equal(pks_block_alloc(&blk, PKS_CONTROLLER_SIZE_DESKTOP), 0);
  for (prof = 0; prof < 2; ++prof)
    for (p = 0; p < PKS_PRESET_COUNT; ++p)
      run(&blk, p, prof, p == PKS_PRESET_PREDIKCT ? 200 : 1000);
  pks_block_free(&blk);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_guard_detects_allocation),
      cmocka_unit_test(test_no_allocation),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
