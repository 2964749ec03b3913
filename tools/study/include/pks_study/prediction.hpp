// SPDX-License-Identifier: MIT
// How well each operator model predicts what the operator commands next (docs/operator-models.md):
// a model is adopted because it predicts better, not because its controller scores better.
//
// The error, for one model, one window W and one evaluation instant t0: the model, having observed
// every command up to t0 (as the controller's observe() does), samples a rollout from the
// end-effector pose at t0 exactly as PrediKCS's rollouts do (a goal from the belief, then one
// sample_command per rollout step of dt, the command applied for dt with apply_twist); the
// operator's real commands over [t0, t0 + W] are integrated from the same pose the same way (each
// at its real timing, none in pauses). The error is eq. 22's pose distance, 2.67 |dp| + angle,
// between the two poses at t0 + W, averaged over `samples` rollouts (the expected error of one
// rollout) and then over the instants. Pure kinematics: no arm, no controller, so it measures the
// model and not how well a controller tracked it.
//
// The models are pks::OperatorModel itself (core/include/pks/operator_model.hpp), one definition.
// "zero" (the operator stops) is the reference every model must beat.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pks/params.hpp"
#include "pks/pose.hpp"

namespace pks_study {

// One step of the operator's stream: at t, the end-effector pose and the command in effect from t
// until the next step (zero in a pause). `observe`: the controller observes this step (it
// observes at its control instants only).
struct OperatorStep {
  double t = 0.0;
  pks::Pose pose;
  pks::Vec6 u = pks::Vec6::Zero();
  bool gripper_event = false;
  bool observe = true;
};

struct PredictionOptions {
  std::vector<double> windows_s = {1.0, 3.0};
  double every_s = 0.1;        // evaluation instants, from the first command on
  int samples = 8;             // rollouts per instant and model
  std::uint64_t seed = 1;
  pks::Params params;          // op_* and gamepad_* of the models; dt is the rollout step
};

// Sums over the instants (so that several streams add up): per model and window.
struct PredictionSums {
  std::vector<std::string> models = {"zero", "line", "goal", "gamepad"};
  std::vector<double> windows_s;
  std::vector<std::vector<double>> sum;  // [model][window], of the error (eq. 22 units)
  std::vector<std::vector<long>> n;      // [model][window], instants
  void add(const PredictionSums& o);
  double mean(size_t model, size_t window) const {
    return n[model][window] > 0 ? sum[model][window] / static_cast<double>(n[model][window]) : 0.0;
  }
};

PredictionSums empty_prediction_sums(const PredictionOptions& opt);

// The models on one stream (steps in time order) with these goals (at most 8; the goal and gamepad
// models without goals fall back to the line model, as in the controller).
PredictionSums evaluate_prediction(const std::vector<OperatorStep>& stream,
                                   const std::vector<pks::Pose>& goals,
                                   const PredictionOptions& opt);

// A markdown table (one row per model, one column per window) and CSV rows
// "label,model,window_s,mean_error,instants".
std::string prediction_table_md(const std::vector<std::string>& labels,
                                const std::vector<PredictionSums>& rows);
std::string prediction_csv(const std::vector<std::string>& labels,
                           const std::vector<PredictionSums>& rows);

}  // namespace pks_study
