/* SPDX-License-Identifier: MIT */
/* The configuration table (capi/config/pks_config_table.h) against pks_init, row by row: every
 * value just outside a row's range, NaN and infinity get the row's documented status and a NULL
 * controller; its two ends get through the row's own check. The table itself: keys and fields
 * unique, ranges ordered, every preset inside them. And pks_config_fit_profile. C99, the C ABI
 * and the table only. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "capi_test_util.h"
#include "pks_cmocka.h"
#include "pks_config_table.h"
#include "predikcs.h"

static pks_block_t g_mem;

static const pks_config_field_t kRows[] = PKS_CONFIG_FIELDS_INIT;
#define ROW_COUNT ((int)(sizeof(kRows) / sizeof(kRows[0])))

static int rules_hold(const pks_config_t* c) {
#define RULE(ok, doc) \
  if (!(ok)) return 0;
  PKS_CONFIG_RULES(RULE)
#undef RULE
  return 1;
}

static void set_real(pks_config_t* c, const pks_config_field_t* r, double v) {
  memcpy((unsigned char*)c + r->offset, &v, sizeof(v));
}
static void set_int(pks_config_t* c, const pks_config_field_t* r, int32_t v) {
  memcpy((unsigned char*)c + r->offset, &v, sizeof(v));
}
static double get_real(const pks_config_t* c, const pks_config_field_t* r) {
  double v;
  memcpy(&v, (const unsigned char*)c + r->offset, sizeof(v));
  return v;
}
static int32_t get_int(const pks_config_t* c, const pks_config_field_t* r) {
  int32_t v;
  memcpy(&v, (const unsigned char*)c + r->offset, sizeof(v));
  return v;
}

/* pks_init of cfg; on error the controller is NULL and no controller is left in the memory. */
static pks_status_t init(const pks_config_t* cfg) {
  pks_controller_t* c = (pks_controller_t*)&g_mem; /* must be reset to NULL on error */
  const pks_status_t st = pks_init(g_mem.mem, g_mem.size, cfg, &c);
  if (st != PKS_OK) {
    pks_diagnostics_t d;
    assert_true(st < 0);
    assert_null(c);
    assert_int_equal(pks_get_diagnostics((const pks_controller_t*)g_mem.mem, &d),
                     PKS_ERR_NOT_INITIALISED);
  } else {
    assert_non_null(c);
  }
  return st;
}

static void test_table_is_well_formed(void** s) {
  int i, j;
  (void)s;
  assert_true(ROW_COUNT > 40);
  for (i = 0; i < ROW_COUNT; ++i) {
    const pks_config_field_t* r = &kRows[i];
    assert_true(r->key[0] != '\0' && r->doc[0] != '\0' && r->field[0] != '\0');
    assert_true(r->min <= r->max);
    assert_true(r->offset + (r->kind == PKS_CFG_REAL ? sizeof(double) : sizeof(int32_t)) <=
                sizeof(pks_config_t));
    if (r->kind == PKS_CFG_FLAG) assert_true(r->min == 0.0 && r->max == 1.0);
    if (r->kind != PKS_CFG_REAL) assert_true(r->min == floor(r->min) && r->max == floor(r->max));
    if (r->cap != PKS_CAP_NONE) assert_int_equal(r->kind, PKS_CFG_INT);
    for (j = 0; j < i; ++j) {
      if (strcmp(r->key, kRows[j].key) == 0) fail_msg("key '%s' twice", r->key);
      if (r->offset == kRows[j].offset) fail_msg("field '%s' twice", r->field);
    }
  }
}

/* Every preset is inside every row and rule (and pks_init takes it). */
static void test_presets_inside(void** s) {
  int p, i;
  (void)s;
  for (p = 0; p < PKS_PRESET_COUNT; ++p) {
    pks_config_t cfg;
    assert_int_equal(pks_config_default(&cfg, p, "fetch_gripper"), PKS_OK);
    for (i = 0; i < ROW_COUNT; ++i) {
      const pks_config_field_t* r = &kRows[i];
      const double v = r->kind == PKS_CFG_REAL ? get_real(&cfg, r) : (double)get_int(&cfg, r);
      if (!(v >= r->min && v <= r->max)) fail_msg("preset %d: %s = %g outside", p, r->key, v);
    }
    assert_true(rules_hold(&cfg));
    assert_int_equal(init(&cfg), PKS_OK);
  }
}

/* The status a value of row r gets when every other field is a preset's. */
static void expect(pks_preset_t preset, const pks_config_field_t* r, double v, pks_status_t want) {
  pks_config_t cfg;
  pks_status_t st;
  assert_int_equal(pks_config_default(&cfg, preset, "fetch_gripper"), PKS_OK);
  if (r->kind == PKS_CFG_REAL)
    set_real(&cfg, r, v);
  else
    set_int(&cfg, r, (int32_t)v);
  st = init(&cfg);
  if (st != want) fail_msg("%s = %g: status %d (%s), want %d", r->key, v, st, pks_status_str(st), want);
}

static void test_outside_each_row(void** s) {
  int i, p;
  (void)s;
  for (p = 0; p < PKS_PRESET_COUNT; ++p)
    for (i = 0; i < ROW_COUNT; ++i) {
      const pks_config_field_t* r = &kRows[i];
      if (r->kind == PKS_CFG_REAL) {
        const double below = r->min - (fabs(r->min) > 0.0 ? fabs(r->min) * 1e-3 : 1e-9);
        const double above = r->max + (fabs(r->max) > 0.0 ? fabs(r->max) * 1e-3 : 1e-9);
        expect(p, r, NAN, PKS_ERR_NOT_FINITE);
        expect(p, r, INFINITY, PKS_ERR_NOT_FINITE);
        expect(p, r, -INFINITY, PKS_ERR_NOT_FINITE);
        expect(p, r, below, PKS_ERR_CONFIG_INVALID);
        expect(p, r, above, PKS_ERR_CONFIG_INVALID);
        expect(p, r, -1e300, PKS_ERR_CONFIG_INVALID);
      } else {
        const pks_status_t want = r->kind == PKS_CFG_INT ? PKS_ERR_CONFIG_INVALID : PKS_ERR_BAD_ENUM;
        expect(p, r, r->min - 1, want);
        expect(p, r, r->max + 1, want);
        expect(p, r, -2147483647.0 - 1.0, want);
        expect(p, r, 2147483647.0, want);
      }
    }
}

/* At either end of its range a row passes its own check: what refuses the config then is a
 * rule (PKS_ERR_CONFIG_INVALID), the profile's capacity or a variant this CPU lacks. */
static void test_ends_of_each_row(void** s) {
  int i, p, e;
  (void)s;
  for (p = 0; p < PKS_PRESET_COUNT; ++p)
    for (i = 0; i < ROW_COUNT; ++i)
      for (e = 0; e < 2; ++e) {
        const pks_config_field_t* r = &kRows[i];
        const double v = e ? r->max : r->min;
        pks_config_t cfg;
        pks_status_t st;
        assert_int_equal(pks_config_default(&cfg, p, "fetch_gripper"), PKS_OK);
        if (r->kind == PKS_CFG_REAL)
          set_real(&cfg, r, v);
        else
          set_int(&cfg, r, (int32_t)v);
        st = init(&cfg);
        if (!rules_hold(&cfg)) {
          if (st != PKS_ERR_CONFIG_INVALID) fail_msg("%s = %g breaks a rule: %d", r->key, v, st);
        } else if (st != PKS_OK && st != PKS_ERR_CONFIG_EXCEEDS_PROFILE && st != PKS_ERR_CPU_VARIANT) {
          fail_msg("preset %d, %s = %g (an end of its range): status %d (%s)", p, r->key, v, st,
                   pks_status_str(st));
        }
      }
}

static void test_rules(void** s) {
  pks_config_t cfg;
  (void)s;
  assert_int_equal(pks_config_default(&cfg, PKS_PRESET_PREDIKCS_LONG, "fetch_gripper"), PKS_OK);
  cfg.plant_substep_s = cfg.predikcs.dt_s * 1.01; /* inside its row, above a rollout step */
  assert_false(rules_hold(&cfg));
  assert_int_equal(init(&cfg), PKS_ERR_CONFIG_INVALID);
  assert_int_equal(pks_config_default(&cfg, PKS_PRESET_PREDIKCS_LONG, "fetch_gripper"), PKS_OK);
  cfg.servo_cond_slowdown = 17.0; /* without a halt */
  assert_int_equal(init(&cfg), PKS_ERR_CONFIG_INVALID);
  cfg.servo_cond_halt = 17.0; /* slowdown not below halt */
  assert_int_equal(init(&cfg), PKS_ERR_CONFIG_INVALID);
  cfg.servo_cond_halt = 30.0;
  assert_int_equal(init(&cfg), PKS_OK);
  cfg.servo_cond_slowdown = 0.5; /* below 1 */
  assert_int_equal(init(&cfg), PKS_ERR_CONFIG_INVALID);
  assert_int_equal(pks_config_default(&cfg, PKS_PRESET_PREDIKCS_LONG, "fetch_gripper"), PKS_OK);
  cfg.plant_substep_s = 1e-5;
  cfg.predikcs.dt_s = 20.0; /* 2e6 substeps per rollout step */
  assert_int_equal(init(&cfg), PKS_ERR_CONFIG_INVALID);
}

static int32_t capacity(const pks_profile_info_t* p, int cap) {
  switch (cap) {
    case PKS_CAP_ROLLOUTS: return p->max_rollouts;
    case PKS_CAP_TREE_DEPTH: return p->max_tree_depth;
    case PKS_CAP_BRANCH_Q: return p->max_branch_q;
    case PKS_CAP_BRANCH_U: return p->max_branch_u;
    default: return 0;
  }
}

static void test_fit_profile(void** s) {
  int p, prof, i;
  pks_config_t cfg, before;
  (void)s;
  /* Errors leave the config unchanged. */
  assert_int_equal(pks_config_fit_profile(NULL, PKS_PROFILE_MCU), PKS_ERR_NULL);
  assert_int_equal(pks_config_default(&cfg, PKS_PRESET_PREDIKCT, "fetch_gripper"), PKS_OK);
  before = cfg;
  assert_int_equal(pks_config_fit_profile(&cfg, (pks_profile_t)2), PKS_ERR_BAD_ENUM);
  assert_int_equal(pks_config_fit_profile(&cfg, (pks_profile_t)-1), PKS_ERR_BAD_ENUM);
  assert_memory_equal(&cfg, &before, sizeof(cfg));
  cfg.version ^= 1u << 8;
  before = cfg;
  assert_int_equal(pks_config_fit_profile(&cfg, PKS_PROFILE_MCU), PKS_ERR_CONFIG_VERSION);
  assert_memory_equal(&cfg, &before, sizeof(cfg));
  memset(&cfg, 0, sizeof(cfg));
  assert_int_equal(pks_config_fit_profile(&cfg, PKS_PROFILE_MCU), PKS_ERR_CONFIG_VERSION);

  /* The PrediKCT preset's depth 4 is refused by the mcu profile, fitted it is its 3. */
  assert_int_equal(pks_config_default(&cfg, PKS_PRESET_PREDIKCT, "fetch_gripper"), PKS_OK);
  cfg.profile = PKS_PROFILE_MCU;
  assert_int_equal(init(&cfg), PKS_ERR_CONFIG_EXCEEDS_PROFILE);
  assert_int_equal(pks_config_fit_profile(&cfg, PKS_PROFILE_MCU), PKS_OK);
  assert_int_equal(cfg.predikct.depth, 3);
  assert_int_equal(init(&cfg), PKS_OK);

  /* Every preset fits either profile; only the capped counts change, and only downwards. */
  for (prof = 0; prof < 2; ++prof) {
    pks_profile_info_t info;
    assert_int_equal(pks_profile_info(prof, &info), PKS_OK);
    for (p = 0; p < PKS_PRESET_COUNT; ++p) {
      assert_int_equal(pks_config_default(&cfg, p, "fetch_gripper"), PKS_OK);
      before = cfg;
      assert_int_equal(pks_config_fit_profile(&cfg, prof), PKS_OK);
      assert_int_equal(cfg.profile, prof);
      for (i = 0; i < ROW_COUNT; ++i) {
        const pks_config_field_t* r = &kRows[i];
        if (r->cap == PKS_CAP_NONE) continue;
        {
          const int32_t was = get_int(&before, r), now = get_int(&cfg, r);
          const int32_t cap = capacity(&info, r->cap);
          assert_int_equal(now, was < cap ? was : cap);
          set_int(&before, r, now);
        }
      }
      before.profile = prof;
      assert_memory_equal(&cfg, &before, sizeof(cfg)); /* nothing else changed */
      assert_int_equal(init(&cfg), PKS_OK);
      /* Every algorithm of the fitted config fits too. */
      for (i = 0; i <= PKS_ALGORITHM_PREDIKCS; ++i) {
        cfg.algorithm = i;
        assert_int_equal(init(&cfg), PKS_OK);
      }
    }
  }
  /* Above the desktop's capacity too: lowered to it. */
  assert_int_equal(pks_config_default(&cfg, PKS_PRESET_PREDIKCS_LONG, "fetch_gripper"), PKS_OK);
  cfg.predikcs.rollouts_per_arm = 1000;
  assert_int_equal(init(&cfg), PKS_ERR_CONFIG_EXCEEDS_PROFILE);
  assert_int_equal(pks_config_fit_profile(&cfg, PKS_PROFILE_DESKTOP), PKS_OK);
  assert_int_equal(init(&cfg), PKS_OK);
  /* A count below its row's range is not the fit's to repair. */
  cfg.predikcs.rollouts_per_arm = 0;
  assert_int_equal(pks_config_fit_profile(&cfg, PKS_PROFILE_DESKTOP), PKS_OK);
  assert_int_equal(cfg.predikcs.rollouts_per_arm, 0);
  assert_int_equal(init(&cfg), PKS_ERR_CONFIG_INVALID);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_table_is_well_formed), cmocka_unit_test(test_presets_inside),
      cmocka_unit_test(test_outside_each_row),     cmocka_unit_test(test_ends_of_each_row),
      cmocka_unit_test(test_rules),                cmocka_unit_test(test_fit_profile),
  };
  int rc;
  if (pks_block_alloc(&g_mem, PKS_CONTROLLER_SIZE_DESKTOP) != 0) {
    fprintf(stderr, "out of memory\n");
    return 1;
  }
  rc = cmocka_run_group_tests(tests, NULL, NULL);
  pks_block_free(&g_mem);
  return rc;
}
