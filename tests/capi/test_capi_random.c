/* SPDX-License-Identifier: MIT */
/* Randomized test of the C ABI: many short episodes, each a random configuration (profile,
 * preset, robot, narrowed limits, guards, clock or none, goals or none) driven through random
 * cycles: a plant that follows the output, gamepad-like twists, operator silences, gripper
 * events, measured velocities, searches, resets, goal changes, kinematics queries, and injected
 * faults (NaN, wrong dof, a joint far outside its range, time going backwards, a twist from the
 * future). After every call the output guarantees of predikcs.h are checked
 * (pks_guarantees.h), and every injected fault must give its own status.
 *
 * Usage: test_capi_random [cycles] [seed]   (defaults 100000 and 20261213; the seed is printed) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"
#include "pks_cmocka.h"
#include "pks_guarantees.h"
#include "predikcs.h"

static long g_cycles = 100000;
static uint64_t g_seed = 20261213u;

typedef struct fake_clock_t {
  int64_t t;
  pks_rng_t rng;
} fake_clock_t;

static int64_t fake_now(void* ctx) {
  fake_clock_t* k = (fake_clock_t*)ctx;
  k->t += 100 + (int64_t)pks_rng_int(&k->rng, 3000);
  return k->t;
}

typedef enum fault_t { F_NONE, F_NAN, F_DOF, F_FAR, F_BACKWARDS, F_FUTURE, F_COUNT } fault_t;

typedef struct episode_stats_t {
  long steps, errors, ok;
  long flags[9];
} episode_stats_t;

static void fail_at(const char* what, long cycle, int episode) {
  fprintf(stderr, "seed %llu, episode %d, cycle %ld: %s\n", (unsigned long long)g_seed, episode,
          cycle, what);
  fail_msg("%s", what);
}

static void random_goals(pks_rng_t* r, pks_controller_t* c, int max_goals) {
  pks_pose_t g[PKS_MAX_GOALS];
  const int n = 1 + pks_rng_int(r, max_goals);
  int i, k;
  for (i = 0; i < n; ++i) {
    double qn = 0.0;
    for (k = 0; k < 3; ++k) g[i].pos_m[k] = pks_rng_range(r, -1.0, 1.0);
    for (k = 0; k < 4; ++k) {
      g[i].quat_wxyz[k] = pks_rng_range(r, -1.0, 1.0);
      qn += g[i].quat_wxyz[k] * g[i].quat_wxyz[k];
    }
    qn = sqrt(qn) + 1e-12;
    for (k = 0; k < 4; ++k) g[i].quat_wxyz[k] /= qn;
    if (qn < 1e-3)
      g[i].quat_wxyz[0] = 1.0, g[i].quat_wxyz[1] = g[i].quat_wxyz[2] = g[i].quat_wxyz[3] = 0.0;
  }
  assert_int_equal(pks_set_goals(c, g, n), PKS_OK);
}

static void run_random(void** s) {
  pks_block_t blocks[2];
  pks_rng_t r;
  long total = 0, errors = 0, flagged[16];
  int episode = 0, i;
  (void)s;
  r.s = g_seed;
  memset(flagged, 0, sizeof(flagged));
  assert_int_equal(pks_block_alloc(&blocks[PKS_PROFILE_DESKTOP], PKS_CONTROLLER_SIZE_DESKTOP), 0);
  assert_int_equal(pks_block_alloc(&blocks[PKS_PROFILE_MCU], PKS_CONTROLLER_SIZE_MCU), 0);
  printf("test_capi_random: %ld cycles, seed %llu\n", g_cycles, (unsigned long long)g_seed);

  while (total < g_cycles) {
    pks_config_t cfg;
    pks_controller_t* c = NULL;
    pks_checker_t k;
    fake_clock_t clock;
    pks_robot_info_t info;
    pks_diagnostics_t d;
    const int profile = pks_rng_uniform(&r) < 0.6 ? PKS_PROFILE_MCU : PKS_PROFILE_DESKTOP;
    const int preset = pks_rng_int(&r, PKS_PRESET_COUNT);
    const char* robot = pks_robot_name(pks_rng_int(&r, pks_robot_count()));
    const long len = 50 + pks_rng_int(&r, 250);
    const int is_kcs = preset >= PKS_PRESET_PREDIKCS_SHORT && preset <= PKS_PRESET_PREDIKCS_ON_ROBOT;
    double q[PKS_MAX_DOF], now, silent_since = -1.0;
    int stepped = 0, silence = 0, j;
    long cyc, episode_errors = 0;
    ++episode;

    /* A random configuration (always a valid one: the fuzzers cover invalid ones). */
    assert_int_equal(pks_config_default(&cfg, preset, robot), PKS_OK);
    cfg.profile = profile;
    cfg.seed = pks_rng_u64(&r);
    if (preset == PKS_PRESET_PREDIKCT && profile == PKS_PROFILE_MCU) cfg.predikct.depth = 3;
    cfg.limit_output_accel = pks_rng_uniform(&r) < 0.3;
    cfg.clamp = pks_rng_uniform(&r) < 0.3 ? PKS_CLAMP_SCALE : PKS_CLAMP_PER_JOINT;
    if (pks_rng_uniform(&r) < 0.3) cfg.sns = 1; /* the executor with every algorithm */
    cfg.stale_timeout_s = pks_rng_range(&r, 0.05, 1.0);
    cfg.period_s = pks_rng_uniform(&r) < 0.5 ? 0.1 : pks_rng_range(&r, 0.005, 0.1);
    cfg.accel_limit_rad_s2 = pks_rng_range(&r, 0.5, 10.0);
    cfg.q_margin_rad = pks_rng_range(&r, 1e-6, 1.0);
    cfg.predikcs.alpha = pks_rng_range(&r, 0.0, 1.0);
    for (j = 0; j < PKS_MAX_DOF; ++j) {
      pks_joint_limits_t* l = &cfg.limits[j];
      if (pks_rng_uniform(&r) < 0.3) l->velocity_max *= pks_rng_range(&r, 0.2, 1.0);
      if (isfinite(l->lower) && pks_rng_uniform(&r) < 0.3) {
        const double range = l->upper - l->lower;
        l->lower += pks_rng_range(&r, 0.0, 0.2) * range;
        l->upper -= pks_rng_range(&r, 0.0, 0.2) * range;
      }
    }
    memset(&clock, 0, sizeof(clock));
    clock.rng.s = pks_rng_u64(&r);
    if (pks_rng_uniform(&r) < 0.5) {
      cfg.port.now_ns = fake_now;
      cfg.port.ctx = &clock;
    }
    if (pks_init(blocks[profile].mem, blocks[profile].size, &cfg, &c) != PKS_OK)
      fail_at("pks_init refused a valid configuration", 0, episode);
    assert_int_equal(pks_checker_begin(&k, c, &cfg), 0);
    assert_int_equal(pks_get_robot_info(c, &info), PKS_OK);
    if (pks_rng_uniform(&r) < 0.5) random_goals(&r, c, info.max_goals);
    for (j = 0; j < PKS_MAX_DOF; ++j)
      q[j] = info.joint_type[j] == PKS_JOINT_CONTINUOUS
                 ? pks_rng_range(&r, -6.0, 6.0)
                 : pks_rng_range(&r, info.limits[j].lower, info.limits[j].upper);
    now = pks_rng_range(&r, -100.0, 100.0);

    for (cyc = 0; cyc < len && total < g_cycles; ++cyc, ++total) {
      pks_input_t in;
      pks_output_t out;
      pks_budget_t b;
      pks_status_t st, want = PKS_OK;
      fault_t fault = F_NONE;
      const char* why;
      const double u = pks_rng_uniform(&r);
      memset(&in, 0, sizeof(in));
      in.dof = PKS_MAX_DOF;
      now += cfg.period_s * pks_rng_range(&r, 0.5, 1.5);
      in.now_s = now;
      memcpy(in.q_rad, q, sizeof(q));
      /* The operator: a gamepad (one mode at a time), silences, zero sticks, gripper events. */
      if (silence > 0) {
        --silence;
        in.twist_time_s = silent_since;
      } else if (pks_rng_uniform(&r) < 0.03) {
        silence = 5 + pks_rng_int(&r, 30);
        silent_since = now - pks_rng_range(&r, 0.0, 0.1);
        in.twist_time_s = silent_since;
      } else {
        in.twist_time_s = now - pks_rng_range(&r, 0.0, 0.02);
      }
      if (pks_rng_uniform(&r) >= 0.05) {
        const int ang = pks_rng_uniform(&r) < 0.3;
        for (j = 0; j < 3; ++j) {
          if (ang)
            in.twist_ang_rad_s[j] = pks_rng_range(&r, -0.8, 0.8);
          else
            in.twist_lin_m_s[j] = pks_rng_range(&r, -0.3, 0.3);
        }
      }
      in.gripper_events = pks_rng_uniform(&r) < 0.01 ? 1u + (uint32_t)pks_rng_int(&r, 3) : 0u;
      if (pks_rng_uniform(&r) < 0.3) {
        in.has_qdot = 1;
        for (j = 0; j < PKS_MAX_DOF; ++j)
          in.qdot_rad_s[j] = k.last_qdot[j] + pks_rng_range(&r, -0.05, 0.05);
      }
      /* Faults, one at a time. */
      if (u < 0.012) {
        fault = (fault_t)(1 + pks_rng_int(&r, F_COUNT - 1));
        switch (fault) {
          case F_NAN: {
            double* fields[5];
            fields[0] = &in.q_rad[pks_rng_int(&r, PKS_MAX_DOF)];
            fields[1] = &in.twist_lin_m_s[pks_rng_int(&r, 3)];
            fields[2] = &in.twist_ang_rad_s[pks_rng_int(&r, 3)];
            fields[3] = &in.now_s;
            fields[4] = &in.twist_time_s;
            *fields[pks_rng_int(&r, 5)] = pks_rng_uniform(&r) < 0.5 ? NAN : -INFINITY;
            want = PKS_ERR_NOT_FINITE;
            break;
          }
          case F_DOF:
            in.dof = pks_rng_uniform(&r) < 0.5 ? 6 : 0;
            want = PKS_ERR_SIZE;
            break;
          case F_FAR:
            j = pks_rng_int(&r, PKS_MAX_DOF);
            if (info.joint_type[j] == PKS_JOINT_CONTINUOUS)
              in.q_rad[j] = 1.5 * PKS_CONTINUOUS_Q_MAX_RAD;
            else
              in.q_rad[j] = info.limits[j].upper + cfg.q_margin_rad + 0.01;
            want = PKS_ERR_JOINT_OUT_OF_RANGE;
            break;
          case F_BACKWARDS:
            in.now_s = now - 10.0;
            in.twist_time_s = in.now_s;
            want = stepped ? PKS_ERR_TIME_BACKWARDS : PKS_OK;
            break;
          case F_FUTURE:
            in.twist_time_s = now + 0.5;
            want = PKS_ERR_TWIST_FROM_FUTURE;
            break;
          default:
            break;
        }
      } else if (u < 0.022) {
        /* The measured position jumps outside a limit, within the margin. */
        j = pks_rng_int(&r, PKS_MAX_DOF);
        if (info.joint_type[j] != PKS_JOINT_CONTINUOUS) {
          in.q_rad[j] = pks_rng_uniform(&r) < 0.5
                            ? info.limits[j].upper + 0.9 * cfg.q_margin_rad * pks_rng_uniform(&r)
                            : info.limits[j].lower - 0.9 * cfg.q_margin_rad * pks_rng_uniform(&r);
          q[j] = in.q_rad[j];
        }
      }
      b.max_units = is_kcs ? pks_rng_int(&r, 60) : pks_rng_int(&r, 3);
      b.budget_ns =
          cfg.port.now_ns != NULL && pks_rng_uniform(&r) < 0.3 ? 2000 + pks_rng_int(&r, 50000) : 0;

      st = pks_step(c, &in, &b, &out);
      /* Without a deadline there is no overrun (the core's own flags must not leak into it). */
      if (st == PKS_OK && b.budget_ns == 0 && (out.flags & PKS_FLAG_DEADLINE_OVERRUN))
        fail_at("PKS_FLAG_DEADLINE_OVERRUN without budget_ns", cyc, episode);
      if (st != want) {
        char msg[160];
        sprintf(msg, "status %d (%s), expected %d (fault %d)", (int)st, pks_status_str(st),
                (int)want, (int)fault);
        fail_at(msg, cyc, episode);
      }
      why = pks_checker_step(&k, &in, st, &out);
      if (why != NULL) fail_at(why, cyc, episode);
      if (st == PKS_OK) {
        stepped = 1;
        for (j = 0; j < 16; ++j) flagged[j] += (out.flags >> j) & 1u;
        /* The plant follows the command (exactly, so that PrediKCS's alignment holds). */
        for (j = 0; j < PKS_MAX_DOF; ++j) q[j] = in.q_rad[j] + out.qdot_rad_s[j] * cfg.period_s;
      } else {
        ++errors;
        ++episode_errors;
      }

      /* Other entry points, now and then. */
      {
        const double v = pks_rng_uniform(&r);
        if (v < 0.05) {
          pks_budget_t sb;
          int64_t units = -1;
          sb.max_units = pks_rng_int(&r, 100);
          sb.budget_ns = cfg.port.now_ns != NULL && pks_rng_uniform(&r) < 0.5 ? 20000 : 0;
          st = pks_search(c, &sb, &units);
          if (st != (stepped ? PKS_OK : PKS_ERR_OUT_OF_ORDER))
            fail_at("pks_search status", cyc, episode);
          if (st == PKS_OK && (units < 0 || units > sb.max_units))
            fail_at("search units", cyc, episode);
          if (st != PKS_OK) ++episode_errors, ++errors;
        } else if (v < 0.055) {
          assert_int_equal(pks_reset(c), PKS_OK);
          pks_checker_reset(&k);
          stepped = 0;
        } else if (v < 0.06) {
          random_goals(&r, c, info.max_goals);
        } else if (v < 0.062) {
          assert_int_equal(pks_clear_goals(c), PKS_OK);
        } else if (v < 0.064) {
          assert_int_equal(pks_reset_belief(c), PKS_OK);
        } else if (v < 0.07) {
          pks_pose_t pose;
          double J[6 * PKS_MAX_DOF], m;
          assert_int_equal(pks_fk(c, q, &pose, NULL), PKS_OK);
          assert_int_equal(pks_jacobian(c, q, J), PKS_OK);
          assert_int_equal(pks_manipulability(c, q, &m), PKS_OK);
          for (j = 0; j < 3; ++j) assert_true(isfinite(pose.pos_m[j]));
          for (j = 0; j < 6 * PKS_MAX_DOF; ++j) assert_true(isfinite(J[j]));
          assert_true(isfinite(m) && m >= 0.0);
        } else if (v < 0.073) {
          /* A caller's nullspace target anywhere within the limits in use (or, now and then,
           * one past a limit: refused, nothing changes), or the algorithm's own again. */
          double t[PKS_MAX_DOF];
          const int bad = pks_rng_uniform(&r) < 0.2;
          for (j = 0; j < PKS_MAX_DOF; ++j)
            t[j] = info.joint_type[j] == PKS_JOINT_CONTINUOUS
                       ? pks_rng_range(&r, -6.0, 6.0)
                       : pks_rng_range(&r, info.limits[j].lower, info.limits[j].upper);
          if (bad) t[0] = info.joint_type[0] == PKS_JOINT_CONTINUOUS ? NAN : info.limits[0].upper + 0.1;
          st = pks_set_nullspace_target(c, t, PKS_MAX_DOF);
          if (st != (bad ? (isnan(t[0]) ? PKS_ERR_NOT_FINITE : PKS_ERR_JOINT_OUT_OF_RANGE) : PKS_OK))
            fail_at("pks_set_nullspace_target status", cyc, episode);
          if (st != PKS_OK) ++episode_errors, ++errors;
        } else if (v < 0.075) {
          assert_int_equal(pks_clear_nullspace_target(c), PKS_OK);
        }
      }
    }
    assert_int_equal(pks_get_diagnostics(c, &d), PKS_OK);
    if (d.guard_faults != 0) fail_at("guard faults", cyc, episode);
    if ((long)d.rejected_calls != episode_errors) fail_at("rejected_calls differs", cyc, episode);
  }
  printf("test_capi_random: %d episodes, %ld cycles, %ld rejected calls\n", episode, total, errors);
  printf(
      "  flags: saturated %ld, near-singular %ld, stale %ld, zero %ld, no-target %ld, "
      "outside %ld, accel %ld, overrun %ld, nullspace-scaled %ld, twist-scaled %ld\n",
      flagged[0], flagged[1], flagged[2], flagged[3], flagged[4], flagged[5], flagged[6],
      flagged[7], flagged[8], flagged[9]);
  /* The run must have exercised the states it checks: saturation, singularity, staleness, zero
   * twist, outside a limit, output acceleration limit. */
  for (i = 0; i < 7; ++i)
    if (i != 4) assert_true(flagged[i] > 0);
  assert_true(flagged[8] > 0); /* nullspace scaling */
  assert_true(flagged[9] > 0); /* the executor's task scaling */
  pks_block_free(&blocks[0]);
  pks_block_free(&blocks[1]);
}

int main(int argc, char** argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(run_random)};
  if (argc > 1) g_cycles = atol(argv[1]);
  if (argc > 2) g_seed = strtoull(argv[2], NULL, 10);
  return cmocka_run_group_tests(tests, NULL, NULL);
}
