/* A user's first program: 1,000 cycles of PrediKCS on the Fetch arm, against the installed
 * header and library only. Exits non-zero if a call fails or an output breaks a limit. */
#include <math.h>
#include <predikcs.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(void) {
  pks_config_t cfg;
  pks_controller_t* ctl = NULL;
  pks_robot_info_t info;
  pks_diagnostics_t d;
  void* raw;
  void* mem;
  double q[PKS_MAX_DOF] = {0.0, -1.0, 0.0, 0.95, 0.0, 1.06, 0.0};
  const pks_budget_t budget = {50, 0};
  int i, j;
  if (pks_version() != PKS_VERSION_NUMBER) return 10;
  if (pks_config_default(&cfg, PKS_PRESET_PREDIKCS_LONG, "fetch_gripper") != PKS_OK) return 11;
  raw = malloc(pks_controller_size(cfg.profile) + pks_controller_align());
  if (raw == NULL) return 12;
  mem = (void*)(((size_t)raw + pks_controller_align() - 1) & ~(pks_controller_align() - 1));
  if (pks_init(mem, pks_controller_size(cfg.profile), &cfg, &ctl) != PKS_OK) return 13;
  if (pks_get_robot_info(ctl, &info) != PKS_OK) return 14;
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
    for (j = 0; j < info.dof; ++j) {
      if (!(fabs(out.qdot_rad_s[j]) <= info.limits[j].velocity_max)) return 16;
      q[j] += out.qdot_rad_s[j] * cfg.period_s;
    }
  }
  if (pks_get_diagnostics(ctl, &d) != PKS_OK || d.steps != 1000) return 17;
  printf("consumer: predikcs %s, %lu cycles, %lu rollouts, %d arms alive\n", pks_version_string(),
         (unsigned long)d.steps, (unsigned long)d.rollouts, (int)d.arms_alive);
  free(raw);
  return 0;
}
