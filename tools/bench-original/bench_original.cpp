// SPDX-License-Identifier: MIT
// The authors' PrediKCS search (hri-ironlab/ros-predikcs), its strongest build, measured on
// this machine: arms per second per core, as ../shared/notes/original-implementation.md
// measured it on its Xeon (docs/benchmarks.md, "The original measured on this machine").
// Built by tools/bench-original/run.sh against a checkout of their repository; none of their
// code is in ours.
//
// Each cycle does what their 10 Hz controller does for the search: the operator's twist to the
// user model, the best arm's joint velocities at the current state, the goal probabilities
// updated, then VooBandit::GenerateSamples from the state one period ahead, which re-scores the
// window and evaluates new arms (k rollouts each) until its 0.09 s budget is spent. The cycles
// run back to back for the given wall time, the Fetch held at the authors' start pose, the
// twist constant (vz = -0.1 m/s). An arm is one new sample of a cycle.
//
// Two defects of theirs would stop the run (../shared/notes/original-implementation.md): the
// bandit's `initialized` flag is never set before its first test, and the operator model's
// last-command norm is never assigned. Both are set here from outside, as their fixed code
// would; nothing else of theirs is changed.
//
// Usage: pks-bench-original URDF SECONDS   (pin it: taskset -c 1 ...)
// Prints: arms_per_s=<x> steps_per_s=<y> arms_per_cycle=<z> window=<n> rescoring_ms=<t>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <boost/enable_shared_from_this.hpp>
#include <boost/shared_ptr.hpp>
#include <kdl/frames.hpp>
#include <ros/ros.h>

#include "harness.hpp"

// Their classes' state, read and (for the two defects) set from here.
#define private public
#define protected public
#include "predikcs/search/reward_calculator.h"
#include "predikcs/search/voo_bandit.h"
#include "predikcs/states/config_sample.h"
#include "predikcs/states/motion_state.h"
#include "predikcs/states/robot_model.h"
#include "predikcs/user_models/goal_classifier_user_model.h"
#include "predikcs/user_models/user_model.h"
#undef protected
#undef private

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: pks-bench-original URDF SECONDS\n");
    return 2;
  }
  const double seconds = std::atof(argv[2]);
  // The notes' limits as the launch file gives them (-inf: a continuous joint).
  const double inf = std::numeric_limits<double>::infinity();
  const double lower[7] = {-1.6057, -1.22173, -inf, -2.25147, -inf, -2.18166, -inf};
  const double velocity[7] = {0.7, 0.7, 0.8, 0.8, 0.8, 1.3, 1.3};
  bench_original::set_fetch_parameters("/KCS_Controller/", "gripper_link", lower, velocity,
                                       bench_original::read_text("pks-bench-original", argv[1]));

  const double period = 0.1;  // their 10 Hz loop
  boost::shared_ptr<predikcs::VooSpec> spec(new predikcs::VooSpec);
  spec->uniform_sample_prob = 0.5;
  spec->tau = 30;
  spec->sample_rollouts = 7;
  spec->rollout_steps = 12;
  spec->delta_t = 1.0;
  spec->gamma = 0.95;
  spec->sampling_loop_rate = period;
  spec->sampling_time_limit = period - period / 10.0;
  spec->max_voronoi_samples = 10;

  boost::shared_ptr<predikcs::RobotModel> robot(new predikcs::RobotModel);
  bench_original::require_arm("pks-bench-original", *robot);
  boost::shared_ptr<predikcs::RewardCalculator> reward(new predikcs::RewardCalculator);
  reward->SetParameters(-50.0, 0.0, 5.0, -0.5);
  boost::shared_ptr<predikcs::GoalClassifierUserModel> user(
      new predikcs::GoalClassifierUserModel(1, spec->delta_t));
  user->SetRobotModel(robot);
  user->SetGoals({{0.48, 0.07, -0.25, -0.02, 0.67, -0.13, 0.73},
                  {0.05, -0.37, -0.27, -0.01, 0.63, 0.03, 0.77},
                  {0.25, 0.73, 0.38, 0.01, 0.03, 0.73, 0.69},
                  {0.45, -0.53, 0.18, 0.05, -0.09, -0.69, 0.71}});
  boost::shared_ptr<predikcs::VooBandit> bandit(new predikcs::VooBandit(spec, robot, reward));
  bandit->initialized = false;  // their defect: never set before its first test

  const std::vector<double> q = {0.0, -1.0, 0.0, 0.95, 0.0, 1.06, 0.0};  // their start pose
  const std::vector<double> zero(7, 0.0);
  const std::vector<double> twist = {0.0, 0.0, -0.1, 0.0, 0.0, 0.0};
  std::vector<double> qdot(7, 0.0);

  long long arms = 0, cycles = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double elapsed = 0.0;
  while (elapsed < seconds) {
    user->SetLastVelocityCommand(twist);
    user->last_velocity_command_norm_ = 0.1;  // their defect: never assigned (|twist| = 0.1)
    boost::shared_ptr<predikcs::MotionState> now(new predikcs::MotionState(q, zero, zero));
    now->CalculatePosition(robot);
    bandit->GetCurrentBestJointVelocities(now, twist, qdot);
    user->UpdateProbabilities(now, twist);
    boost::shared_ptr<predikcs::MotionState> next(
        new predikcs::MotionState(q, zero, qdot, period, robot, 0.0));
    bandit->GenerateSamples(next, user);
    arms += static_cast<long long>(bandit->samples[bandit->next_samples_timestep].size());
    ++cycles;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  long long window = 0;
  for (const auto& s : bandit->samples) window += static_cast<long long>(s.size());
  // What a cycle's re-scoring of that window costs (their UpdateBestConfig, the first part of
  // each GenerateSamples), against the cycle's 0.09 s: the median of five.
  std::vector<double> rescoring;
  for (int i = 0; i < 5; ++i) {
    boost::shared_ptr<predikcs::MotionState> now(new predikcs::MotionState(q, zero, zero));
    const auto a = std::chrono::steady_clock::now();
    bandit->UpdateBestConfig(now, user);
    rescoring.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(rescoring.begin(), rescoring.end());
  const double steps_per_arm = spec->sample_rollouts * bandit->total_rollout_steps;
  std::printf("arms_per_s=%.1f steps_per_s=%.0f arms_per_cycle=%.1f window=%lld "
              "rescoring_ms=%.2f (k=%d rollouts of %d steps, %lld cycles in %.2f s)\n",
              arms / elapsed, arms * steps_per_arm / elapsed,
              static_cast<double>(arms) / cycles, window, rescoring[2] * 1e3,
              spec->sample_rollouts, bandit->total_rollout_steps, cycles, elapsed);
  return 0;
}
