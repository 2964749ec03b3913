// SPDX-License-Identifier: MIT
// Offline tuning of PrediKCS's reward weights (docs/tuning.md). Tool code: it allocates, throws
// and links Ceres, none of which reaches core/ or capi/.
//
// The method, in short: run the study's closed loop (simulated operator, kinematic Fetch, core
// PrediKCS) on training scenarios; at sampled control cycles ("decisions") fork the simulation
// for many candidate nullspace targets ("arms"), and for each arm record
//   - the reward's per-term discounted sums over fresh rollouts of the controller's own model
//     (eqs. 11-17 with w = 1 per term: distance, manipulability, joint limits for several zones),
//   - the outcome that actually followed when that arm is followed in closed loop with the
//     simulated operator for outcome_s seconds: its Local Error and High Error Actions;
// then fit, with Ceres and a Huber loss, the weights for which the reward predicts the negated
// outcome (a free offset per decision: only the ranking within a decision matters), with the
// distance weight fixed at -50 (argmax is scale-free). Rounds: re-collect with the new weights
// (the chosen arms and so the states visited change), pool, refit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pks_study/scenario.hpp"

namespace pks_tune {

struct Weights {
  double distance = -50.0;
  double manipulability = 5.0;
  double joint_limit = -0.5;
  double limit_zone = 0.1;
};

struct TuneOptions {
  std::vector<std::string> train;    // training scenario files
  std::vector<std::string> heldout;  // held-out scenario files
  std::string out;                   // output directory
  std::string weights_in;            // evaluate these weights only (no training)
  std::uint64_t seed = 1;
  int rounds = 3;
  int participants = 3;      // per training scenario
  int jobs = 2;
  bool quick = false;
  bool progress = true;
  double max_time_s = 240.0; // each training run (one attempt) is cut after this much simulated
                             // time, or ends at the scenario's portion timeout
  int decision_every = 10;   // control cycles between decisions
  int arms = 16;             // candidate arms per decision
  int rollouts = 16;         // rollouts per arm for the features
  double outcome_s = 3.0;    // closed-loop time an arm is followed for its outcome
  double hea_cost = 1.0;     // a High Error Action costs this many threshold^2 in the outcome
  std::vector<double> zones = {0.05, 0.1, 0.2, 0.3};  // limit-zone candidates (rad)
  std::int64_t budget_steps = -1;  // < 0: the scenario's
  int heldout_participants = -1;   // < 0: the scenario's
  double heldout_timeout_s = -1.0; // < 0: the scenario's portion timeout
  std::string date;                // ISO date for the file; empty: SOURCE_DATE_EPOCH or now
};

// --quick: seconds, not minutes (the tests' mode): a short cut of each run, a small search
// budget, few arms, one participant, two rounds.
inline void set_quick(TuneOptions* o) {
  o->quick = true;
  o->rounds = 2;
  o->participants = 1;
  o->max_time_s = 8.0;
  o->decision_every = 10;
  o->arms = 6;
  o->rollouts = 4;
  o->outcome_s = 2.0;
  o->budget_steps = 300;
  if (o->heldout_participants < 0) o->heldout_participants = 1;
  o->heldout_timeout_s = 10.0;
}

// One fit's summary (a round, one limit zone).
struct FitResult {
  double zone = 0.1;
  Weights w;
  double cost = 0.0;          // final robust cost (Huber), scaled units
  double gamma[3] = {0, 0, 0};  // outcome ~ b_d + gamma . features (scaled back)
  double spearman = 0.0;      // mean within-decision rank correlation, -reward vs outcome
  bool usable = false;        // gamma[0] > 0: the distance term predicts the outcome
};

struct RoundReport {
  int round = 0;
  Weights used;               // the weights the closed loop ran with
  int runs = 0, decisions = 0, samples = 0;
  int failures = 0;               // training runs that hit the portion timeout
  double base_local_error = 0.0;  // mean per training run (cut at max_time_s)
  double base_hea = 0.0;          // mean per training run, at the round-1 threshold
  double regret_paper = 0.0;      // mean outcome of the best arm by the paper's weights minus
  double regret_used = 0.0;       //   the best outcome, same for the weights used, and for the
  double regret_fit = 0.0;        //   new fit (this round's decisions, in sample)
  std::vector<FitResult> fits;    // one per zone, on the pooled data
  int chosen = 0;                 // index into fits
  double wall_s = 0.0;
};

struct HeldoutStat {
  double mean = 0.0, lo = 0.0, hi = 0.0;  // 95% bootstrap CI of the mean
};

struct HeldoutReport {
  std::string scenario;
  int trials = 0;  // per controller
  HeldoutStat le_paper, le_tuned, hea_paper, hea_tuned, path_paper, path_tuned;
  HeldoutStat le_change, hea_change, path_change;  // relative (tuned / paper - 1), paired
  int failures_paper = 0, failures_tuned = 0;
  double hea_threshold = 0.0;
  double wall_s = 0.0;
};

struct TuneResult {
  double hea_threshold = 0.0;  // training, from round 1 (the paper's weights)
  std::vector<RoundReport> rounds;
  Weights final;
  int selected_round = 0;  // the round whose weights were returned (1: the paper's)
  std::vector<HeldoutReport> heldout;  // per scenario, then the pooled one last
  double wall_s = 0.0;
};

// The whole program: training (unless weights_in), held-out comparison, files into opt.out:
// weights.txt, predikcs_reward_tuned.h, training.json, report.json (held-out), heldout-*/.
TuneResult run_tune(const TuneOptions& opt);

// The weights file (docs/tuning.md): "pks-reward 1", KEY VALUE lines, '#' comments.
std::string format_weights(const Weights& w, const std::vector<std::string>& comments);
Weights parse_weights(const std::string& text, const std::string& what);  // throws
std::string format_header(const Weights& w, const std::vector<std::string>& comments);
// x rounded to `digits` significant decimal digits (what the files hold exactly).
double round_sig(double x, int digits);

}  // namespace pks_tune
