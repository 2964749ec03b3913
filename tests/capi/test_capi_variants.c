/* SPDX-License-Identifier: MIT */
/* The CPU variants of the library (predikcs.h, "CPU variants") against each other, bit for bit:
 * the same configurations, inputs and unit budgets through every variant this CPU runs, forced
 * with cpu_variant; every output (velocities, flags, targets, manipulability, units) and the
 * search counters must equal the baseline's. Also: what AUTO resolves to, that the variants
 * with lanes really ran them (and the baseline did not), and the refusals.
 *
 * Usage: test_capi_variants [cycles] [seed]   (defaults 400 and 20261217; the seed is printed) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"
#include "pks_cmocka.h"
#include "predikcs.h"

static long g_cycles = 400;
static uint64_t g_seed = 20261217u;

typedef struct run_case_t {
  const char* name;
  pks_preset_t preset;
  pks_profile_t profile;
  const char* robot;
  int lanes_expected; /* PrediKCS with the goal model on the desktop profile */
} run_case_t;

static const run_case_t kCases[] = {
    {"predikcs-long desktop fetch_gripper", PKS_PRESET_PREDIKCS_LONG, PKS_PROFILE_DESKTOP,
     "fetch_gripper", 1},
    {"predikcs-on-robot desktop fetch_gripper", PKS_PRESET_PREDIKCS_ON_ROBOT, PKS_PROFILE_DESKTOP,
     "fetch_gripper", 1},
    {"predikcs-short desktop kinova_gen3", PKS_PRESET_PREDIKCS_SHORT, PKS_PROFILE_DESKTOP,
     "kinova_gen3", 1},
    {"predikct desktop fetch_wrist", PKS_PRESET_PREDIKCT, PKS_PROFILE_DESKTOP, "fetch_wrist", 0},
    {"predikcs-long mcu fetch_gripper", PKS_PRESET_PREDIKCS_LONG, PKS_PROFILE_MCU, "fetch_gripper",
     0},
    {"gradient-projection desktop fetch_gripper", PKS_PRESET_GRADIENT_PROJECTION,
     PKS_PROFILE_DESKTOP, "fetch_gripper", 0},
};
#define N_CASES (sizeof kCases / sizeof kCases[0])

/* What one run produced: every output, then the final counters. */
typedef struct record_t {
  pks_output_t* out;
  pks_diagnostics_t diag;
} record_t;

static void set_goals(pks_controller_t* c, int max_goals) {
  pks_pose_t g[4];
  const double pts[4][3] = {{0.75, 0.0, -0.55}, {0.3, 0.6, -0.5}, {0.8, -0.4, 0.1}, {0.2, 0.7, 0.1}};
  int i, n = max_goals < 4 ? max_goals : 4;
  for (i = 0; i < n; ++i) {
    memcpy(g[i].pos_m, pts[i], sizeof g[i].pos_m);
    g[i].quat_wxyz[0] = i % 2 == 0 ? 0.70710678118654752 : 1.0;
    g[i].quat_wxyz[1] = 0.0;
    g[i].quat_wxyz[2] = i % 2 == 0 ? 0.70710678118654752 : 0.0;
    g[i].quat_wxyz[3] = 0.0;
  }
  assert_int_equal(pks_set_goals(c, g, n), PKS_OK);
}

/* A closed loop: the arm follows the output; gamepad-like twists, one mode at a time, with
 * silences and gripper events; budgets in units (deterministic), some of them small so that a
 * batch of lanes ends midway. */
static void run(const run_case_t* rc, pks_cpu_variant_t variant, record_t* rec) {
  pks_config_t cfg;
  pks_block_t b = {NULL, NULL, 0};
  pks_controller_t* c = NULL;
  pks_robot_info_t info;
  pks_rng_t r;
  double q[PKS_MAX_DOF];
  double lin[3] = {0, 0, 0}, ang[3] = {0, 0, 0};
  long i;
  int j;
  r.s = g_seed;
  assert_int_equal(pks_config_default(&cfg, rc->preset, rc->robot), PKS_OK);
  cfg.profile = rc->profile;
  cfg.cpu_variant = variant;
  cfg.seed = g_seed ^ 0x5a5au;
  assert_int_equal(pks_block_alloc(&b, pks_controller_size(rc->profile)), 0);
  assert_int_equal(pks_init(b.mem, b.size, &cfg, &c), PKS_OK);
  assert_int_equal(pks_get_robot_info(c, &info), PKS_OK);
  set_goals(c, info.max_goals);
  for (j = 0; j < PKS_MAX_DOF; ++j) q[j] = j < 7 ? kPksHomeQ[j] : 0.0;
  if (strcmp(rc->robot, "kinova_gen3") == 0)
    for (j = 0; j < PKS_MAX_DOF; ++j) q[j] = 0.3 * (double)(j % 3) - 0.2;
  for (i = 0; i < g_cycles; ++i) {
    pks_input_t in;
    pks_budget_t bud;
    const double now = 0.1 * (double)(i + 1);
    if (i % 25 == 0) { /* a new gamepad command: one axis of one mode, or nothing */
      const int mode = pks_rng_int(&r, 3), axis = pks_rng_int(&r, 3);
      const double sgn = pks_rng_int(&r, 2) ? 1.0 : -1.0;
      memset(lin, 0, sizeof lin);
      memset(ang, 0, sizeof ang);
      if (mode == 0) lin[axis] = 0.05 * sgn;
      if (mode == 1) ang[axis] = 0.2 * sgn;
    }
    in = pks_input_at(q, 0.0, now);
    memcpy(in.twist_lin_m_s, lin, sizeof lin);
    memcpy(in.twist_ang_rad_s, ang, sizeof ang);
    in.gripper_events = i % 150 == 149 ? 1u : 0u;
    bud.max_units = i % 7 == 3 ? 1 + pks_rng_int(&r, 9) : 40 + pks_rng_int(&r, 400);
    bud.budget_ns = 0;
    /* A caller's nullspace target over the middle fifth of the run (the posture then). */
    if (i == 2 * g_cycles / 5) assert_int_equal(pks_set_nullspace_target(c, q, info.dof), PKS_OK);
    if (i == 3 * g_cycles / 5) assert_int_equal(pks_clear_nullspace_target(c), PKS_OK);
    assert_int_equal(pks_step(c, &in, &bud, &rec->out[i]), PKS_OK);
    for (j = 0; j < info.dof; ++j) {
      q[j] += rec->out[i].qdot_rad_s[j] * cfg.period_s;
      if (info.joint_type[j] != PKS_JOINT_CONTINUOUS) {
        if (q[j] < info.limits[j].lower) q[j] = info.limits[j].lower;
        if (q[j] > info.limits[j].upper) q[j] = info.limits[j].upper;
      }
    }
    if (i % 11 == 5) {
      pks_budget_t idle = {25 + pks_rng_int(&r, 200), 0};
      int64_t spent = 0;
      assert_int_equal(pks_search(c, &idle, &spent), PKS_OK);
    }
  }
  assert_int_equal(pks_get_diagnostics(c, &rec->diag), PKS_OK);
  assert_int_equal(rec->diag.cpu_variant, variant);
  pks_block_free(&b);
}

static int same_bits(const void* a, const void* b, size_t n) { return memcmp(a, b, n) == 0; }

static void test_every_variant_equals_baseline(void** state) {
  size_t k;
  long i;
  int v, compared = 0;
  (void)state;
  printf("seed %llu, %ld cycles per run; this CPU: auto = %s\n", (unsigned long long)g_seed,
         g_cycles, pks_cpu_variant_name(pks_cpu_variant_auto()));
  for (k = 0; k < N_CASES; ++k) {
    record_t base;
    base.out = calloc((size_t)g_cycles, sizeof(pks_output_t));
    assert_non_null(base.out);
    run(&kCases[k], PKS_CPU_BASELINE, &base);
    /* The baseline runs rollouts one at a time: the variants' lanes are what is compared. */
    assert_int_equal(base.diag.lane_batches, 0);
    for (v = PKS_CPU_AVX2; v < PKS_CPU_VARIANT_COUNT; ++v) {
      record_t rec;
      if (!pks_cpu_variant_supported(v)) {
        printf("  %-44s %-8s not run by this CPU or library\n", kCases[k].name,
               pks_cpu_variant_name(v));
        continue;
      }
      rec.out = calloc((size_t)g_cycles, sizeof(pks_output_t));
      assert_non_null(rec.out);
      run(&kCases[k], v, &rec);
      for (i = 0; i < g_cycles; ++i) {
        if (!same_bits(&rec.out[i], &base.out[i], sizeof(pks_output_t))) {
          fprintf(stderr, "%s: %s differs from baseline at cycle %ld (seed %llu)\n",
                  kCases[k].name, pks_cpu_variant_name(v), i, (unsigned long long)g_seed);
          fail();
        }
      }
      assert_int_equal(rec.diag.rollout_steps, base.diag.rollout_steps);
      assert_int_equal(rec.diag.arms_completed, base.diag.arms_completed);
      assert_int_equal(rec.diag.search_units, base.diag.search_units);
      assert_int_equal(rec.diag.reevaluations, base.diag.reevaluations);
      if (kCases[k].lanes_expected) assert_true(rec.diag.lane_batches > 0);
      printf("  %-44s %-8s identical: %ld outputs, %llu rollout steps, %llu lane batches\n",
             kCases[k].name, pks_cpu_variant_name(v), g_cycles,
             (unsigned long long)rec.diag.rollout_steps,
             (unsigned long long)rec.diag.lane_batches);
      ++compared;
      free(rec.out);
    }
    free(base.out);
  }
  printf("%d variant runs compared with the baseline\n", compared);
  /* Not vacuous where the CPU runs a variant (every case compared with each it runs). */
  if (pks_cpu_variant_auto() != PKS_CPU_BASELINE) assert_true(compared >= (int)N_CASES);
}

static void test_auto_and_refusals(void** state) {
  pks_config_t cfg;
  pks_block_t b = {NULL, NULL, 0};
  pks_controller_t* c = NULL;
  pks_diagnostics_t d;
  int v;
  (void)state;
  assert_int_equal(pks_cpu_variant_supported(PKS_CPU_AUTO), 1);
  assert_int_equal(pks_cpu_variant_supported(PKS_CPU_BASELINE), 1);
  assert_int_equal(pks_cpu_variant_supported(-1), 0);
  assert_int_equal(pks_cpu_variant_supported(PKS_CPU_VARIANT_COUNT), 0);
  assert_null(pks_cpu_variant_name(PKS_CPU_VARIANT_COUNT));
  assert_string_equal(pks_cpu_variant_name(PKS_CPU_AVX512), "avx512");
  assert_true(pks_cpu_variant_supported(pks_cpu_variant_auto()));
  assert_true(pks_cpu_variant_auto() != PKS_CPU_AUTO);
  /* AUTO picks the widest supported. */
  for (v = PKS_CPU_VARIANT_COUNT - 1; v > PKS_CPU_AUTO; --v)
    if (pks_cpu_variant_supported(v)) break;
  assert_int_equal(pks_cpu_variant_auto(), v);

  assert_int_equal(pks_config_default(&cfg, PKS_PRESET_PREDIKCS_LONG, "fetch_gripper"), PKS_OK);
  assert_int_equal(cfg.cpu_variant, PKS_CPU_AUTO);
  assert_int_equal(pks_block_alloc(&b, pks_controller_size(PKS_PROFILE_DESKTOP)), 0);
  assert_int_equal(pks_init(b.mem, b.size, &cfg, &c), PKS_OK);
  assert_int_equal(pks_get_diagnostics(c, &d), PKS_OK);
  assert_int_equal(d.cpu_variant, pks_cpu_variant_auto());
  /* Each variant's controller answers every call (not only pks_step). */
  for (v = PKS_CPU_BASELINE; v < PKS_CPU_VARIANT_COUNT; ++v) {
    cfg.cpu_variant = v;
    if (!pks_cpu_variant_supported(v)) {
      assert_int_equal(pks_init(b.mem, b.size, &cfg, &c), PKS_ERR_CPU_VARIANT);
      assert_null(c);
      continue;
    }
    assert_int_equal(pks_init(b.mem, b.size, &cfg, &c), PKS_OK);
    {
      pks_pose_t pose;
      double J[6 * PKS_MAX_DOF], m = 0.0, prob[PKS_MAX_GOALS];
      int32_t count = -1;
      pks_robot_info_t info;
      int64_t spent = 7;
      pks_budget_t bud = {10, 0};
      assert_int_equal(pks_fk(c, kPksHomeQ, &pose, NULL), PKS_OK);
      assert_int_equal(pks_jacobian(c, kPksHomeQ, J), PKS_OK);
      assert_int_equal(pks_manipulability(c, kPksHomeQ, &m), PKS_OK);
      assert_true(m > 0.0);
      assert_int_equal(pks_get_robot_info(c, &info), PKS_OK);
      assert_int_equal(info.dof, 7);
      assert_int_equal(pks_get_belief(c, prob, &count), PKS_OK);
      assert_int_equal(pks_clear_goals(c), PKS_OK);
      assert_int_equal(pks_reset_belief(c), PKS_OK);
      assert_int_equal(pks_search(c, &bud, &spent), PKS_ERR_OUT_OF_ORDER);
      assert_int_equal(pks_reset(c), PKS_OK);
      assert_int_equal(pks_get_diagnostics(c, &d), PKS_OK);
      assert_int_equal(d.cpu_variant, v);
      assert_int_equal(d.rejected_calls, 1);
    }
  }
  cfg.cpu_variant = PKS_CPU_VARIANT_COUNT;
  assert_int_equal(pks_init(b.mem, b.size, &cfg, &c), PKS_ERR_BAD_ENUM);
  cfg.cpu_variant = -1;
  assert_int_equal(pks_init(b.mem, b.size, &cfg, &c), PKS_ERR_BAD_ENUM);
  cfg.cpu_variant = PKS_CPU_AUTO;
  cfg.reserved0 = 1;
  assert_int_equal(pks_init(b.mem, b.size, &cfg, &c), PKS_ERR_CONFIG_INVALID);
  pks_block_free(&b);
}

int main(int argc, char** argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_auto_and_refusals),
      cmocka_unit_test(test_every_variant_equals_baseline),
  };
  if (argc > 1) g_cycles = strtol(argv[1], NULL, 10);
  if (argc > 2) g_seed = strtoull(argv[2], NULL, 10);
  return cmocka_run_group_tests(tests, NULL, NULL);
}
