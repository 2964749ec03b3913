// SPDX-License-Identifier: MIT
// The configured robot chain: the generated kinematics plus the (possibly narrowed) limits, and
// one evaluation of everything a control law needs at a joint vector.
#pragma once

#include <cmath>

#include "pks/params.hpp"
#include "pks/plant.hpp"
#include "pks/pose.hpp"
#include "pks/robot_model.hpp"

namespace pks {

// FK, Jacobian, its factored right inverse and the manipulability at one q.
template <int N>
struct ChainEval {
  Pose pose;
  PseudoInverse<N> P;
  double m = 0.0;        // sqrt(det(J J^T)), undamped
  double lambda2 = 0.0;  // damping used in P (0 away from singularities)
  // J at q: the one P holds and factors (written there by the FK, not copied). After the
  // weighted law's refactor (law_factor) it is W J: read it before, or keep a copy.
  const Jacobian<N>& J() const { return P.jacobian(); }
};

template <int N>
class Chain {
 public:
  // Copies the model's limits. Returns false when the model's dof is not N.
  bool init(const RobotModel* model) {
    if (model == nullptr || model->dof != N) return false;
    model_ = model;
    for (int j = 0; j < N; ++j) {  // bound: N joints
      lower_[j] = model->lower[j];
      upper_[j] = model->upper[j];
      velocity_[j] = model->velocity[j];
      types_[j] = model->joint_types[j];
    }
    return true;
  }
  const RobotModel* model() const { return model_; }
  double* lower() { return lower_; }
  double* upper() { return upper_; }
  double* velocity() { return velocity_; }
  const double* lower() const { return lower_; }
  const double* upper() const { return upper_; }
  const double* velocity() const { return velocity_; }
  const JointType* types() const { return types_; }
  bool bounded(int j) const { return types_[j] != JointType::kContinuous; }

  PlantLimits plant_limits(double accel, double substep) const {
    return PlantLimits{lower_, upper_, velocity_, types_, accel, substep};
  }

  // FK + J only. Cost: one generated fk_jacobian call.
  void kinematics(const VecN<N>& q, Pose* pose, Jacobian<N>* J) const {
    double rot[9];
    model_->fk_jacobian(q.data(), pose->p.data(), rot, J->data());
    pose->R = Eigen::Map<const Mat3>(rot);
  }

  // FK, J, and a factored right inverse with Nakamura-Hanafusa damping: lambda^2 =
  // damping_max^2 (1 - m/m0)^2 below the manipulability threshold m0, else 0.
  // Cost: fk_jacobian + one 6x6 factorization, and below m0 one more LDL^T (refactor).
  // Always inlined: whether g++ inlined it into the fast path moved with unrelated code in the
  // same translation unit (its inlining budget), and with it make embedded's count of the fast
  // path with SNS by ~20 instructions either way; inlined, the count is the lower one.
  [[gnu::always_inline]] void evaluate(const VecN<N>& q, double damping_max, double m0, ChainEval<N>* out) const {
    kinematics(q, &out->pose, out->P.jacobian_to_fill());  // J written where P keeps it
    out->P.factor_in_place(0.0);
    out->m = out->P.manipulability();
    out->lambda2 = 0.0;
    if (damping_applies(out->m, damping_max, m0)) {
      out->lambda2 = damping_lambda2(out->m, damping_max, m0);
      out->P.refactor(out->lambda2);  // J J^T kept from the undamped factor
    }
  }

  // Number of bounded joints within `zone` of a limit (R3 of eq. 16), counted in T: a double, or
  // a lanes::V with q stored [joint][lane] (the rollout and PrediKCT lanes), one definition.
  // q: N entries of T kept as doubles (lanes::at). Exact: the counts are small integers.
  template <class T>
  T near_limit_count(const double* q, double zone) const {
    T n = T{};
    for (int j = 0; j < N; ++j) {  // bound: N joints
      if (!bounded(j)) continue;
      const T qj = lanes::at<T>(q, j);
      n = n + lanes::select(((upper_[j] - qj) < zone) | ((qj - lower_[j]) < zone), T{} + 1.0, T{});
    }
    return n;
  }
  int near_limit_count(const VecN<N>& q, double zone) const {
    return static_cast<int>(near_limit_count<double>(q.data(), zone));
  }

  // q* - q with continuous joints wrapped (the z of eq. 9 before the gain).
  VecN<N> difference(const VecN<N>& a, const VecN<N>& b) const {
    VecN<N> d;
    for (int j = 0; j < N; ++j) d(j) = joint_difference(a(j), b(j), types_[j]);  // bound: N
    return d;
  }
  double distance(const VecN<N>& a, const VecN<N>& b) const { return difference(a, b).norm(); }

 private:
  const RobotModel* model_ = nullptr;
  double lower_[N] = {};
  double upper_[N] = {};
  double velocity_[N] = {};
  JointType types_[N] = {};
};

// The reward of eqs. 14-17 from its terms: w1 * (|dp|^2 + theta^2) + w2 * m + w3 * (joints near
// a limit). T a double or a lanes::V: the one sum of PrediKCS's scalar rollouts and lanes and of
// PrediKCT's (which add their acceleration term after it).
template <class T>
inline T reward_terms(const RewardWeights& w, T sq_distance, T m, T near_limits) {
  return w.distance * sq_distance + w.manipulability * m + w.joint_limit * near_limits;
}

// The reward of eqs. 14-17 for one transition (s_i, qdot_i, u_i) -> s_{i+1}:
//   w1 * (|dp|^2 + theta^2)(pose reached, pose_i moved by u_i over dt) + w2 * m(q_{i+1})
//   + w3 * #(bounded joints within the zone of a limit at q_{i+1}) [+ w_acc |qdot - v_prev|^2].
// R2 and R3 are taken at the plant's next state, which the next rollout step evaluates anyway;
// see docs/algorithms.md ("Deviations") for why this equals the paper's q_t + dt qdot except at
// clamped limits. T a double or a lanes::V (the rollout lanes, RolloutLanes::reward), one
// definition: from the pose (p, R) before the step, the command u, the pose (p_next, R_next)
// and manipulability m_next reached, and q_next (N entries of T kept as doubles, lanes::at).
template <class T, int N>
inline T transition_reward(const Chain<N>& chain, const RewardWeights& w, const T* p, const T* R,
                           const T* u, double dt, const T* p_next, const T* R_next, T m_next,
                           const double* q_next) {
  T ip[3], iR[9];
  apply_twist<T>(p, R, u, dt, ip, iR);
  return reward_terms<T>(w, pose_sq_distance<T>(p_next, R_next, ip, iR), m_next,
                         chain.template near_limit_count<T>(q_next, w.limit_zone));
}
template <int N>
double transition_reward(const Chain<N>& chain, const RewardWeights& w, const Pose& from,
                         const Vec6& u, double dt, const ChainEval<N>& next,
                         const VecN<N>& q_next) {
  return transition_reward<double, N>(chain, w, from.p.data(), from.R.data(), u.data(), dt,
                                      next.pose.p.data(), next.pose.R.data(), next.m,
                                      q_next.data());
}

}  // namespace pks
