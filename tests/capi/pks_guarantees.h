/* SPDX-License-Identifier: MIT */
/* The output guarantees of pks_step (predikcs.h), as one checker shared by the C API tests and
 * the fuzzers. Black-box: it knows only what the header says. C99, header-only.
 *
 * Usage: pks_checker_begin() after pks_init (and after pks_reset), then pks_checker_step() after
 * every pks_step with the input given and the status returned; it returns NULL when every
 * guarantee holds, else a description of the first that does not. */
#ifndef PKS_TESTS_GUARANTEES_H
#define PKS_TESTS_GUARANTEES_H

#include <math.h>
#include <string.h>

#include "predikcs.h"

typedef struct pks_checker_t {
  pks_robot_info_t info;
  double period_s;
  double accel_limit;
  int limit_output_accel;
  double last_qdot[PKS_MAX_DOF]; /* what the previous step commanded (0 after an error) */
} pks_checker_t;

#define PKS_KNOWN_FLAGS                                                                 \
  (PKS_FLAG_SATURATED | PKS_FLAG_NEAR_SINGULAR | PKS_FLAG_STALE | PKS_FLAG_ZERO_TWIST | \
   PKS_FLAG_NO_TARGET | PKS_FLAG_OUTSIDE_LIMITS | PKS_FLAG_ACCEL_LIMITED |              \
   PKS_FLAG_DEADLINE_OVERRUN | PKS_FLAG_NULLSPACE_SCALED | PKS_FLAG_TWIST_SCALED |   \
   PKS_FLAG_TWIST_BENT)

/* Returns 0 on success (the controller's robot info could be read). */
static inline int pks_checker_begin(pks_checker_t* k, const pks_controller_t* ctl,
                                    const pks_config_t* cfg) {
  memset(k, 0, sizeof(*k));
  if (pks_get_robot_info(ctl, &k->info) != PKS_OK) return -1;
  k->period_s = cfg->period_s;
  k->accel_limit = cfg->accel_limit_rad_s2;
  k->limit_output_accel = cfg->limit_output_accel;
  return 0;
}

/* After pks_reset: the controller forgets its last output. */
static inline void pks_checker_reset(pks_checker_t* k) {
  memset(k->last_qdot, 0, sizeof(k->last_qdot));
}

static inline const char* pks_checker_step(pks_checker_t* k, const pks_input_t* in, pks_status_t st,
                                           const pks_output_t* out) {
  int j;
  const double tol = 1e-9;
  const double dv = k->accel_limit * k->period_s;
  if (out->status != st) return "out->status differs from the returned status";
  if (st > 0) return "positive status";
  if (st != PKS_OK) {
    /* A failed call commands rest and describes nothing. A re-entrant call (from the clock
     * callback) leaves the outer call's command in force. */
    for (j = 0; j < PKS_MAX_DOF; ++j) {
      if (out->qdot_rad_s[j] != 0.0) return "error output: qdot not zero";
      if (out->q_target_rad[j] != 0.0) return "error output: target not zero";
    }
    if (out->flags != 0) return "error output: flags set";
    if (out->manipulability != 0.0) return "error output: manipulability not zero";
    if (out->task_scale != 0.0) return "error output: task scale not zero";
    if (out->search_units != 0) return "error output: search units";
    if (st != PKS_ERR_REENTRANT) memset(k->last_qdot, 0, sizeof(k->last_qdot));
    return NULL;
  }
  if (in == NULL) return "PKS_OK without an input";
  if (out->flags & ~PKS_KNOWN_FLAGS) return "unknown flag bit";
  if (out->dof != k->info.dof) return "dof";
  if (!(out->manipulability >= 0.0) || !isfinite(out->manipulability)) return "manipulability";
  if (out->search_units < 0) return "negative search units";
  if (!(out->task_scale >= 0.0 && out->task_scale <= 1.0)) return "task scale outside [0, 1]";
  if ((out->task_scale < 1.0) != ((out->flags & PKS_FLAG_TWIST_SCALED) != 0))
    return "task scale and PKS_FLAG_TWIST_SCALED disagree";
  for (j = 0; j < k->info.dof; ++j) {
    const double v = out->qdot_rad_s[j];
    const double vmax = k->info.limits[j].velocity_max;
    const double lo = k->info.limits[j].lower, hi = k->info.limits[j].upper;
    const double q = in->q_rad[j];
    const double last = k->last_qdot[j];
    if (!isfinite(v)) return "qdot not finite";
    if (!isfinite(out->q_target_rad[j])) return "target not finite";
    if (fabs(v) > vmax) return "qdot above the velocity limit";
    if (k->info.joint_type[j] != PKS_JOINT_CONTINUOUS) {
      if (q >= lo && q <= hi) {
        const double next = q + v * k->period_s;
        if (next > hi + tol || next < lo - tol) return "a joint inside its range would leave it";
      } else {
        if (!(out->flags & PKS_FLAG_OUTSIDE_LIMITS)) return "outside a limit without the flag";
        if (q > hi && v > 0.0) return "a joint above its range moves further up";
        if (q < lo && v < 0.0) return "a joint below its range moves further down";
      }
    }
    if ((out->flags & PKS_FLAG_ZERO_TWIST) && !k->limit_output_accel && v != 0.0)
      return "zero twist but motion";
    if (out->flags & PKS_FLAG_STALE) {
      /* Ramping to rest: never faster than before, never reversing, and (unless a position
       * guard forced more) within the acceleration limit. */
      if (fabs(v) > fabs(last) * (1.0 + tol) + tol) return "stale: speed increased";
      if (v * last < 0.0) return "stale: velocity reversed";
      if (!(out->flags & PKS_FLAG_SATURATED) && fabs(v - last) > dv * (1.0 + tol) + tol)
        return "stale: deceleration above the acceleration limit";
    }
    if (k->limit_output_accel && !(out->flags & (PKS_FLAG_SATURATED | PKS_FLAG_OUTSIDE_LIMITS)) &&
        fabs(v - last) > dv * (1.0 + tol) + tol)
      return "output acceleration above the limit";
  }
  for (j = k->info.dof; j < PKS_MAX_DOF; ++j)
    if (out->qdot_rad_s[j] != 0.0) return "qdot beyond dof";
  memcpy(k->last_qdot, out->qdot_rad_s, sizeof(k->last_qdot));
  return NULL;
}

#endif
