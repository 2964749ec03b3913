// SPDX-License-Identifier: MIT
// The controllers the study compares, behind one interface shaped like the C ABI's cycle
// (capi/include/predikcs.h): goals in, then per cycle joint state + twist + gripper event in,
// joint velocities out, with plain arrays.
//
// The core's controllers are reached through ONE file, src/core_adapter.cpp, so that moving to
// the C ABI is a local change there. The IK-target baseline (src/ik_target.cpp) uses Ceres and
// therefore lives here in tools/, never in core/ or capi/.
#pragma once

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "pks/pose.hpp"
#include "pks/robot_model.hpp"
#include "pks_study/scenario.hpp"
#include "predikcs.h"

namespace pks_study {

struct CycleIn {
  const double* q;       // 7 measured joint positions, rad
  const double* v;       // 7 measured joint velocities, rad/s
  const double* twist;   // vx vy vz (m/s) wx wy wz (rad/s), root frame
  double twist_time_s;   // when the twist was issued
  double now_s;
  bool gripper_event;    // a gripper command since the last cycle (resets the goal belief)
  std::int64_t budget_steps = -1;  // search units for this cycle; < 0: the configured budget
};

struct CycleStats {
  std::int64_t search_units = 0;
  std::uint32_t flags = 0;           // the core's output flags (pks/controller.hpp kFlag*)
  bool nullspace_scaled = false;     // the nullspace term was shortened to fit the limits
  bool has_target = false;           // PrediKCS: a nullspace target q* is in use
  double target[7] = {0, 0, 0, 0, 0, 0, 0};
  double task_scale = 1.0;           // share of the twist executed (core controllers)
  double manipulability = 0.0;       // at q (core controllers; 0 for the others)
};

// PKS_STUDY_TRACE_DIR (docs/study.md, "Tracing a trial"): when set, opens DIR/<name>.csv and
// writes its header, `lead` (the caller's first columns) then q, qdot, target, task_scale,
// manipulability and flags; when not, leaves *out closed. Throws std::runtime_error when the
// file cannot be written. pks-study and pks-replay write their traces with these two.
void open_trace(const std::string& name, const std::string& lead, std::ofstream* out);
// One row's columns after the caller's lead, and the line's end.
void trace_row(std::ostream& out, const double* q, const double* qdot, const CycleStats& st);

class TwistController {
 public:
  virtual ~TwistController() = default;
  // Goals of the goal-based operator model (root frame). Ignored by controllers without one.
  virtual void set_goals(const std::vector<pks::Pose>& goals) = 0;
  // One control cycle: writes 7 joint velocities.
  virtual void step(const CycleIn& in, double* qdot, CycleStats* stats) = 0;
};

// Everything a controller needs to be built: its spec, the robot, the control period and the
// default per-cycle search budget (a spec's budget_steps overrides it), and the seed.
struct ControllerSetup {
  ControllerSpec spec;
  const pks::RobotModel* robot = nullptr;
  double period_s = 0.1;
  std::int64_t budget_steps = 0;
  std::uint64_t seed = 1;
};

// Builds any kind listed by controller_kinds(). Throws std::runtime_error on a bad spec.
std::unique_ptr<TwistController> make_controller(const ControllerSetup& s);

// The two factories behind make_controller.
std::unique_ptr<TwistController> make_core_controller(const ControllerSetup& s);
std::unique_ptr<TwistController> make_ik_target_controller(const ControllerSetup& s);

// The keys of the C ABI's configuration table (capi/config/pks_config_table.h, docs/c-api.md
// "Parameters") a controller statement may override: every row's but period_s, which is the
// scenario's control period. For the predikct kind, reward_* set the tree_reward_* rows.
std::vector<std::string> config_table_keys();
// Sets the fields of *cfg that the spec's table keys name (seed_offset adds to cfg->seed; the
// study's other keys are skipped). Throws std::runtime_error on an unknown key or a non-integer
// count; ranges are pks_init's to check.
void apply_config(const ControllerSpec& spec, pks_config_t* cfg);

// The value of a spec parameter, or `def`.
double spec_param(const ControllerSpec& s, const std::string& key, double def);

}  // namespace pks_study
