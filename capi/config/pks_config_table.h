/* SPDX-License-Identifier: MIT */
/* pks_config_table.h - the configuration table: every number of pks_config_t that pks_init
 * range-checks, written once. Private to this repository (not installed; a user's contract is
 * predikcs.h, whose field comments state the same ranges in prose).
 *
 * Adding a parameter: add the field to predikcs.h (with its comment), one row here, and its
 * copy into pks::Params in capi/src/predikcs.cpp (to_params / from_params). Everything else
 * follows from the row: pks_init's checks and their statuses (validate_config), the fuzzer's
 * ranges (fuzz/config/fuzz_config.c), the study's and the tuner's key (tools/study/src/
 * core_adapter.cpp), pks_config_fit_profile, and the parameter list of docs/c-api.md (rendered
 * by tools/config-doc: `make config-doc` rewrites it; test capi_doc_config_table fails when they
 * differ). Test test_capi_config_table (tests/capi) drives pks_init just outside every row.
 *
 * PKS_CONFIG_TABLE(X) expands X(kind, field, key, min, max, cap, doc) once per row:
 *   kind   what the field is and which status a bad value gets:
 *            PKS_CFG_REAL  double; NaN or infinity: PKS_ERR_NOT_FINITE,
 *                          outside [min, max]: PKS_ERR_CONFIG_INVALID
 *            PKS_CFG_INT   int32_t count; outside [min, max]: PKS_ERR_CONFIG_INVALID
 *            PKS_CFG_ENUM  int32_t PKS_* code; outside [min, max]: PKS_ERR_BAD_ENUM
 *            PKS_CFG_FLAG  int32_t 0/1 switch (min 0, max 1); otherwise: PKS_ERR_BAD_ENUM
 *   field  the member of pks_config_t, as a path (predikcs.alpha)
 *   key    its short name in the study's scenario files and the tuner ("alpha"); unique
 *   min, max  the valid range, both included
 *   cap    the profile capacity that also bounds it (PKS_CAP_*, pks_profile_info_t): checked
 *          by pks_init for the configured algorithm only (PKS_ERR_CONFIG_EXCEEDS_PROFILE), and
 *          lowered to the profile's by pks_config_fit_profile
 *   doc    one line for docs/c-api.md
 * pks_init checks the rows in this order within each status (all enums first, then all
 * non-finite reals, then all ranges; predikcs.h "Validation"), then PKS_CONFIG_RULES.
 *
 * PKS_CONFIG_RULES(X) expands X(ok, doc) once per rule that ties fields together: `ok` is an
 * expression on `const pks_config_t* c` that is true for a valid config (else
 * PKS_ERR_CONFIG_INVALID), evaluated once every row is within its range.
 *
 * Not in the table, because they are not one number each: profile (checked before the memory),
 * robot and limits[] (against the robot's URDF: PKS_ERR_UNKNOWN_ROBOT, PKS_ERR_CONFIG_LIMITS),
 * version, seed (any value), port, reserved fields (must be 0), and the PrediKCS sizes derived
 * from dt_s, horizon_s and window_s (PKS_ERR_CONFIG_EXCEEDS_PROFILE: predikcs.h).
 *
 * Valid C99 and C++; needs predikcs.h and <stddef.h> (offsetof). */
#ifndef PKS_CONFIG_TABLE_H
#define PKS_CONFIG_TABLE_H

#include <stddef.h>

#include "predikcs.h"

#define PKS_CFG_REAL 0
#define PKS_CFG_INT 1
#define PKS_CFG_ENUM 2
#define PKS_CFG_FLAG 3

#define PKS_CAP_NONE 0
#define PKS_CAP_ROLLOUTS 1   /* pks_profile_info_t.max_rollouts */
#define PKS_CAP_TREE_DEPTH 2 /* .max_tree_depth */
#define PKS_CAP_BRANCH_Q 3   /* .max_branch_q */
#define PKS_CAP_BRANCH_U 4   /* .max_branch_u */

/* The reward weights of one algorithm (pks_reward_t), keys prefixed. */
#define PKS_CONFIG_REWARD_ROWS(X, r, k)                                                            \
  X(PKS_CFG_REAL, r.distance, k "distance", -1e6, 1e6, PKS_CAP_NONE,                               \
    "w1 (eq. 17) on |dp|^2 + theta^2 (eq. 14)")                                                    \
  X(PKS_CFG_REAL, r.manipulability, k "manipulability", -1e6, 1e6, PKS_CAP_NONE,                   \
    "w2 on sqrt(det(J J^T)) (eq. 15)")                                                             \
  X(PKS_CFG_REAL, r.joint_limit, k "joint_limit", -1e6, 1e6, PKS_CAP_NONE,                         \
    "w3 on the joints within limit_zone_rad of a limit (eq. 16)")                                  \
  X(PKS_CFG_REAL, r.acceleration, k "acceleration", -1e6, 1e6, PKS_CAP_NONE,                       \
    "PrediKCT only: weight on |qdot - qdot_prev|^2")                                               \
  X(PKS_CFG_REAL, r.limit_zone_rad, k "limit_zone", 0.0, 10.0, PKS_CAP_NONE,                       \
    "epsilon of eq. 16, rad")

/* clang-format off */
#define PKS_CONFIG_TABLE(X)                                                                        \
  /* Algorithm and switches (PKS_ERR_BAD_ENUM) */                                                  \
  X(PKS_CFG_ENUM, algorithm, "algorithm", 0, PKS_ALGORITHM_PREDIKCS, PKS_CAP_NONE,                 \
    "PKS_ALGORITHM_*: 0 min-norm, 1 damped, 2 gradient projection, 3 PrediKCT, 4 PrediKCS")        \
  X(PKS_CFG_ENUM, clamp, "clamp", 0, PKS_CLAMP_SCALE, PKS_CAP_NONE,                                \
    "PKS_CLAMP_*: 0 each joint to its velocity limit, 1 scale the whole vector")                   \
  X(PKS_CFG_ENUM, op.model, "op_model", 0, PKS_OP_MODEL_GAMEPAD, PKS_CAP_NONE,                     \
    "PKS_OP_MODEL_*: 0 goal inference, 1 line, 2 gamepad")                                         \
  X(PKS_CFG_FLAG, limit_output_accel, "limit_output_accel", 0, 1, PKS_CAP_NONE,                    \
    "limit |qdot - previous qdot| to accel_limit_rad_s2 x period_s")                               \
  X(PKS_CFG_FLAG, nullspace_within_limits, "nullspace_within_limits", 0, 1, PKS_CAP_NONE,          \
    "shorten the nullspace term (never the task part) to fit every joint's box")                   \
  X(PKS_CFG_FLAG, sns, "sns", 0, 1, PKS_CAP_NONE,                                                  \
    "Saturation in the Null Space for every algorithm (docs/algorithms.md, \"The executor\")")     \
  X(PKS_CFG_FLAG, predikcs.rollout_executor, "rollout_executor", 0, 1, PKS_CAP_NONE,               \
    "PrediKCS's rollouts step the executor instead of eq. 10 and the clamp")                       \
  X(PKS_CFG_ENUM, cpu_variant, "cpu_variant", 0, PKS_CPU_VARIANT_COUNT - 1, PKS_CAP_NONE,          \
    "PKS_CPU_*: 0 auto, 1 baseline, 2 avx2, 3 avx512")                                             \
  /* Counts (PKS_ERR_CONFIG_INVALID; a profile capacity: PKS_ERR_CONFIG_EXCEEDS_PROFILE) */        \
  X(PKS_CFG_INT, sns_max_iterations, "sns_max_iterations", 1, 64, PKS_CAP_NONE,                    \
    "the executor's weighted solves at most (7 joints and a 6-D twist need 2)")                    \
  X(PKS_CFG_INT, sns_bend_steps, "sns_bend_steps", 0, 8, PKS_CAP_NONE,                             \
    "not in SNS: a scaled twist's bent candidates (law clamped + Gauss-Newton steps); 0 off")      \
  X(PKS_CFG_INT, predikcs.rollouts_per_arm, "k", 1, 1024, PKS_CAP_ROLLOUTS,                        \
    "PrediKCS k, rollouts per arm (eq. 11)")                                                       \
  X(PKS_CFG_INT, predikcs.voo_tries, "voo_tries", 1, 64, PKS_CAP_NONE,                             \
    "PrediKCS: Gaussian samples tried in the best arm's Voronoi cell")                             \
  X(PKS_CFG_INT, predikct.depth, "tree_depth", 1, 64, PKS_CAP_TREE_DEPTH,                          \
    "PrediKCT: layers of motion candidates")                                                       \
  X(PKS_CFG_INT, predikct.branch_q, "branch_q", 1, 64, PKS_CAP_BRANCH_Q,                           \
    "PrediKCT: |Q|, nullspace candidates per node")                                                \
  X(PKS_CFG_INT, predikct.branch_u, "branch_u", 1, 64, PKS_CAP_BRANCH_U,                           \
    "PrediKCT: |U|, predicted commands per node")                                                  \
  /* Output and guards, every algorithm */                                                         \
  X(PKS_CFG_REAL, period_s, "period_s", 1e-4, 10.0, PKS_CAP_NONE,                                  \
    "control period the output is held for, s")                                                    \
  X(PKS_CFG_REAL, accel_limit_rad_s2, "accel_limit", 1e-3, 1e4, PKS_CAP_NONE,                      \
    "stale ramp, optional output limit, rollout plant, rad/s^2")                                   \
  X(PKS_CFG_REAL, plant_substep_s, "plant_substep", 1e-5, 100.0, PKS_CAP_NONE,                     \
    "Euler substep of the rollout plant (PrediKCS, PrediKCT), s")                                  \
  X(PKS_CFG_REAL, stale_timeout_s, "stale_timeout", 1e-3, 3600.0, PKS_CAP_NONE,                    \
    "a twist older than this is stale (ramp to rest), s")                                          \
  X(PKS_CFG_REAL, q_margin_rad, "q_margin", 1e-6, 10.0, PKS_CAP_NONE,                              \
    "q may be this far outside a limit (then only motion back); beyond: an error")                 \
  X(PKS_CFG_REAL, twist_lin_max_m_s, "twist_lin_max", 1e-6, 1e3, PKS_CAP_NONE,                     \
    "|linear twist| above this is an error, m/s")                                                  \
  X(PKS_CFG_REAL, twist_ang_max_rad_s, "twist_ang_max", 1e-6, 1e3, PKS_CAP_NONE,                   \
    "|angular twist| above this is an error, rad/s")                                               \
  X(PKS_CFG_REAL, damping_max, "damping_max", 0.0, 10.0, PKS_CAP_NONE,                             \
    "lambda at a singularity: lambda^2 = damping_max^2 (1 - m/m0)^2 below m0")                     \
  X(PKS_CFG_REAL, damping_manip_threshold, "damping_m0", 0.0, 10.0, PKS_CAP_NONE,                  \
    "m0, the manipulability below which damping starts")                                           \
  X(PKS_CFG_REAL, servo_cond_slowdown, "servo_cond_slowdown", 0.0, 1e6, PKS_CAP_NONE,              \
    "servo rules: condition number where the twist starts slowing (Servo 17; 0 off)")              \
  X(PKS_CFG_REAL, servo_cond_halt, "servo_cond_halt", 0.0, 1e6, PKS_CAP_NONE,                      \
    "servo rules: condition number where the twist halts (Servo 30; 0 off)")                       \
  X(PKS_CFG_REAL, servo_limit_margin_rad, "servo_limit_margin", 0.0, 10.0, PKS_CAP_NONE,           \
    "servo rules: halt when a joint this close to a limit moves toward it (Servo 0.1; 0 off)")     \
  /* Baselines */                                                                                  \
  X(PKS_CFG_REAL, damping, "damping", 0.0, 10.0, PKS_CAP_NONE,                                     \
    "lambda of PKS_ALGORITHM_DAMPED")                                                              \
  X(PKS_CFG_REAL, gradient_gain, "gradient_gain", 0.0, 100.0, PKS_CAP_NONE,                        \
    "k of PKS_ALGORITHM_GRADIENT_PROJECTION")                                                      \
  /* Operator model (PrediKCS, PrediKCT) */                                                        \
  X(PKS_CFG_REAL, op.noise_frac, "op_noise_frac", 0.0, 10.0, PKS_CAP_NONE,                         \
    "per-component sigma as a fraction of the command")                                            \
  X(PKS_CFG_REAL, op.min_speed, "op_min_speed", 0.0, 100.0, PKS_CAP_NONE,                          \
    "floor of the predicted command magnitude")                                                    \
  X(PKS_CFG_REAL, op.goal_dt_s, "goal_dt", 1e-3, 100.0, PKS_CAP_NONE,                              \
    "the twist is applied this long for goal inference (eq. 18), s")                               \
  X(PKS_CFG_REAL, op.line_noise, "line_noise", 0.0, 100.0, PKS_CAP_NONE,                           \
    "sigma of the line model")                                                                     \
  X(PKS_CFG_REAL, op.gamepad_approach_m, "gamepad_approach", 0.0, 10.0, PKS_CAP_NONE,              \
    "gamepad model: the pre-pose is this far back along the goal's x axis, m (0: none)")           \
  X(PKS_CFG_REAL, op.gamepad_switch_ratio, "gamepad_switch_ratio", 1.0, 1e6, PKS_CAP_NONE,         \
    "gamepad model: leave the mode when the other's time to go exceeds this multiple")             \
  /* PrediKCS (section 4) */                                                                       \
  X(PKS_CFG_REAL, predikcs.alpha, "alpha", 0.0, 100.0, PKS_CAP_NONE,                               \
    "nullspace gain (eq. 9)")                                                                      \
  X(PKS_CFG_REAL, predikcs.dt_s, "dt", 1e-3, 100.0, PKS_CAP_NONE,                                  \
    "rollout step, s")                                                                             \
  X(PKS_CFG_REAL, predikcs.horizon_s, "h", 0.0, 1000.0, PKS_CAP_NONE,                              \
    "h, the horizon, s")                                                                           \
  X(PKS_CFG_REAL, predikcs.window_s, "tau", 0.0, 1000.0, PKS_CAP_NONE,                             \
    "tau, the rolling window, s")                                                                  \
  X(PKS_CFG_REAL, predikcs.voo_uniform_prob, "w", 0.0, 1.0, PKS_CAP_NONE,                          \
    "w, probability of a uniform sample")                                                          \
  X(PKS_CFG_REAL, predikcs.gamma, "gamma", 0.0, 1.0, PKS_CAP_NONE,                                 \
    "discount (eq. 12)")                                                                           \
  X(PKS_CFG_REAL, predikcs.voo_sigma_frac, "voo_sigma_frac", 0.0, 10.0, PKS_CAP_NONE,              \
    "Gaussian variance as a fraction of the joint range")                                          \
  X(PKS_CFG_REAL, predikcs.align_threshold_rad, "align_threshold", 0.0, 100.0, PKS_CAP_NONE,       \
    "discard rule of eq. 13, rad")                                                                 \
  X(PKS_CFG_REAL, predikcs.best_hysteresis, "best_hysteresis", 0.0, 10.0, PKS_CAP_NONE,            \
    "not in the paper: the best arm is displaced only by this fraction better (0 off)")            \
  X(PKS_CFG_REAL, predikcs.best_confidence, "best_confidence", 0.0, 100.0, PKS_CAP_NONE,           \
    "not in the paper: ... and by this many standard errors of the difference (0 off)")            \
  X(PKS_CFG_REAL, predikcs.law_damping, "law_damping", 0.0, 10.0, PKS_CAP_NONE,                    \
    "not in the paper: constant lambda of the task part, fast path and rollouts (0 off)")          \
  X(PKS_CFG_REAL, predikcs.pull_speed_max_rad_s, "pull_speed_max", 0.0, 100.0, PKS_CAP_NONE,       \
    "not in the paper: cap on the nullspace pull's largest joint speed, rad/s (0 off)")            \
  X(PKS_CFG_REAL, predikcs.pull_accel_share, "pull_accel_share", 0.0, 1.0, PKS_CAP_NONE,           \
    "not in the paper: per-cycle change of the nullspace term, share of the accel box (0 off)")    \
  X(PKS_CFG_REAL, predikcs.law_angular_weight, "law_angular_weight", 1e-3, 100.0, PKS_CAP_NONE,    \
    "not in the paper: weight of the twist's angular rows in law_damping's solve (1 unweighted)")  \
  PKS_CONFIG_REWARD_ROWS(X, predikcs.reward, "reward_")                                            \
  /* PrediKCT (section 3) */                                                                       \
  X(PKS_CFG_REAL, predikct.window_s, "tree_window", 1e-3, 100.0, PKS_CAP_NONE,                     \
    "the tree's horizon, s")                                                                       \
  X(PKS_CFG_REAL, predikct.gamma, "tree_gamma", 0.0, 1.0, PKS_CAP_NONE,                            \
    "discount")                                                                                    \
  X(PKS_CFG_REAL, predikct.accel_limit_rad_s2, "tree_accel_limit", 1e-3, 1e4, PKS_CAP_NONE,        \
    "acceleration limit of the motion candidates, rad/s^2")                                        \
  PKS_CONFIG_REWARD_ROWS(X, predikct.reward, "tree_reward_")

#define PKS_CONFIG_RULES(X)                                                                        \
  X(c->plant_substep_s <= c->predikcs.dt_s,                                                        \
    "`plant_substep_s` <= `predikcs.dt_s` (a substep is at most a rollout step)")                   \
  X(c->predikcs.dt_s / c->plant_substep_s <= 1e6,                                                  \
    "`predikcs.dt_s / plant_substep_s` <= 1e6 (substeps per rollout step)")                         \
  X(c->predikct.window_s / c->plant_substep_s <= 1e6,                                              \
    "`predikct.window_s / plant_substep_s` <= 1e6 (substeps per PrediKCT tree)")                    \
  X((c->servo_cond_slowdown > 0.0) == (c->servo_cond_halt > 0.0),                                  \
    "`servo_cond_slowdown` and `servo_cond_halt` both 0 (off) or both above 0")                     \
  X(!(c->servo_cond_halt > 0.0) ||                                                                 \
        (c->servo_cond_slowdown >= 1.0 && c->servo_cond_slowdown < c->servo_cond_halt),            \
    "when on, 1 <= `servo_cond_slowdown` < `servo_cond_halt`")
/* clang-format on */

/* One row as data, for the programs that walk the table (fuzzer, study, documentation). */
typedef struct pks_config_field_t {
  int kind;           /* PKS_CFG_* */
  size_t offset;      /* offsetof(pks_config_t, field) */
  const char* field;  /* "predikcs.alpha" */
  const char* key;    /* "alpha" */
  double min, max;
  int cap;            /* PKS_CAP_* */
  const char* doc;
} pks_config_field_t;

#define PKS_CONFIG_FIELD_ROW(kind, field, key, min, max, cap, doc)                                 \
  {kind, offsetof(pks_config_t, field), #field, key, min, max, cap, doc},
/* static const pks_config_field_t rows[] = PKS_CONFIG_FIELDS_INIT; */
#define PKS_CONFIG_FIELDS_INIT {PKS_CONFIG_TABLE(PKS_CONFIG_FIELD_ROW)}

#endif /* PKS_CONFIG_TABLE_H */
