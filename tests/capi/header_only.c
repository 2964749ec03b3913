/* SPDX-License-Identifier: MIT */
/* Compiles predikcs.h alone (twice, for the guard) as strict C99 and as C++98/C++17, with every
 * type and macro used once, so that a warning anywhere in the header fails the build
 * (tests/capi/CMakeLists.txt runs the compilers with -Werror). */
#include "predikcs.h"
#include "predikcs.h"

typedef char pks_check_version[(PKS_VERSION_NUMBER >> 16) == PKS_VERSION_MAJOR ? 1 : -1];
typedef char pks_check_align[(PKS_CONTROLLER_ALIGN & (PKS_CONTROLLER_ALIGN - 1u)) == 0u ? 1 : -1];
typedef char pks_check_sizes[PKS_CONTROLLER_SIZE_MCU < PKS_CONTROLLER_SIZE_DESKTOP ? 1 : -1];

int pks_header_only_uses_everything(void);
int pks_header_only_uses_everything(void) {
  pks_config_t cfg;
  pks_input_t in;
  pks_output_t out;
  pks_budget_t b = {0, 0};
  pks_diagnostics_t d;
  pks_robot_info_t ri;
  pks_profile_info_t pi;
  pks_pose_t pose;
  pks_port_t port = {0, 0};
  pks_controller_t* c = 0;
  double J[6 * PKS_MAX_DOF];
  double prob[PKS_MAX_GOALS];
  double m = PKS_CONTINUOUS_Q_MAX_RAD + PKS_TIME_MAX_S + PKS_GOAL_POS_MAX_M + PKS_QUAT_NORM_TOL;
  int32_t n = PKS_ROBOT_NAME_MAX + PKS_PRESET_COUNT;
  int64_t units = PKS_MAX_BUDGET_UNITS;
  uint32_t flags = PKS_FLAG_SATURATED | PKS_FLAG_NEAR_SINGULAR | PKS_FLAG_STALE |
                   PKS_FLAG_ZERO_TWIST | PKS_FLAG_NO_TARGET | PKS_FLAG_OUTSIDE_LIMITS |
                   PKS_FLAG_ACCEL_LIMITED | PKS_FLAG_DEADLINE_OVERRUN | PKS_FLAG_NULLSPACE_SCALED;
  pks_status_t st = pks_config_default(&cfg, PKS_PRESET_PREDIKCS_LONG, "fetch_gripper");
  cfg.port = port;
  cfg.profile = PKS_PROFILE_MCU;
  cfg.clamp = PKS_CLAMP_SCALE;
  cfg.op.model = PKS_OP_MODEL_LINE;
  cfg.algorithm = PKS_ALGORITHM_PREDIKCS;
  (void)pks_version();
  (void)pks_version_string();
  (void)pks_status_str(st);
  (void)pks_robot_count();
  (void)pks_robot_name(0);
  (void)pks_profile_info(PKS_PROFILE_DESKTOP, &pi);
  (void)pks_controller_size(PKS_PROFILE_MCU);
  (void)pks_controller_align();
  (void)pks_init(0, pks_controller_size(cfg.profile), &cfg, &c);
  in.dof = PKS_MAX_DOF;
  (void)pks_step(c, &in, &b, &out);
  (void)pks_search(c, &b, &units);
  (void)pks_reset(c);
  (void)pks_set_goals(c, &pose, 1);
  (void)pks_clear_goals(c);
  (void)pks_reset_belief(c);
  (void)pks_get_belief(c, prob, &n);
  (void)pks_get_diagnostics(c, &d);
  (void)pks_get_robot_info(c, &ri);
  (void)pks_fk(c, in.q_rad, &pose, J);
  (void)pks_jacobian(c, in.q_rad, J);
  (void)pks_manipulability(c, in.q_rad, &m);
  (void)pks_set_nullspace_target(c, in.q_rad, PKS_MAX_DOF);
  (void)pks_clear_nullspace_target(c);
  return (int)(flags & 1u) + (ri.joint_type[0] == PKS_JOINT_REVOLUTE) +
         (ri.joint_type[1] == PKS_JOINT_CONTINUOUS) + (ri.joint_type[2] == PKS_JOINT_PRISMATIC) +
         (st == PKS_OK) + (int)n + (int)units + (m > 0.0) +
         (cfg.algorithm == PKS_ALGORITHM_MIN_NORM) + (cfg.algorithm == PKS_ALGORITHM_DAMPED) +
         (cfg.algorithm == PKS_ALGORITHM_GRADIENT_PROJECTION) +
         (cfg.algorithm == PKS_ALGORITHM_PREDIKCT) + (cfg.clamp == PKS_CLAMP_PER_JOINT) +
         (cfg.op.model == PKS_OP_MODEL_GOAL) + (cfg.profile == PKS_PROFILE_DESKTOP);
}
