// SPDX-License-Identifier: MIT
// The authors' PrediKCT (hri-ironlab/predikct) measured on this machine: milliseconds per
// decision, as ../shared/notes/original-implementation.md measured it on its Xeon
// (docs/benchmarks.md, "The original measured on this machine"). Built by
// tools/bench-original/run-kct.sh against a checkout of their repository; none of their code
// is in ours.
//
// One decision is what their driver's GetNewCommand times: the root MotionCandidateNode built
// at the current state (moved on by the average search time, as the driver does) and its
// ChooseMotionCandidate, which builds and scores the whole tree. The launch file's parameters
// (launch/fetch_line_model.launch: depth 4, branching 3 and 2, 30 primitives, window 0.7 s,
// gamma 0.9, weights -50 / -1 / 500 / -2), the Fetch held at the authors' start pose, the
// twist vz = -0.1 m/s. Their driver crashes at start (an unallocated message, the notes'
// defect); this harness does not use the driver, so nothing of theirs needs a fix.
//
// Usage: pks-bench-original-kct URDF DECISIONS   (pin it: taskset -c 1 ...)
// Prints: decision_ms_median=<x> decision_ms_p90=<y> decisions=<n>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <boost/enable_shared_from_this.hpp>
#include <boost/shared_ptr.hpp>
#include <boost/weak_ptr.hpp>
#include <ros/ros.h>

#include "harness.hpp"

#include "predikct/motion_candidate_node.h"
#include "predikct/motion_state.h"
#include "predikct/reward_calculator.h"
#include "predikct/robot_model.h"
#include "predikct/tree_node.h"
#include "predikct/user_model.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: pks-bench-original-kct URDF DECISIONS\n");
    return 2;
  }
  const int decisions = std::atoi(argv[2]);
  // The launch file's limits (lower ones as magnitudes, inf: a continuous joint).
  const double inf = std::numeric_limits<double>::infinity();
  const double lower[7] = {1.6057, 1.22173, inf, 2.25147, inf, 2.18166, inf};
  const double velocity[7] = {1.25, 1.45, 1.57, 1.52, 1.57, 2.26, 2.26};
  bench_original::set_fetch_parameters("/KCT_Controller/", "wrist_roll_link", lower, velocity,
                                       bench_original::read_text("pks-bench-original-kct", argv[1]));

  boost::shared_ptr<predikct::TreeSpec> spec(new predikct::TreeSpec);
  spec->tree_depth = 4;
  spec->user_model_type = 0;
  spec->motion_candidate_branching_factor = 3;
  spec->user_prediction_branching_factor = 2;
  spec->velocity_primitive_set_size = 30;
  spec->time_window = 0.7;
  spec->temporal_discount = 0.9;
  boost::shared_ptr<predikct::RobotModel> robot(new predikct::RobotModel);
  bench_original::require_arm("pks-bench-original-kct", *robot);
  boost::shared_ptr<predikct::UserModel> user(new predikct::UserModel);
  boost::shared_ptr<predikct::RewardCalculator> reward(new predikct::RewardCalculator);
  reward->SetParameters(-50.0, -1.0, 500.0, -2.0);

  std::vector<double> q = {0.0, -1.0, 0.0, 0.95, 0.0, 1.06, 0.0};  // their start pose
  std::vector<double> v(7, 0.0), qdot(7, 0.0), null_vector(7, 0.0);
  std::vector<double> window(10, 0.0);  // the driver's average of its last 10 search times
  double avg_search_time = 0.0;
  std::vector<double> ms;
  const int warmup = 20;
  for (int i = 0; i < warmup + decisions; ++i) {
    std::vector<double> twist = {0.0, 0.0, -0.1, 0.0, 0.0, 0.0};
    boost::shared_ptr<predikct::MotionState> state(new predikct::MotionState(
        &q, &v, &qdot, &null_vector, avg_search_time, robot, 0.0));
    const auto a = std::chrono::steady_clock::now();
    boost::shared_ptr<predikct::MotionCandidateNode> root(new predikct::MotionCandidateNode(
        boost::weak_ptr<predikct::TreeNode>(), robot, state, 1, spec, reward, user, &twist, false));
    root->ChooseMotionCandidate(&qdot, &null_vector);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    avg_search_time += (t - window[i % 10]) / 10.0;
    window[i % 10] = t;
    if (i >= warmup) ms.push_back(t * 1e3);
  }
  std::sort(ms.begin(), ms.end());
  std::printf("decision_ms_median=%.3f decision_ms_p90=%.3f decisions=%d\n", ms[ms.size() / 2],
              ms[ms.size() * 9 / 10], decisions);
  return 0;
}
