/* SPDX-License-Identifier: MIT */
/* A user's first program: 1,000 cycles of PrediKCS on the Fetch arm, against the installed
 * header and library only, once for every CPU variant this machine runs (forced through
 * cfg.cpu_variant), which must all give the same outputs bit for bit. Exits non-zero if a call
 * fails, an output breaks a limit or two variants differ. */
#include <math.h>
#include <predikcs.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* FNV-1a over every output's bytes: two runs with equal hashes gave the same outputs. */
static uint64_t fnv(uint64_t h, const void* p, size_t n) {
  const unsigned char* b = (const unsigned char*)p;
  size_t i;
  for (i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

static int run(pks_cpu_variant_t variant, uint64_t* hash) {
  pks_config_t cfg;
  pks_controller_t* ctl = NULL;
  pks_robot_info_t info;
  pks_diagnostics_t d;
  void* raw;
  void* mem;
  double q[PKS_MAX_DOF] = {0.0, -1.0, 0.0, 0.95, 0.0, 1.06, 0.0};
  const pks_budget_t budget = {50, 0};
  int i, j;
  *hash = 1469598103934665603ull;
  if (pks_config_default(&cfg, PKS_PRESET_PREDIKCS_LONG, "fetch_gripper") != PKS_OK) return 11;
  cfg.cpu_variant = variant;
  raw = malloc(pks_controller_size(cfg.profile) + pks_controller_align());
  if (raw == NULL) return 12;
  mem = (void*)(((size_t)raw + pks_controller_align() - 1) & ~(pks_controller_align() - 1));
  if (pks_init(mem, pks_controller_size(cfg.profile), &cfg, &ctl) != PKS_OK) return 13;
  if (pks_get_robot_info(ctl, &info) != PKS_OK) return 14;
  {
    /* Two goals, so that the goal model's rollouts (the lanes' work) run. */
    pks_pose_t g[2] = {{{0.75, 0.0, -0.55}, {0.70710678118654752, 0.0, 0.70710678118654752, 0.0}},
                       {{0.3, 0.6, -0.5}, {1.0, 0.0, 0.0, 0.0}}};
    if (pks_set_goals(ctl, g, 2) != PKS_OK) return 20;
  }
  for (i = 0; i < 1000; ++i) {
    pks_input_t in;
    pks_output_t out;
    memset(&in, 0, sizeof(in));
    in.dof = info.dof;
    memcpy(in.q_rad, q, sizeof(q));
    in.twist_lin_m_s[0] = 0.05 * sin(0.01 * i);
    in.twist_lin_m_s[2] = 0.05 * cos(0.01 * i);
    in.now_s = in.twist_time_s = 0.1 * i;
    if (pks_step(ctl, &in, &budget, &out) != PKS_OK) {
      fprintf(stderr, "cycle %d: %s\n", i, pks_status_str(out.status));
      return 15;
    }
    *hash = fnv(*hash, &out, sizeof(out));
    for (j = 0; j < info.dof; ++j) {
      if (!(fabs(out.qdot_rad_s[j]) <= info.limits[j].velocity_max)) return 16;
      q[j] += out.qdot_rad_s[j] * cfg.period_s;
    }
  }
  if (pks_get_diagnostics(ctl, &d) != PKS_OK || d.steps != 1000) return 17;
  if (d.cpu_variant != (variant == PKS_CPU_AUTO ? pks_cpu_variant_auto() : variant)) return 18;
  /* The variants with lanes ran them (and the baseline did not): what is compared is real. */
  if ((d.cpu_variant == PKS_CPU_BASELINE) != (d.lane_batches == 0)) return 21;
  printf("consumer: predikcs %s, variant %-8s %lu cycles, %lu rollouts, %lu lane batches, %d arms "
         "alive, outputs %016llx\n", pks_version_string(), pks_cpu_variant_name(d.cpu_variant),
         (unsigned long)d.steps, (unsigned long)d.rollouts, (unsigned long)d.lane_batches,
         (int)d.arms_alive, (unsigned long long)*hash);
  free(raw);
  return 0;
}

int main(void) {
  uint64_t base = 0, h = 0;
  int v, rc, ran = 0;
  if (pks_version() != PKS_VERSION_NUMBER) return 10;
  if ((rc = run(PKS_CPU_BASELINE, &base)) != 0) return rc;
  for (v = PKS_CPU_AUTO; v < PKS_CPU_VARIANT_COUNT; ++v) {
    if (v == PKS_CPU_BASELINE) continue;
    if (!pks_cpu_variant_supported(v)) {
      printf("consumer: variant %s: not run by this CPU\n", pks_cpu_variant_name(v));
      continue;
    }
    if ((rc = run(v, &h)) != 0) return rc;
    if (h != base) {
      fprintf(stderr, "consumer: variant %s differs from the baseline\n", pks_cpu_variant_name(v));
      return 19;
    }
    ++ran;
  }
  printf("consumer: %d variants identical to the baseline\n", ran);
  return 0;
}
