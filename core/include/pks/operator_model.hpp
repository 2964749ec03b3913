// SPDX-License-Identifier: MIT
// Operator models p(u | s) behind one small interface (sections 3.1.2 and 4.2):
//   kGoal  goal inference by softmax of the distance decrease (eqs. 18-20), belief reset on a
//          gripper event, goal-directed sampled commands scaled to the last command's magnitude;
//   kLine  the operator keeps the current twist, with per-component noise, linear and angular
//          parts rescaled to the current norms (for when no goals are known).
// State is small and fixed-size (MaxGoals goals); all randomness comes from the caller's Rng.
#pragma once

#include <cmath>

#include "pks/params.hpp"
#include "pks/pose.hpp"
#include "pks/math.hpp"
#include "pks/rng.hpp"

namespace pks {

template <int MaxGoals>
class OperatorModel {
 public:
  void configure(const Params& p) {
    kind_ = p.op_model;
    noise_frac_ = p.op_noise_frac;
    min_speed_ = p.op_min_speed;
    goal_dt_ = p.goal_dt;
    line_noise_ = p.line_noise;
  }

  // Goals ------------------------------------------------------------------------------------
  // Returns false (and changes nothing) when n exceeds MaxGoals.
  bool set_goals(const Pose* goals, int n) {
    if (n < 0 || n > MaxGoals) return false;
    for (int i = 0; i < n; ++i) goals_[i] = goals[i];  // bound: MaxGoals
    n_goals_ = n;
    reset_belief();
    return true;
  }
  int goal_count() const { return n_goals_; }
  const Pose& goal(int i) const { return goals_[i]; }
  // Uniform belief (a gripper event does this: section 4.3).
  void reset_belief() {
    for (int i = 0; i < MaxGoals; ++i) log_l_[i] = 0.0;  // bound: MaxGoals
    normalize();
  }
  // p(phi | xi_t), eq. 20.
  double goal_probability(int i) const { return prob_[i]; }
  // Whether sampled commands are goal-directed (goal model with at least one goal).
  bool uses_goals() const { return kind_ == OperatorModelKind::kGoal && n_goals_ > 0; }

  // Observes one state-action pair: accumulates eq. 19 in the log domain and remembers the
  // magnitude of the last non-zero command (the quantity the original never assigned).
  // Cost: MaxGoals pose distances plus one exp per goal.
  void observe(const Pose& ee, const Vec6& u) {
    const double mag = u.norm();
    if (mag > 0.0) {
      last_speed_ = mag;
      last_twist_ = u;
    }
    if (!(mag > 0.0) || n_goals_ == 0) return;  // a zero twist carries no information on goals
    const Pose after = apply_twist(ee, u, goal_dt_);
    double r[MaxGoals];
    double rmax = -1e300;
    for (int i = 0; i < n_goals_; ++i) {  // bound: MaxGoals
      // R_H = dist(s, phi) - dist(T(s, u, dt), phi)  (section 4.2.1)
      r[i] = pose_sq_distance(ee, goals_[i]) - pose_sq_distance(after, goals_[i]);
      rmax = r[i] > rmax ? r[i] : rmax;
    }
    double z = 0.0;
    for (int i = 0; i < n_goals_; ++i) z += math::exp(r[i] - rmax);  // bound: MaxGoals
    const double log_z = rmax + math::log(z);
    for (int i = 0; i < n_goals_; ++i) log_l_[i] += r[i] - log_z;  // log of eq. 18, into eq. 19
    normalize();
  }

  double last_speed() const { return last_speed_; }
  // What sample_command() uses for the goal model: the noise fraction and the speed commands
  // are scaled to (the rollout lanes of PrediKCS compute the same command side by side).
  double noise_frac() const { return noise_frac_; }
  double command_speed() const { return last_speed_ > min_speed_ ? last_speed_ : min_speed_; }
  const Vec6& last_twist() const { return last_twist_; }

  // Draws the goal a rollout will follow (inverse transform sampling of eq. 20). Returns -1 when
  // the model has no goals.
  int sample_goal(Rng* rng) const {
    if (!uses_goals()) return -1;
    const double x = rng->uniform();
    double c = 0.0;
    for (int i = 0; i < n_goals_; ++i) {  // bound: MaxGoals
      c += prob_[i];
      if (x < c) return i;
    }
    return n_goals_ - 1;
  }

  // Samples a command at end-effector pose `ee` (section 4.2.2 for the goal model). `goal` is
  // the rollout's goal from sample_goal() (ignored by the line model). `current` is the
  // operator's current twist (used by the line model; the goal model uses only its magnitude).
  // Cost: one rotation log and 6 normals.
  Vec6 sample_command(const Pose& ee, int goal, Rng* rng) const {
    Vec6 u;
    if (uses_goals() && goal >= 0) {
      const Vec6 ustar = twist_toward(ee, goals_[goal]);
      for (int i = 0; i < 6; ++i)  // bound: 6 components
        u(i) = ustar(i) + noise_frac_ * std::fabs(ustar(i)) * rng->normal();
      const double n = u.norm();
      const double speed = command_speed();
      if (n > 0.0) u *= speed / n;
      return u;
    }
    // Line model: keep the current twist, N(0, line_noise) per component, then rescale the
    // linear and angular parts to the current norms.
    for (int i = 0; i < 6; ++i) u(i) = last_twist_(i) + line_noise_ * rng->normal();  // bound: 6
    const double nv = last_twist_.template head<3>().norm();
    const double nw = last_twist_.template tail<3>().norm();
    const double uv = u.template head<3>().norm();
    const double uw = u.template tail<3>().norm();
    u.template head<3>() *= uv > 0.0 ? nv / uv : 0.0;
    u.template tail<3>() *= uw > 0.0 ? nw / uw : 0.0;
    return u;
  }

  // Forgets commands and magnitudes (not goals); used at init and reset.
  void reset_commands() {
    last_speed_ = 0.0;
    last_twist_.setZero();
  }

 private:
  void normalize() {
    if (n_goals_ == 0) return;
    double m = -1e300;
    for (int i = 0; i < n_goals_; ++i) m = log_l_[i] > m ? log_l_[i] : m;  // bound: MaxGoals
    double z = 0.0;
    for (int i = 0; i < n_goals_; ++i) {  // bound: MaxGoals
      // Keep the log-likelihoods bounded: only differences matter, and a long trajectory would
      // otherwise drift toward -inf.
      log_l_[i] -= m;
      if (log_l_[i] < -700.0) log_l_[i] = -700.0;
      prob_[i] = math::exp(log_l_[i]);
      z += prob_[i];
    }
    for (int i = 0; i < n_goals_; ++i) prob_[i] /= z;  // bound: MaxGoals
  }

  OperatorModelKind kind_ = OperatorModelKind::kGoal;
  double noise_frac_ = 0.1, min_speed_ = 0.0, goal_dt_ = 1.0, line_noise_ = 0.1;
  Pose goals_[MaxGoals];
  int n_goals_ = 0;
  double log_l_[MaxGoals] = {};
  double prob_[MaxGoals] = {};
  double last_speed_ = 0.0;
  Vec6 last_twist_ = Vec6::Zero();
};

}  // namespace pks
