// SPDX-License-Identifier: MIT
// The simulated study: a kinematic Fetch arm (the URDF's position and velocity limits plus the
// scenario's acceleration limit, pks::plant_step_closed at the plant rate), a simulated
// operator, and a controller, run task by task (section 4.3.1's rules: a portion over the
// timeout fails the attempt, the arm is reset, two failures end the task).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pks_study/ik.hpp"
#include "pks_study/metrics.hpp"
#include "pks_study/prediction.hpp"
#include "pks_study/operator.hpp"
#include "pks_study/scenario.hpp"

namespace pks_study {

struct AttemptResult {
  bool success = false;
  double duration_s = 0.0;
  std::string failed_portion;  // when !success
  std::vector<Sample> samples;  // at the record rate
  std::vector<std::string> phase;  // the operator's phase at each sample (for traces)
  int detours = 0;
  int mode_switches = 0;
  std::int64_t search_units = 0;
  int cycles = 0;            // control cycles
  int scaled_cycles = 0;     // ... whose nullspace term was shortened to fit the limits
  int target_switches = 0;   // PrediKCS: cycles whose target differs from the previous one's
};

struct TrialResult {
  int participant = 0;
  int task = 0;
  int controller = 0;
  bool success = false;  // one of the attempts succeeded
  int failures = 0;      // failed attempts
  double time_s = 0.0;   // the analysed trajectory's duration (both attempts if both failed)
  TrajectoryMetrics metrics;  // of the analysed trajectory (section 4.3.1: the successful
                              // attempt, or both failed ones concatenated)
  int detours = 0, mode_switches = 0;
  std::int64_t search_units = 0;
  int cycles = 0, scaled_cycles = 0, target_switches = 0;
  // FNV-1a (64 bits) of the bit patterns of every recorded sample (t, q, u) of every attempt,
  // in order: any change of a trajectory, down to its last bit, changes it (the golden test,
  // tests/study/study_golden.py). trials.csv's column trajectory.
  std::uint64_t trajectory = 0xcbf29ce484222325ULL;
  double wall_s = 0.0;
  // --prediction: the operator models' prediction error on the analysed trajectory's operator
  // stream (pks_study/prediction.hpp); empty otherwise.
  PredictionSums prediction;
};

// Seeds: the operator's noise and the controller's generator depend on (seed, participant,
// task, attempt) only, so every controller meets the same person with the same noise stream.
AttemptResult run_attempt(const Scenario& sc, const OperatorParams& op, int task,
                          const ControllerSpec& spec, std::uint64_t seed, int participant,
                          int attempt);
TrialResult run_trial(const Scenario& sc, const OperatorParams& op, int task, int controller,
                      std::uint64_t seed, int participant,
                      const PredictionOptions* prediction = nullptr);

struct StudyOptions {
  int participants = -1;  // -1: the scenario's
  std::uint64_t seed = 1;
  int jobs = 2;
  bool progress = true;
  // --prediction: measure the operator models on every trial's operator stream and write
  // prediction.md / prediction.csv (docs/operator-models.md). Does not change any trajectory.
  bool prediction = false;
  PredictionOptions prediction_options;
};

struct StudyResult {
  std::vector<OperatorParams> operators;
  std::vector<TrialResult> trials;  // ordered by participant, task, controller
  std::vector<Reachability> reach;
  double hea_threshold = 0.0;
  std::vector<int> hea;  // per trial
  double wall_s = 0.0;
};

// Every pose the tasks and goals use, through check_reachable (16 starts, the first at the
// scenario's start pose). Throws ScenarioError when one is unreachable (error > 1e-6).
std::vector<Reachability> check_scenario_reachable(const Scenario& sc, bool throw_if_unreachable);

StudyResult run_study(const Scenario& sc, const StudyOptions& opt);

// Writes trials.csv, bins.csv, operators.csv, reachability.csv and run.json into dir.
void write_study(const Scenario& sc, const StudyOptions& opt, const StudyResult& r,
                 const std::string& dir);

}  // namespace pks_study
