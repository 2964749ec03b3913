/* SPDX-License-Identifier: MIT */
/* The same closed loops on every architecture: each configuration below runs 300 control
 * cycles through the C ABI (the simulated arm integrates the outputs; the twists are triangle
 * waves, no libm) and prints one line, its label and an FNV-1a hash of every output's bytes.
 * Built for the host and, by tests/arch/run_aarch64.cmake, for AArch64 (run under qemu-user):
 * the two prints must be equal, line for line. The desktop profile's PrediKCS and PrediKCT run
 * their rollout lanes on AArch64 (8 lanes in NEON registers) and on an x86-64 with AVX2 or
 * AVX-512; the mcu profile and the recommended preset one rollout at a time. Exits non-zero if a
 * call fails or an output breaks its velocity limit. */
#include <predikcs.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint64_t fnv(uint64_t h, const void* p, size_t n) {
  const unsigned char* b = (const unsigned char*)p;
  size_t i;
  for (i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

/* A triangle wave of period 2 * half cycles between -1 and 1: exact in binary for these counts. */
static double tri(int i, int half) {
  const int k = i % (2 * half);
  return (k < half ? k : 2 * half - k) / (double)half * 2.0 - 1.0;
}

static int run(const char* label, int preset, const char* robot, int profile, int goals) {
  pks_config_t cfg;
  pks_controller_t* ctl = NULL;
  pks_robot_info_t info;
  pks_diagnostics_t d;
  void* raw;
  void* mem;
  double q[PKS_MAX_DOF] = {0.0, -1.0, 0.0, 0.95, 0.0, 1.06, 0.0};
  const pks_budget_t budget = {40, 0};
  uint64_t h = 1469598103934665603ull;
  int i, j;
  if (pks_config_default(&cfg, preset, robot) != PKS_OK) return 11;
  if (profile == PKS_PROFILE_MCU && pks_config_fit_profile(&cfg, PKS_PROFILE_MCU) != PKS_OK)
    return 12;
  raw = malloc(pks_controller_size(cfg.profile) + pks_controller_align());
  if (raw == NULL) return 13;
  mem = (void*)(((uintptr_t)raw + pks_controller_align() - 1) & ~(uintptr_t)(pks_controller_align() - 1));
  if (pks_init(mem, pks_controller_size(cfg.profile), &cfg, &ctl) != PKS_OK) return 14;
  if (pks_get_robot_info(ctl, &info) != PKS_OK) return 15;
  if (goals) {
    /* Two goals, so that the goal model's rollouts (the lanes' work) run. */
    pks_pose_t g[2] = {{{0.75, 0.0, -0.55}, {0.70710678118654752, 0.0, 0.70710678118654752, 0.0}},
                       {{0.3, 0.6, -0.5}, {1.0, 0.0, 0.0, 0.0}}};
    if (pks_set_goals(ctl, g, 2) != PKS_OK) return 16;
  }
  for (j = info.dof; j < PKS_MAX_DOF; ++j) q[j] = 0.0;
  for (i = 0; i < 300; ++i) {
    pks_input_t in;
    pks_output_t out;
    memset(&in, 0, sizeof(in));
    in.dof = info.dof;
    memcpy(in.q_rad, q, sizeof(q));
    in.twist_lin_m_s[0] = 0.05 * tri(i, 37);
    in.twist_lin_m_s[2] = 0.04 * tri(i + 11, 53);
    in.twist_ang_rad_s[1] = i % 90 < 30 ? 0.1 * tri(i, 15) : 0.0;
    in.now_s = in.twist_time_s = cfg.period_s * i;
    if (pks_step(ctl, &in, &budget, &out) != PKS_OK) {
      fprintf(stderr, "%s: cycle %d: %s\n", label, i, pks_status_str(out.status));
      return 17;
    }
    h = fnv(h, &out, sizeof(out));
    for (j = 0; j < info.dof; ++j) {
      if (!(out.qdot_rad_s[j] <= info.limits[j].velocity_max &&
            out.qdot_rad_s[j] >= -info.limits[j].velocity_max))
        return 18;
      q[j] += out.qdot_rad_s[j] * cfg.period_s;
    }
  }
  if (pks_get_diagnostics(ctl, &d) != PKS_OK || d.steps != 300) return 19;
  printf("%-28s rollouts %8lu lane batches %6lu outputs %016llx\n", label,
         (unsigned long)d.rollouts, (unsigned long)d.lane_batches, (unsigned long long)h);
  free(raw);
  return 0;
}

int main(void) {
  int rc = 0;
  if (pks_version() != PKS_VERSION_NUMBER) return 10;
  /* The lane batches depend on the build (lanes where they pay), the outputs must not: the
   * comparison is of the hashes (run_aarch64.cmake). */
  if (!rc) rc = run("predikcs-long fetch desktop", PKS_PRESET_PREDIKCS_LONG, "fetch_gripper", PKS_PROFILE_DESKTOP, 1);
  if (!rc) rc = run("predikcs-long kinova desktop", PKS_PRESET_PREDIKCS_LONG, "kinova_gen3", PKS_PROFILE_DESKTOP, 1);
  if (!rc) rc = run("predikct fetch desktop", PKS_PRESET_PREDIKCT, "fetch_gripper", PKS_PROFILE_DESKTOP, 1);
  if (!rc) rc = run("predikcs fetch desktop", PKS_PRESET_PREDIKCS, "fetch_gripper", PKS_PROFILE_DESKTOP, 1);
  if (!rc) rc = run("predikcs-long fetch mcu", PKS_PRESET_PREDIKCS_LONG, "fetch_gripper", PKS_PROFILE_MCU, 1);
  if (!rc) rc = run("damped-sns fetch", PKS_PRESET_DAMPED_SNS, "fetch_gripper", PKS_PROFILE_DESKTOP, 0);
  if (rc) fprintf(stderr, "arch_hash: failed with %d\n", rc);
  return rc;
}
