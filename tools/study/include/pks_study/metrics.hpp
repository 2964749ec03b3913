// SPDX-License-Identifier: MIT
// The study's measures, exactly as the paper's section 4.3.3 defines them, on recorded
// trajectories (joint states and operator commands sampled at the record rate):
//   Path Distance   sum of eq. 22 pose distances between consecutive end-effector poses;
//   Joint Distance  sum over consecutive samples and all joints of |dq| (continuous joints
//                   wrapped), rad;
//   Local Error     sum of squared eq. 22 distances between the pose reached and the ideal pose:
//                   the previous recorded pose moved by the operator's last twist over the time
//                   between the two samples;
//   High Error Actions  actions whose eq. 22 error is above the 95th percentile of the errors of
//                   all actions of all controllers (hea_threshold, then count_above).
// An action is the step from one sample to the next. Idle steps (no command and the robot
// stationary) are ignored: they count as no action.
#pragma once

#include <array>
#include <vector>

#include "pks/pose.hpp"
#include "pks/robot_model.hpp"

namespace pks_study {

using Vec7 = pks::VecN<7>;

// One recorded sample: the time, the joint state, and the operator's command in effect then.
struct Sample {
  double t = 0.0;
  Vec7 q = Vec7::Zero();
  pks::Vec6 u = pks::Vec6::Zero();
};

struct TrajectoryMetrics {
  double path = 0.0;
  double joint = 0.0;
  double local_error = 0.0;
  std::vector<double> errors;  // eq. 22 error of every action, in order
  int idle = 0;                // steps ignored as idle
};

// Joint change below this (rad, every joint) counts as stationary.
constexpr double kStationaryRad = 1e-9;

// The measures of one trajectory given the end-effector pose of every sample (root frame).
// types: the joints' types (continuous joints wrapped in Joint Distance).
TrajectoryMetrics measure_poses(const std::vector<Sample>& s, const std::vector<pks::Pose>& poses,
                                const pks::JointType* types);
// The same, with poses from the robot's forward kinematics.
TrajectoryMetrics measure(const std::vector<Sample>& s, const pks::RobotModel& robot);

// The p-th percentile (p in [0, 100]) with linear interpolation between order statistics
// (numpy's default): x sorted ascending, rank (n - 1) p / 100. Requires a non-empty x.
double percentile(std::vector<double> x, double p);
// The High Error Actions threshold: the 95th percentile of all the errors given.
double hea_threshold(const std::vector<const std::vector<double>*>& all_errors);
// Number of errors strictly above the threshold.
int count_above(const std::vector<double>& errors, double threshold);

// Mean squared error in each of `bins` equal consecutive parts of the actions (Fig. 6: every 5%
// of the trajectory). A part with no action (fewer actions than bins) repeats the nearest one.
std::vector<double> binned_squared_error(const std::vector<double>& errors, int bins);

}  // namespace pks_study
