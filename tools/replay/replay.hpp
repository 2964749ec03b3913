// SPDX-License-Identifier: MIT
// Replay of real teleoperation recordings (docs/study.md, "Replay of real recordings"): the
// operator twists of a Fetch recording (../shared/data/fetch-teleop), at their recorded timing,
// through a controller and the simulated arm, from the recording's first joint state. The goals
// are unknown, so PrediKCS runs with the line operator model.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pks_study/controllers.hpp"
#include "pks_study/metrics.hpp"
#include "pks_study/prediction.hpp"

namespace pks_replay {

struct Recording {
  std::string name;              // file name without folder
  std::vector<double> t;         // s since the first message
  std::vector<pks_study::Vec7> q;
  std::vector<pks::Vec6> twist;
  double median_interval_s = 0.1;
};

// Reads a recording with pks_tools::rosbag::read_fetch_teleop. Throws std::runtime_error.
Recording load_recording(const std::string& path);

struct ReplayOptions {
  double accel_limit = 4.0;        // rad/s^2, the simulated arm (as the study)
  double record_hz = 20.0;         // metrics sampled as in the study (section 4.3.3)
  double fresh_s = 0.25;           // a twist older than this is no command (an operator pause)
  double idle_control_s = 0.1;     // zero-twist control steps this often during pauses
  double budget_steps_per_s = 130000.0;  // PrediKCS search: 13000 steps per 0.1 s, as the study
  double plant_substep_s = 0.001;
  std::uint64_t seed = 1;
};

struct ReplayResult {
  std::string recording, controller;
  pks_study::TrajectoryMetrics metrics;
  double duration_s = 0.0;
  int control_steps = 0;
  double max_joint_gap = 0.0;  // largest |q_sim - q_recorded| at the record ticks (rad)
};

// The recording through one controller. The controller's spec is used as given, except that a
// core PrediKCS kind gets op_model = line unless the spec sets op_model.
ReplayResult replay(const Recording& rec, const pks_study::ControllerSpec& spec,
                    const ReplayOptions& opt);
// The real robot's own trajectory, measured the same way (joint states at the record ticks).
ReplayResult measure_recorded(const Recording& rec, const ReplayOptions& opt);

// The operator's stream for the prediction measure (pks_study/prediction.hpp): one step per
// message (pose = FK of the recorded joint state, tip gripper_link, the twist observed as the
// controller observes every message), and a zero step opt.fresh_s after a message that is
// followed by a pause.
std::vector<pks_study::OperatorStep> operator_stream(const Recording& rec, const ReplayOptions& opt);
// Goals in hindsight (the recordings carry none): the end-effector pose where the operator paused
// for at least pause_s, and the last one; poses within 0.05 m and 0.1 rad of a kept one merged;
// the longest pauses first, at most max_goals. The same goals for the goal and gamepad models.
std::vector<pks::Pose> hindsight_goals(const Recording& rec, double pause_s, int max_goals);

}  // namespace pks_replay
