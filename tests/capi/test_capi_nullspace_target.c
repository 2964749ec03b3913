/* SPDX-License-Identifier: MIT */
/* Black-box tests of a caller's nullspace target (pks_set_nullspace_target,
 * pks_clear_nullspace_target; predikcs.h since 0.5.0): every bad input has its own status,
 * changes nothing but the error counters and leaves pks_step's outputs as they would have been;
 * an imposed target is reported and followed through the nullspace by every algorithm; clearing
 * it gives back the algorithm's own behaviour, bit for bit. C99, predikcs.h only. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"
#include "pks_cmocka.h"
#include "predikcs.h"

static pks_block_t g_a, g_b;

static pks_controller_t* make_on(pks_block_t* b, pks_preset_t preset, pks_config_t* cfg_out) {
  pks_config_t cfg;
  pks_controller_t* c = NULL;
  assert_int_equal(pks_config_default(&cfg, preset, "fetch_gripper"), PKS_OK);
  assert_int_equal(pks_init(b->mem, b->size, &cfg, &c), PKS_OK);
  assert_non_null(c);
  if (cfg_out) *cfg_out = cfg;
  return c;
}

static pks_diagnostics_t diag(const pks_controller_t* c) {
  pks_diagnostics_t d;
  assert_int_equal(pks_get_diagnostics(c, &d), PKS_OK);
  return d;
}

static pks_output_t step_ok(pks_controller_t* c, const pks_input_t* in, int64_t units) {
  pks_output_t out;
  pks_budget_t b;
  b.max_units = units;
  b.budget_ns = 0;
  memset(&out, 0x5a, sizeof(out));
  assert_int_equal(pks_step(c, in, &b, &out), PKS_OK);
  assert_int_equal(out.status, PKS_OK);
  return out;
}

static int same_target(const pks_output_t* out, const double* t) {
  return memcmp(out->q_target_rad, t, PKS_MAX_DOF * sizeof(double)) == 0;
}

/* A rejected pks_set_nullspace_target: the status, the error counted, nothing else. */
static void expect_set_error(pks_controller_t* c, const double* q, int32_t n, pks_status_t want) {
  const pks_diagnostics_t before = diag(c);
  pks_diagnostics_t after;
  assert_int_equal(pks_set_nullspace_target(c, q, n), want);
  after = diag(c);
  assert_int_equal(after.rejected_calls, before.rejected_calls + 1);
  assert_int_equal(after.last_error, want);
  assert_int_equal(after.nan_inputs, before.nan_inputs + (want == PKS_ERR_NOT_FINITE ? 1 : 0));
  assert_int_equal(after.steps, before.steps);
}

/* det of the n x n column-major matrix a (destroyed), Gaussian elimination, partial pivoting. */
static double det(double* a, int n) {
  double d = 1.0;
  int i, r, k;
  for (i = 0; i < n; ++i) {
    int p = i;
    for (r = i + 1; r < n; ++r)
      if (fabs(a[n * i + r]) > fabs(a[n * i + p])) p = r;
    if (a[n * i + p] == 0.0) return 0.0;
    if (p != i) {
      for (k = 0; k < n; ++k) {
        const double t = a[n * k + i];
        a[n * k + i] = a[n * k + p];
        a[n * k + p] = t;
      }
      d = -d;
    }
    d *= a[n * i + i];
    for (r = i + 1; r < n; ++r) {
      const double f = a[n * i + r] / a[n * i + i];
      for (k = i; k < n; ++k) a[n * k + r] -= f * a[n * k + i];
    }
  }
  return d;
}

/* The unit vector spanning the nullspace of the 6 x 7 Jacobian at q (generalised cross product:
 * component i is (-1)^i times the minor without column i). */
static void nullspace_direction(pks_controller_t* c, const double* q, double* nvec) {
  double J[6 * PKS_MAX_DOF], m[36], norm = 0.0;
  int i, j, k;
  assert_int_equal(pks_jacobian(c, q, J), PKS_OK);
  for (i = 0; i < PKS_MAX_DOF; ++i) {
    for (j = 0, k = 0; j < PKS_MAX_DOF; ++j)
      if (j != i) memcpy(&m[6 * k++], &J[6 * j], 6 * sizeof(double));
    nvec[i] = (i % 2 ? -1.0 : 1.0) * det(m, 6);
    norm += nvec[i] * nvec[i];
  }
  norm = sqrt(norm);
  assert_true(norm > 1e-6);
  for (i = 0; i < PKS_MAX_DOF; ++i) nvec[i] /= norm;
}

static double dist(const double* a, const double* b) {
  double s = 0.0;
  int j;
  for (j = 0; j < PKS_MAX_DOF; ++j) s += (a[j] - b[j]) * (a[j] - b[j]);
  return sqrt(s);
}

/* ------------------------------------------------------------------------------------------- */

static void test_bad_inputs(void** s) {
  pks_config_t cfg;
  pks_controller_t *c, *d;
  pks_robot_info_t info;
  double q[PKS_MAX_DOF];
  int j, bounded = -1, continuous = -1;
  (void)s;
  /* No controller, or memory that is not one. */
  assert_int_equal(pks_set_nullspace_target(NULL, kPksHomeQ, PKS_MAX_DOF), PKS_ERR_NULL);
  assert_int_equal(pks_clear_nullspace_target(NULL), PKS_ERR_NULL);
  memset(g_b.mem, 0, g_b.size);
  assert_int_equal(pks_set_nullspace_target((pks_controller_t*)g_b.mem, kPksHomeQ, PKS_MAX_DOF),
                   PKS_ERR_NOT_INITIALISED);
  assert_int_equal(pks_clear_nullspace_target((pks_controller_t*)g_b.mem),
                   PKS_ERR_NOT_INITIALISED);

  c = make_on(&g_a, PKS_PRESET_PREDIKCS_LONG, &cfg);
  assert_int_equal(pks_get_robot_info(c, &info), PKS_OK);
  for (j = 0; j < info.dof; ++j) {
    if (info.joint_type[j] == PKS_JOINT_CONTINUOUS && continuous < 0) continuous = j;
    if (info.joint_type[j] != PKS_JOINT_CONTINUOUS && bounded < 0) bounded = j;
  }
  assert_true(bounded >= 0 && continuous >= 0);

  expect_set_error(c, NULL, PKS_MAX_DOF, PKS_ERR_NULL);
  expect_set_error(c, NULL, 0, PKS_ERR_NULL); /* NULL comes before size */
  expect_set_error(c, kPksHomeQ, PKS_MAX_DOF - 1, PKS_ERR_SIZE);
  expect_set_error(c, kPksHomeQ, PKS_MAX_DOF + 1, PKS_ERR_SIZE);
  expect_set_error(c, kPksHomeQ, 0, PKS_ERR_SIZE);
  expect_set_error(c, kPksHomeQ, -1, PKS_ERR_SIZE);
  for (j = 0; j < PKS_MAX_DOF; ++j) {
    memcpy(q, kPksHomeQ, sizeof(q));
    q[j] = NAN;
    expect_set_error(c, q, PKS_MAX_DOF, PKS_ERR_NOT_FINITE);
    q[j] = j % 2 ? INFINITY : -INFINITY;
    expect_set_error(c, q, PKS_MAX_DOF, PKS_ERR_NOT_FINITE);
  }
  /* NaN is reported before a joint out of range, wherever each is. */
  memcpy(q, kPksHomeQ, sizeof(q));
  q[bounded] = info.limits[bounded].upper + 1.0;
  q[PKS_MAX_DOF - 1] = NAN;
  expect_set_error(c, q, PKS_MAX_DOF, PKS_ERR_NOT_FINITE);
  /* A bounded joint just past either limit in use; a continuous one past the query range. */
  for (j = 0; j < info.dof; ++j) {
    memcpy(q, kPksHomeQ, sizeof(q));
    if (info.joint_type[j] == PKS_JOINT_CONTINUOUS) {
      q[j] = nextafter(PKS_CONTINUOUS_Q_MAX_RAD, INFINITY);
      expect_set_error(c, q, PKS_MAX_DOF, PKS_ERR_JOINT_OUT_OF_RANGE);
      q[j] = -nextafter(PKS_CONTINUOUS_Q_MAX_RAD, INFINITY);
      expect_set_error(c, q, PKS_MAX_DOF, PKS_ERR_JOINT_OUT_OF_RANGE);
    } else {
      q[j] = nextafter(info.limits[j].upper, INFINITY);
      expect_set_error(c, q, PKS_MAX_DOF, PKS_ERR_JOINT_OUT_OF_RANGE);
      q[j] = nextafter(info.limits[j].lower, -INFINITY);
      expect_set_error(c, q, PKS_MAX_DOF, PKS_ERR_JOINT_OUT_OF_RANGE);
    }
  }

  /* After all of that, c steps exactly as a controller that was never asked: d. */
  d = make_on(&g_b, PKS_PRESET_PREDIKCS_LONG, NULL);
  {
    double qa[PKS_MAX_DOF];
    int i;
    memcpy(qa, kPksHomeQ, sizeof(qa));
    for (i = 0; i < 30; ++i) {
      const pks_input_t in = pks_input_at(qa, 0.05, 0.1 * (i + 1));
      const pks_output_t oc = step_ok(c, &in, 50);
      const pks_output_t od = step_ok(d, &in, 50);
      assert_memory_equal(&oc, &od, sizeof(oc));
      for (j = 0; j < PKS_MAX_DOF; ++j) qa[j] += oc.qdot_rad_s[j] * cfg.period_s;
    }
  }

  /* The edges are accepted: a bounded joint at its limits, a continuous one at the range. */
  c = make_on(&g_a, PKS_PRESET_MIN_NORM, &cfg);
  memcpy(q, kPksHomeQ, sizeof(q));
  q[bounded] = info.limits[bounded].upper;
  q[continuous] = PKS_CONTINUOUS_Q_MAX_RAD;
  assert_int_equal(pks_set_nullspace_target(c, q, PKS_MAX_DOF), PKS_OK);
  q[bounded] = info.limits[bounded].lower;
  q[continuous] = -PKS_CONTINUOUS_Q_MAX_RAD;
  assert_int_equal(pks_set_nullspace_target(c, q, PKS_MAX_DOF), PKS_OK);
  assert_int_equal(diag(c).rejected_calls, 0);

  /* A rejected call keeps the target imposed before. */
  {
    double t[PKS_MAX_DOF], bad[PKS_MAX_DOF];
    const pks_input_t in = pks_input_at(kPksHomeQ, 0.05, 0.1);
    pks_input_t nan_in = pks_input_at(kPksHomeQ, 0.05, 0.2);
    pks_output_t out;
    pks_budget_t b = {0, 0};
    memcpy(t, kPksHomeQ, sizeof(t));
    t[0] += 0.2;
    t[2] -= 0.3;
    assert_int_equal(pks_set_nullspace_target(c, t, PKS_MAX_DOF), PKS_OK);
    memcpy(bad, t, sizeof(bad));
    bad[1] = NAN;
    expect_set_error(c, bad, PKS_MAX_DOF, PKS_ERR_NOT_FINITE);
    bad[1] = info.limits[1].upper + 0.5;
    expect_set_error(c, bad, PKS_MAX_DOF, PKS_ERR_JOINT_OUT_OF_RANGE);
    expect_set_error(c, t, 3, PKS_ERR_SIZE);
    out = step_ok(c, &in, 0);
    assert_true(same_target(&out, t));
    /* A bad step with a target imposed is still a zero output with its status. */
    nan_in.q_rad[4] = NAN;
    memset(&out, 0x5a, sizeof(out));
    assert_int_equal(pks_step(c, &nan_in, &b, &out), PKS_ERR_NOT_FINITE);
    assert_int_equal(out.status, PKS_ERR_NOT_FINITE);
    assert_int_equal(out.flags, 0);
    for (j = 0; j < PKS_MAX_DOF; ++j) {
      assert_true(out.qdot_rad_s[j] == 0.0);
      assert_true(out.q_target_rad[j] == 0.0);
    }
  }

  /* The limits in use are the narrowed ones: a target inside the URDF's range but outside the
   * configured one is refused. */
  assert_int_equal(pks_config_default(&cfg, PKS_PRESET_MIN_NORM, "fetch_gripper"), PKS_OK);
  cfg.limits[bounded].upper = info.urdf_limits[bounded].lower +
                              0.75 * (info.urdf_limits[bounded].upper - info.urdf_limits[bounded].lower);
  assert_true(kPksHomeQ[bounded] < cfg.limits[bounded].upper);
  assert_int_equal(pks_init(g_b.mem, g_b.size, &cfg, &d), PKS_OK);
  memcpy(q, kPksHomeQ, sizeof(q));
  q[bounded] = 0.5 * (cfg.limits[bounded].upper + info.urdf_limits[bounded].upper);
  expect_set_error(d, q, PKS_MAX_DOF, PKS_ERR_JOINT_OUT_OF_RANGE);
  q[bounded] = cfg.limits[bounded].upper;
  assert_int_equal(pks_set_nullspace_target(d, q, PKS_MAX_DOF), PKS_OK);
}

/* The clock callback calls back into the controller it serves. */
typedef struct reenter_t {
  pks_controller_t* c;
  int64_t t;
  int calls;
  pks_status_t set, clear;
} reenter_t;
static reenter_t g_re;

static int64_t reentering_clock(void* ctx) {
  reenter_t* r = (reenter_t*)ctx;
  if (r->calls++ == 2) {
    double q[PKS_MAX_DOF];
    memcpy(q, kPksHomeQ, sizeof(q));
    q[0] += 0.25;
    r->set = pks_set_nullspace_target(r->c, q, PKS_MAX_DOF);
    r->clear = pks_clear_nullspace_target(r->c);
  }
  r->t += 1000;
  return r->t;
}

static void test_reentrant(void** s) {
  pks_config_t cfg;
  pks_controller_t* c;
  pks_input_t in = pks_input_at(kPksHomeQ, 0.05, 0.1);
  pks_output_t out;
  pks_budget_t b = {20, 1000000000};
  double t[PKS_MAX_DOF];
  (void)s;
  assert_int_equal(pks_config_default(&cfg, PKS_PRESET_PREDIKCS_LONG, "fetch_gripper"), PKS_OK);
  memset(&g_re, 0, sizeof(g_re));
  cfg.port.now_ns = reentering_clock;
  cfg.port.ctx = &g_re;
  assert_int_equal(pks_init(g_a.mem, g_a.size, &cfg, &c), PKS_OK);
  g_re.c = c;
  memcpy(t, kPksHomeQ, sizeof(t));
  t[2] += 0.4;
  assert_int_equal(pks_set_nullspace_target(c, t, PKS_MAX_DOF), PKS_OK);
  assert_int_equal(pks_step(c, &in, &b, &out), PKS_OK);
  assert_true(g_re.calls > 2);
  assert_int_equal(g_re.set, PKS_ERR_REENTRANT);
  assert_int_equal(g_re.clear, PKS_ERR_REENTRANT);
  assert_int_equal(diag(c).rejected_calls, 2);
  assert_int_equal(diag(c).last_error, PKS_ERR_REENTRANT);
  /* Neither the inner set nor the inner clear took effect. */
  assert_true(same_target(&out, t));
  in = pks_input_at(kPksHomeQ, 0.05, 0.2);
  assert_int_equal(pks_step(c, &in, NULL, &out), PKS_OK);
  assert_true(same_target(&out, t));
}

/* From the test posture, a target 0.3 rad away along the nullspace and a twist too small to
 * move the hand: the arm's self-motion goes to the target, the hand stays, the output reports
 * the target every cycle; min-norm without a target does not move. */
static void test_target_followed(void** s) {
  static const pks_preset_t presets[] = {
      PKS_PRESET_MIN_NORM,           PKS_PRESET_DAMPED,       PKS_PRESET_GRADIENT_PROJECTION,
      PKS_PRESET_PREDIKCT,           PKS_PRESET_PREDIKCS_LONG, PKS_PRESET_PREDIKCS,
      PKS_PRESET_MIN_NORM_SNS,       PKS_PRESET_SERVO_LIKE};
  const int np = (int)(sizeof(presets) / sizeof(presets[0]));
  int k;
  (void)s;
  for (k = -1; k < np; ++k) {
    /* k = -1: min-norm without a target, the reference */
    const pks_preset_t preset = k < 0 ? PKS_PRESET_MIN_NORM : presets[k];
    pks_config_t cfg;
    pks_controller_t* c = make_on(&g_a, preset, &cfg);
    double nvec[PKS_MAX_DOF], t[PKS_MAX_DOF], q[PKS_MAX_DOF], rot[9];
    pks_pose_t p0, p1;
    double d0, d1, hand;
    int i, j;
    memcpy(q, kPksHomeQ, sizeof(q));
    nullspace_direction(c, q, nvec);
    for (j = 0; j < PKS_MAX_DOF; ++j) t[j] = q[j] + 0.3 * nvec[j];
    assert_int_equal(pks_fk(c, q, &p0, rot), PKS_OK);
    if (k >= 0) assert_int_equal(pks_set_nullspace_target(c, t, PKS_MAX_DOF), PKS_OK);
    d0 = dist(t, q);
    for (i = 0; i < 200; ++i) {
      const pks_input_t in = pks_input_at(q, 1e-6, 0.1 * (i + 1));
      const pks_output_t out = step_ok(c, &in, 20);
      if (k >= 0) {
        assert_true(same_target(&out, t));
        assert_int_equal(out.flags & PKS_FLAG_NO_TARGET, 0u);
      }
      if (i == 0 && k >= 0) { /* toward the target from the first cycle on */
        double dot = 0.0;
        for (j = 0; j < PKS_MAX_DOF; ++j) dot += out.qdot_rad_s[j] * (t[j] - q[j]);
        assert_true(dot > 0.0);
      }
      for (j = 0; j < PKS_MAX_DOF; ++j) q[j] += out.qdot_rad_s[j] * cfg.period_s;
    }
    assert_int_equal(pks_fk(c, q, &p1, rot), PKS_OK);
    d1 = dist(t, q);
    hand = sqrt((p1.pos_m[0] - p0.pos_m[0]) * (p1.pos_m[0] - p0.pos_m[0]) +
                (p1.pos_m[1] - p0.pos_m[1]) * (p1.pos_m[1] - p0.pos_m[1]) +
                (p1.pos_m[2] - p0.pos_m[2]) * (p1.pos_m[2] - p0.pos_m[2]));
    printf("preset %d%s: distance to the target %.4f -> %.4f rad, hand moved %.5f m\n",
           (int)preset, k < 0 ? " (no target)" : "", d0, d1, hand);
    if (k < 0) {
      assert_true(d1 > 0.95 * d0);
    } else {
      assert_true(d1 < 0.1 * d0);
    }
    assert_true(hand < 0.002);
  }
}

/* Clearing gives the algorithm back: after a zero-twist cycle (which brings every command
 * state to rest) the controller that had a target steps bit for bit like one that never had. */
static void test_clear_restores(void** s) {
  /* (Not PrediKCT: its tree draws on the controller's random stream, which a cycle with a
   * target imposed does not, so its later trees differ from the reference's.) */
  static const pks_preset_t presets[] = {PKS_PRESET_MIN_NORM, PKS_PRESET_GRADIENT_PROJECTION,
                                         PKS_PRESET_MIN_NORM_SNS, PKS_PRESET_PREDIKCS_LONG,
                                         PKS_PRESET_PREDIKCS};
  const int np = (int)(sizeof(presets) / sizeof(presets[0]));
  int k;
  (void)s;
  for (k = 0; k < np; ++k) {
    pks_config_t cfg;
    pks_controller_t* a = make_on(&g_a, presets[k], &cfg);
    pks_controller_t* b = make_on(&g_b, presets[k], NULL);
    double q[PKS_MAX_DOF], v[PKS_MAX_DOF], t[PKS_MAX_DOF];
    int i, j, differed = 0;
    memcpy(q, kPksHomeQ, sizeof(q));
    memset(v, 0, sizeof(v));
    memcpy(t, kPksHomeQ, sizeof(t));
    t[0] += 0.3;
    t[2] -= 0.4;
    t[4] += 0.3;
    assert_int_equal(pks_clear_nullspace_target(a), PKS_OK); /* none imposed: a no-op */
    for (i = 0; i < 70; ++i) {
      pks_input_t in = pks_input_at(q, 0.04, 0.1 * (i + 1));
      pks_output_t oa, ob;
      in.twist_ang_rad_s[2] = 0.1;
      in.has_qdot = 1; /* the arm's velocity is the reference's, not each one's last output */
      memcpy(in.qdot_rad_s, v, sizeof(v));
      if (i == 40) memset(in.twist_lin_m_s, 0, sizeof(in.twist_lin_m_s));
      if (i == 40) memset(in.twist_ang_rad_s, 0, sizeof(in.twist_ang_rad_s));
      if (i == 10) assert_int_equal(pks_set_nullspace_target(a, t, PKS_MAX_DOF), PKS_OK);
      if (i == 20) { /* pks_reset keeps the target */
        assert_int_equal(pks_reset(a), PKS_OK);
        assert_int_equal(pks_reset(b), PKS_OK);
      }
      if (i == 39) assert_int_equal(pks_clear_nullspace_target(a), PKS_OK);
      oa = step_ok(a, &in, 40);
      ob = step_ok(b, &in, 40);
      if (i < 10 || i >= 40) {
        assert_memory_equal(&oa, &ob, sizeof(oa));
      } else if (i < 39) {
        assert_true(same_target(&oa, t)); /* pks_reset kept it */
        differed |= memcmp(oa.qdot_rad_s, ob.qdot_rad_s, sizeof(oa.qdot_rad_s)) != 0;
      } else { /* the cycle right after the clear: the algorithm's own target again */
        assert_false(same_target(&oa, t));
        assert_memory_equal(oa.q_target_rad, ob.q_target_rad, sizeof(oa.q_target_rad));
      }
      memcpy(v, ob.qdot_rad_s, sizeof(v));
      for (j = 0; j < PKS_MAX_DOF; ++j) q[j] += ob.qdot_rad_s[j] * cfg.period_s;
    }
    assert_true(differed);
  }
}

/* PrediKCS's own law is the imposed one: a controller that is handed, each cycle, the target a
 * twin PrediKCS follows (its q_target_rad, or none while the twin has none) steps bit for bit
 * like the twin, through the executor, law_damping, the pull's cap and the change limit
 * (PKS_PRESET_PREDIKCS) as through the paper's law (PKS_PRESET_PREDIKCS_LONG). */
static void test_same_law_as_predikcs(void** s) {
  static const pks_preset_t presets[] = {PKS_PRESET_PREDIKCS_LONG, PKS_PRESET_PREDIKCS,
                                         PKS_PRESET_PREDIKCS_ON_ROBOT};
  int k;
  (void)s;
  for (k = 0; k < (int)(sizeof(presets) / sizeof(presets[0])); ++k) {
    pks_config_t cfg;
    pks_controller_t* twin = make_on(&g_a, presets[k], &cfg);
    pks_controller_t* c = make_on(&g_b, presets[k], NULL);
    double q[PKS_MAX_DOF], t[PKS_MAX_DOF];
    int i, j, imposed = 0, has = 0;
    memcpy(q, kPksHomeQ, sizeof(q));
    for (i = 0; i < 120; ++i) {
      pks_input_t in = pks_input_at(q, i % 40 < 20 ? 0.05 : -0.04, 0.1 * (i + 1));
      pks_output_t ot, oc;
      in.twist_ang_rad_s[(i / 30) % 3] = 0.15;
      ot = step_ok(twin, &in, 60);
      has = (ot.flags & PKS_FLAG_NO_TARGET) == 0;
      if (has) {
        memcpy(t, ot.q_target_rad, sizeof(t));
        assert_int_equal(pks_set_nullspace_target(c, t, PKS_MAX_DOF), PKS_OK);
        ++imposed;
      } else {
        assert_int_equal(pks_clear_nullspace_target(c), PKS_OK);
      }
      oc = step_ok(c, &in, 60);
      assert_memory_equal(&ot, &oc, sizeof(ot));
      for (j = 0; j < PKS_MAX_DOF; ++j) q[j] += ot.qdot_rad_s[j] * cfg.period_s;
    }
    assert_true(imposed > 60);
  }
}

/* pks_init forgets an imposed target (the same memory, a new controller). */
static void test_init_forgets(void** s) {
  pks_controller_t* c = make_on(&g_a, PKS_PRESET_MIN_NORM, NULL);
  const pks_input_t in = pks_input_at(kPksHomeQ, 0.05, 0.1);
  pks_output_t out;
  double t[PKS_MAX_DOF];
  (void)s;
  memcpy(t, kPksHomeQ, sizeof(t));
  t[0] += 0.3;
  assert_int_equal(pks_set_nullspace_target(c, t, PKS_MAX_DOF), PKS_OK);
  out = step_ok(c, &in, 0);
  assert_true(same_target(&out, t));
  c = make_on(&g_a, PKS_PRESET_MIN_NORM, NULL);
  out = step_ok(c, &in, 0);
  assert_true(same_target(&out, kPksHomeQ)); /* min-norm reports q */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bad_inputs),      cmocka_unit_test(test_reentrant),
      cmocka_unit_test(test_target_followed), cmocka_unit_test(test_clear_restores),
      cmocka_unit_test(test_same_law_as_predikcs), cmocka_unit_test(test_init_forgets),
  };
  int rc;
  if (pks_block_alloc(&g_a, PKS_CONTROLLER_SIZE_DESKTOP) != 0 ||
      pks_block_alloc(&g_b, PKS_CONTROLLER_SIZE_DESKTOP) != 0) {
    fprintf(stderr, "out of memory\n");
    return 1;
  }
  rc = cmocka_run_group_tests(tests, NULL, NULL);
  pks_block_free(&g_a);
  pks_block_free(&g_b);
  return rc;
}
