/* A complete 100 Hz control loop with predikcs (docs/c-api.md shows this file verbatim; the
 * test capi_example_loop compiles and runs it). The robot is simulated: replace read_joints,
 * read_operator and send_velocities with your drivers. C11 (for _Alignas) and POSIX clocks.
 * Usage: example_loop [cycles]   (default 1000, i.e. 10 s) */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "predikcs.h"

#define PERIOD_NS 10000000L /* 100 Hz */

/* The controller's memory: static, sized and aligned at compile time. No heap anywhere. */
static _Alignas(PKS_CONTROLLER_ALIGN) unsigned char g_controller_mem[PKS_CONTROLLER_SIZE_MCU];

/* The port's clock: monotonic nanoseconds. */
static int64_t monotonic_ns(void* ctx) {
  struct timespec ts;
  (void)ctx;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

/* --- The simulated robot and operator (your drivers go here) ------------------------------ */
static double g_q[PKS_MAX_DOF] = {0.0, -1.0, 0.0, 0.95, 0.0, 1.06, 0.0};

static void read_joints(double q_rad[PKS_MAX_DOF]) { memcpy(q_rad, g_q, sizeof(g_q)); }

/* A gamepad: a slow circle in the horizontal plane, and silence after the first 80% of the run
 * (the twist then goes stale and the controller brings the arm to rest). */
static void read_operator(long cycle, long cycles, double lin_m_s[3], double ang_rad_s[3],
                          double* stamp_s, double now_s) {
  static double last_stamp_s = 0.0;
  if (cycle < cycles * 8 / 10) {
    lin_m_s[0] = 0.05 * cos(0.5 * now_s);
    lin_m_s[1] = 0.05 * sin(0.5 * now_s);
    lin_m_s[2] = 0.0;
    ang_rad_s[0] = ang_rad_s[1] = ang_rad_s[2] = 0.0;
    last_stamp_s = now_s;
  }
  *stamp_s = last_stamp_s;
}

static void send_velocities(const double qdot_rad_s[PKS_MAX_DOF], double period_s) {
  int j;
  for (j = 0; j < PKS_MAX_DOF; ++j) g_q[j] += qdot_rad_s[j] * period_s; /* a perfect plant */
}

/* --- The loop -------------------------------------------------------------------------------- */
int main(int argc, char** argv) {
  const long cycles = argc > 1 ? atol(argv[1]) : 1000;
  pks_config_t cfg;
  pks_controller_t* ctl = NULL;
  pks_diagnostics_t diag;
  pks_status_t st;
  struct timespec next;
  long i, failures = 0;
  int64_t t0_ns;
  /* Two objects on the table the operator may be reaching for (torso_lift_link frame). */
  const pks_pose_t goals[2] = {{{0.8, 0.3, -0.3}, {1.0, 0.0, 0.0, 0.0}},
                               {{0.8, -0.3, -0.3}, {1.0, 0.0, 0.0, 0.0}}};
  /* Per cycle: at most 3 ms of search inside pks_step (the fast path comes first, always). */
  const pks_budget_t step_budget = {PKS_MAX_BUDGET_UNITS, 3000000};

  /* 1. Configuration: the authors' on-robot PrediKCS, on the small profile, at 100 Hz. */
  st = pks_config_default(&cfg, PKS_PRESET_PREDIKCS_ON_ROBOT, "fetch_gripper");
  if (st != PKS_OK) {
    fprintf(stderr, "pks_config_default: %s\n", pks_status_str(st));
    return 1;
  }
  cfg.profile = PKS_PROFILE_MCU;
  cfg.period_s = 0.01;
  cfg.limit_output_accel = 1;    /* smooth the output at the drives */
  cfg.limits[3].upper = 2.0;     /* keep the elbow away from its hard stop */
  cfg.port.now_ns = monotonic_ns;
  cfg.port.ctx = NULL;

  /* 2. The controller, in our static memory. */
  st = pks_init(g_controller_mem, sizeof(g_controller_mem), &cfg, &ctl);
  if (st != PKS_OK) {
    fprintf(stderr, "pks_init: %s\n", pks_status_str(st));
    return 1;
  }
  st = pks_set_goals(ctl, goals, 2);
  if (st != PKS_OK) {
    fprintf(stderr, "pks_set_goals: %s\n", pks_status_str(st));
    return 1;
  }

  /* 3. Every 10 ms: sense, step, actuate, then search until 1 ms before the next period. */
  t0_ns = monotonic_ns(NULL);
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (i = 0; i < cycles; ++i) {
    pks_input_t in;
    pks_output_t out;
    pks_budget_t idle;
    int64_t now_ns = monotonic_ns(NULL), next_ns;

    memset(&in, 0, sizeof(in));
    in.dof = PKS_MAX_DOF;
    in.now_s = (double)(now_ns - t0_ns) * 1e-9;
    read_joints(in.q_rad);
    read_operator(i, cycles, in.twist_lin_m_s, in.twist_ang_rad_s, &in.twist_time_s, in.now_s);

    st = pks_step(ctl, &in, &step_budget, &out);
    if (st != PKS_OK) {
      /* out.qdot_rad_s is all zero: sending it commands rest. */
      ++failures;
      fprintf(stderr, "cycle %ld: %s\n", i, pks_status_str(st));
    }
    send_velocities(out.qdot_rad_s, cfg.period_s);

    next.tv_nsec += PERIOD_NS;
    if (next.tv_nsec >= 1000000000L) {
      next.tv_nsec -= 1000000000L;
      next.tv_sec += 1;
    }
    next_ns = (int64_t)next.tv_sec * 1000000000 + next.tv_nsec;
    idle.max_units = PKS_MAX_BUDGET_UNITS;
    idle.budget_ns = next_ns - monotonic_ns(NULL) - 1000000;
    if (idle.budget_ns > 0) (void)pks_search(ctl, &idle, NULL);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
  }

  /* 4. What happened. */
  (void)pks_get_diagnostics(ctl, &diag);
  printf("%lu steps, %lu rejected, %lu stale, %lu saturated, %lu deadline overruns, "
         "%lu search units, %d arms alive, longest call %.3f ms\n",
         (unsigned long)diag.steps, (unsigned long)diag.rejected_calls,
         (unsigned long)diag.stale_commands, (unsigned long)diag.saturations,
         (unsigned long)diag.deadline_overruns, (unsigned long)diag.search_units,
         (int)diag.arms_alive, (double)diag.max_call_ns * 1e-6);
  return failures == 0 && diag.guard_faults == 0 ? 0 : 1;
}
