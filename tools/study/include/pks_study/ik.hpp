// SPDX-License-Identifier: MIT
// Inverse kinematics by nonlinear least squares (Ceres, Levenberg-Marquardt), for two uses:
//   - the reachability check of every pose a scenario uses (random restarts, pose terms only);
//   - the IK-target baseline controller (pose + manipulability + smoothness terms).
// Residuals: 2.67 (p(q) - p*) and log(R(q) R*^T) (the eq. 22 weighting, squared), optionally
// w_manip (m_ref - m(q)) with m the Yoshikawa manipulability and w_smooth (q - q_ref) per joint;
// bounded joints are parameter bounds. Tool code: allocates; thread-safe (no shared state).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pks/pose.hpp"
#include "pks/robot_model.hpp"
#include "pks_study/metrics.hpp"

namespace pks_study {

struct IkOptions {
  double w_pos = pks::kPoseDistanceLinearWeight;  // on metres
  double w_rot = 1.0;                             // on radians
  double w_manip = 0.0;
  double manip_ref = 0.12;
  double w_smooth = 0.0;
  int max_iterations = 100;
};

struct IkResult {
  Vec7 q = Vec7::Zero();
  double error = 0.0;  // eq. 22 distance between the pose reached and the target
  int iterations = 0;
};

// One solve from q_seed (clamped into the bounds); q_ref is the smoothness term's reference.
IkResult solve_ik(const pks::RobotModel& robot, const pks::Pose& target, const Vec7& q_seed,
                  const Vec7& q_ref, const IkOptions& opt);

struct Reachability {
  std::string name;
  double error = 0.0;  // best eq. 22 distance over the restarts
  Vec7 q = Vec7::Zero();
  int starts = 0;
};

// Pose terms only, from q_first and then `starts - 1` random configurations within the limits
// (seeded). Reachable when error is below the tolerance the caller chooses (the study: 1e-6).
Reachability check_reachable(const pks::RobotModel& robot, const std::string& name,
                             const pks::Pose& target, const Vec7& q_first, int starts,
                             std::uint64_t seed);

}  // namespace pks_study
