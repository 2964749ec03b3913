// SPDX-License-Identifier: MIT
// Operator models p(u | s) behind one small interface (sections 3.1.2 and 4.2):
//   kGoal  goal inference by softmax of the distance decrease (eqs. 18-20), belief reset on a
//          gripper event, goal-directed sampled commands scaled to the last command's magnitude;
//   kLine  the operator keeps the current twist, with per-component noise, linear and angular
//          parts rescaled to the current norms (for when no goals are known);
//   kGamepad  a gamepad operator (docs/algorithms.md, "The gamepad operator model"): one mode at a
//          time (linear or angular), toward a pre-pose backed off along the goal's approach axis
//          before the goal itself, at the speed last used in that mode; goal inference as eqs.
//          18-20 with the distance to each goal's current waypoint.
// State is small and fixed-size (MaxGoals goals); all randomness comes from the caller's Rng.
#pragma once

#include <cmath>

#include "pks/params.hpp"
#include "pks/pose.hpp"
#include "pks/math.hpp"
#include "pks/rng.hpp"

namespace pks {

// The goal model's command (section 4.2.2): the twist u* toward the goal, each component with
// noise in proportion to its size, u_i = u*_i + noise_frac |u*_i| n_i (n_i standard normals, in
// the order drawn), then rescaled to `speed` (a zero twist is kept). T a double or a lanes::V:
// the one definition for OperatorModel::sample_command and the rollout lanes. Eigen's bits for
// the norm (summed by halves). Cost: one sqrt, one division, ~30 flops.
template <class T>
inline void goal_model_command(const T* ustar, const T* normal, double noise_frac, double speed,
                               T* u) {
  T sq[6];
#pragma GCC unroll 6
  for (int i = 0; i < 6; ++i) {  // bound: 6 components
    u[i] = ustar[i] + noise_frac * lanes::vabs(ustar[i]) * normal[i];
    sq[i] = u[i] * u[i];
  }
  const T n = lanes::vsqrt(lanes::Halves<0, 6>::of(sq));
  const auto pos = n > 0.0;
  const T scale = speed / n;
#pragma GCC unroll 6
  for (int i = 0; i < 6; ++i) u[i] = lanes::select(pos, u[i] * scale, u[i]);  // bound: 6
}

template <int MaxGoals>
class OperatorModel {
 public:
  void configure(const Params& p) {
    kind_ = p.op_model;
    noise_frac_ = p.op_noise_frac;
    min_speed_ = p.op_min_speed;
    goal_dt_ = p.goal_dt;
    line_noise_ = p.line_noise;
    approach_m_ = p.gamepad_approach_m;
    switch_ratio_ = p.gamepad_switch_ratio;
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
  // Whether sampled commands are goal-directed (goal or gamepad model with at least one goal).
  bool uses_goals() const {
    return (kind_ == OperatorModelKind::kGoal || kind_ == OperatorModelKind::kGamepad) &&
           n_goals_ > 0;
  }
  // Whether the rollout lanes (pks/rollout_lanes.hpp, which implement the goal model's commands
  // only) compute what sample_command() would: the goal model with at least one goal.
  bool lanes_compatible() const { return kind_ == OperatorModelKind::kGoal && n_goals_ > 0; }
  OperatorModelKind kind() const { return kind_; }

  // Observes one state-action pair: accumulates eq. 19 in the log domain and remembers the
  // magnitude of the last non-zero command (the quantity the original never assigned).
  // Cost: MaxGoals pose distances plus one exp per goal.
  // The gamepad model also remembers the linear and the angular magnitudes apart and the mode of
  // the last command, and measures R_H toward each goal's
  // current waypoint (gamepad_waypoint) instead of the goal.
  void observe(const Pose& ee, const Vec6& u) {
    const double mag = u.norm();
    if (mag > 0.0) {
      last_speed_ = mag;
      last_twist_ = u;
      const double nv = u.template head<3>().norm(), nw = u.template tail<3>().norm();
      if (nv > 0.0) last_lin_speed_ = nv;
      if (nw > 0.0) last_ang_speed_ = nw;
      // A mixed twist (not a gamepad's) counts as its larger part by eq. 22's weights.
      last_mode_ = kPoseDistanceLinearWeight * nv >= kPoseDistanceAngularWeight * nw ? kModeLinear
                                                                                    : kModeAngular;
    }
    if (!(mag > 0.0) || n_goals_ == 0) return;  // a zero twist carries no information on goals
    const Pose after = apply_twist(ee, u, goal_dt_);
    const bool gamepad = kind_ == OperatorModelKind::kGamepad;
    double r[MaxGoals];
    double rmax = -1e300;
    for (int i = 0; i < n_goals_; ++i) {  // bound: MaxGoals
      // R_H = dist(s, phi) - dist(T(s, u, dt), phi)  (section 4.2.1); the gamepad model's phi is
      // the goal's waypoint as seen from s (the pre-pose until s is on the approach).
      // (The goal read in place, and of a pre-pose only its position made: no pose copied.)
      const Pose& g = goals_[i];
      if (!gamepad || gamepad_aims_at_goal(ee, g)) {
        r[i] = pose_sq_distance(ee, g) - pose_sq_distance(after, g);
      } else {
        const Vec3 w_p = gamepad_prepose_position(g);
        r[i] = pose_sq_distance(ee, w_p, g.R) - pose_sq_distance(after, w_p, g.R);
      }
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

  // The gamepad model's speeds: the magnitude last used in each mode; a mode not used yet takes
  // the other's converted by eq. 22's weights (2.67 rad per m), and both are floored at
  // op_min_speed (0 when nothing was commanded yet).
  double lin_speed() const {
    const double v = last_lin_speed_ > 0.0 ? last_lin_speed_
                                           : last_ang_speed_ * (kPoseDistanceAngularWeight /
                                                                kPoseDistanceLinearWeight);
    return v > min_speed_ ? v : min_speed_;
  }
  double ang_speed() const {
    const double w = last_ang_speed_ > 0.0 ? last_ang_speed_
                                           : last_lin_speed_ * (kPoseDistanceLinearWeight /
                                                                kPoseDistanceAngularWeight);
    return w > min_speed_ ? w : min_speed_;
  }
  // 0 linear, 1 angular, -1 before any command: the mode of the last observed command.
  int last_mode() const { return last_mode_; }

  // The gamepad model's waypoint for goal i seen from `ee`: the goal itself when `ee` is inside
  // the approach cone (behind the goal along its approach axis a = R_goal x, at most
  // kApproachConeTan off that axis per metre back), else the pre-pose p_goal - approach_m a with
  // the goal's orientation. approach_m = 0: always the goal. Cost: ~20 flops.
  Pose gamepad_waypoint(const Pose& ee, int i) const {
    const Pose& g = goals_[i];
    return gamepad_aims_at_goal(ee, g) ? g : gamepad_prepose(g);
  }
  // gamepad_waypoint's two cases: true when the waypoint is the goal g itself (no approach, or
  // `ee` inside the cone); else the pre-pose.
  bool gamepad_aims_at_goal(const Pose& ee, const Pose& g) const {
    if (!(approach_m_ > 0.0)) return true;
    const Vec3 a = g.R.col(0);
    const Vec3 d = ee.p - g.p;
    const double back = -d.dot(a);                   // metres behind the goal along a
    const double off = (d + back * a).norm();        // metres off the approach axis
    return back > 0.0 && off <= kApproachConeTan * back;
  }
  Pose gamepad_prepose(const Pose& g) const {
    Pose w = g;
    w.p = gamepad_prepose_position(g);
    return w;
  }
  // The pre-pose's position (its orientation is the goal's).
  Vec3 gamepad_prepose_position(const Pose& g) const { return g.p - approach_m_ * g.R.col(0); }

  // The gamepad model's mode at `ee` toward waypoint `w`: each mode's time to go is its error
  // over its speed; the operator keeps the mode of its last command until the other's time to go
  // exceeds gamepad_switch_ratio times its own (ratio 1: the larger time to go), and a mode with
  // nothing left to do (below kReachedLin_m / kReachedAng_rad) gives way. Returns -1 when both
  // are reached (the operator stops).
  int gamepad_mode(const Pose& ee, const Pose& w, Vec6* ustar) const {
    *ustar = twist_toward(ee, w);
    const double ep = ustar->template head<3>().norm(), ea = ustar->template tail<3>().norm();
    const bool need_p = ep > kReachedLin_m, need_a = ea > kReachedAng_rad;
    if (!need_p && !need_a) return -1;
    if (!need_p) return kModeAngular;
    if (!need_a) return kModeLinear;
    const double vs = lin_speed(), ws = ang_speed();
    const double tp = vs > 0.0 ? ep / vs : ep, ta = ws > 0.0 ? ea / ws : ea;
    if (last_mode_ == kModeLinear) return ta > switch_ratio_ * tp ? kModeAngular : kModeLinear;
    if (last_mode_ == kModeAngular) return tp > switch_ratio_ * ta ? kModeLinear : kModeAngular;
    return tp >= ta ? kModeLinear : kModeAngular;
  }

  // Samples a command at end-effector pose `ee` (section 4.2.2 for the goal model). `goal` is
  // the rollout's goal from sample_goal() (ignored by the line model). `current` is the
  // operator's current twist (used by the line model; the goal model uses only its magnitude).
  // Cost: one rotation log and 6 normals (gamepad: one rotation log, 3 normals).
  Vec6 sample_command(const Pose& ee, int goal, Rng* rng) const {
    Vec6 u;
    if (kind_ == OperatorModelKind::kGamepad && uses_goals() && goal >= 0) {
      // One mode toward the waypoint, the goal model's noise on its three components, at the
      // mode's speed but no further than the waypoint in goal_dt (the operator lets go there).
      Vec6 ustar;
      const int m = gamepad_mode(ee, gamepad_waypoint(ee, goal), &ustar);
      u.setZero();
      if (m < 0) return u;
      const int off = m == kModeLinear ? 0 : 3;
      double n = 0.0, e = 0.0;
      for (int i = off; i < off + 3; ++i) {  // bound: 3 components
        u(i) = ustar(i) + noise_frac_ * std::fabs(ustar(i)) * rng->normal();
        n += u(i) * u(i);
        e += ustar(i) * ustar(i);
      }
      n = std::sqrt(n);
      double speed = m == kModeLinear ? lin_speed() : ang_speed();
      const double reach = std::sqrt(e) / goal_dt_;
      if (speed > reach) speed = reach;
      if (n > 0.0) u *= speed / n;
      return u;
    }
    if (uses_goals() && goal >= 0) {
      const Vec6 ustar = twist_toward(ee, goals_[goal]);
      double normal[6];
      for (int i = 0; i < 6; ++i) normal[i] = rng->normal();  // bound: 6 components
      goal_model_command<double>(ustar.data(), normal, noise_frac_, command_speed(), u.data());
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
    last_lin_speed_ = last_ang_speed_ = 0.0;
    last_mode_ = -1;
  }

  static constexpr int kModeLinear = 0, kModeAngular = 1;
  // The gamepad model's approach cone (26.6 degrees half-angle) and what counts as reached.
  static constexpr double kApproachConeTan = 0.5;
  static constexpr double kReachedLin_m = 0.005, kReachedAng_rad = 0.01;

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
  double approach_m_ = 0.1, switch_ratio_ = 100.0;
  Pose goals_[MaxGoals];
  int n_goals_ = 0;
  double log_l_[MaxGoals] = {};
  double prob_[MaxGoals] = {};
  double last_speed_ = 0.0;
  Vec6 last_twist_ = Vec6::Zero();
  double last_lin_speed_ = 0.0, last_ang_speed_ = 0.0;
  int last_mode_ = -1;
};

}  // namespace pks
