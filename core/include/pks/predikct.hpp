// PrediKCT (section 3): a tree of alternating motion-candidate (MC) and user-prediction (UP)
// layers, built breadth-first in a static node pool whose size follows from the profile's
// maximum depth and branching, then valued from the leaves up (eqs. 5-8).
//
// Each MC node at state s with command u samples |Q| nullspace velocities z: candidate 0 reuses
// the previous nullspace vector, the others are drawn from N((z_prev + g)/2, diag((z_prev-g)^2/2))
// with g the Yoshikawa manipulability gradient (eqs. 3-4). A candidate's joint velocity is
// J^+ u + (I - J^+ J) z (eq. 2); the plant model integrates it over one layer's duration. Each UP
// node samples |U| commands from the operator model, equally weighted (they are draws from p).
#pragma once

#include <cstdint>

#include "pks/chain.hpp"
#include "pks/operator_model.hpp"

namespace pks {

// sum_{l=0}^{d-1} (q*u)^l motion-candidate nodes for depth d.
constexpr int predikct_mc_nodes(int depth, int bq, int bu) {
  int total = 0, layer = 1;
  for (int l = 0; l < depth; ++l) {  // bound: depth
    total += layer;
    layer *= bq * bu;
  }
  return total;
}

template <class Profile>
class PrediKCT {
 public:
  static constexpr int N = Profile::kDof;
  using Vec = VecN<N>;
  using OpModel = OperatorModel<Profile::kMaxGoals>;
  static constexpr int kMaxMc =
      predikct_mc_nodes(Profile::kMaxTreeDepth, Profile::kMaxBranchQ, Profile::kMaxBranchU);
  static constexpr int kMaxCand = kMaxMc * Profile::kMaxBranchQ;

  static bool fits(const Params& p) {
    return p.tree_depth >= 1 && p.tree_depth <= Profile::kMaxTreeDepth && p.branch_q >= 1 &&
           p.branch_q <= Profile::kMaxBranchQ && p.branch_u >= 1 &&
           p.branch_u <= Profile::kMaxBranchU && p.tree_window_s > 0.0;
  }

  void init(const Params& p, const Chain<N>* chain) {
    p_ = p;
    chain_ = chain;
    layer_dt_ = p.tree_window_s / p.tree_depth;
    plant_ = chain->plant_limits(p.tree_accel_limit, p.plant_substep_s);
    z_prev_.setZero();
    nodes_used_ = 0;
  }
  void reset() { z_prev_.setZero(); }

  // One decision at state (q, v) for the operator's command u: builds and values the tree, and
  // returns the root's best joint velocity (eq. 8). Cost: one evaluation + gradient per distinct
  // state (1 + UP nodes) and one plant step + evaluation per candidate; at the defaults
  // (depth 4, |Q| 3, |U| 2) 259 MC nodes, 777 candidates, 130 gradients.
  Vec decide(const Vec& q, const Vec& v, const Vec6& u, const OpModel& op, Rng* rng) {
    // Breadth-first build. MC node i's state is its parent candidate's next state (the root's is
    // (q, v)); children always have larger indices than their parents.
    int n_mc = 1;
    mc_[0] = McNode{q, v, u, z_prev_, -1, 0, 0.0};
    int n_cand = 0;
    ChainEval<N> ev;
    ChainEval<N> ev_next;
    Vec grad = Vec::Zero();
    int grad_state = -2;  // candidate index whose next state `ev`/`grad` hold (-1: the root)
    for (int i = 0; i < n_mc; ++i) {  // bound: kMaxMc
      McNode& node = mc_[i];
      // All MC children of one UP node share its state: evaluate it once.
      if (node.parent_cand != grad_state) {
        chain_->evaluate(node.q, p_.damping_max, p_.damping_manip_threshold, &ev);
        grad = manipulability_gradient<N>(ev.J, chain_->types());
        grad_state = node.parent_cand;
      }
      node.first_cand = n_cand;
      const bool leaf = node.layer == p_.tree_depth - 1;
      for (int c = 0; c < p_.branch_q; ++c) {  // bound: kMaxBranchQ
        Cand& cd = cand_[n_cand];
        if (c == 0) {
          cd.z = node.z_prev;
        } else {
          for (int j = 0; j < N; ++j) {  // bound: N joints (eqs. 3-4)
            const double mean = 0.5 * (node.z_prev(j) + grad(j));
            const double d = node.z_prev(j) - grad(j);
            cd.z(j) = mean + std::sqrt(0.5 * d * d) * rng->normal();
          }
        }
        cd.qdot = ev.P.solve_with_nullspace(node.u, cd.z);  // eq. 2
        cd.q_next = node.q;
        cd.v_next = node.v;
        plant_step_closed<N>(plant_, cd.qdot, layer_dt_, &cd.q_next, &cd.v_next);
        chain_->evaluate(cd.q_next, p_.damping_max, p_.damping_manip_threshold, &ev_next);
        const Vec dv = cd.qdot - node.v;
        cd.reward = transition_reward<N>(*chain_, p_.tree_reward, ev.pose, node.u, layer_dt_,
                                         ev_next, cd.q_next) +
                    p_.tree_reward.acceleration * dv.squaredNorm();
        cd.value_up = 0.0;
        cd.first_child = -1;
        if (!leaf) {
          // UP node: |U| sampled commands at the candidate's next state (section 3.1.2).
          cd.first_child = n_mc;
          for (int b = 0; b < p_.branch_u; ++b) {  // bound: kMaxBranchU
            const int goal = op.sample_goal(rng);
            const Vec6 un = op.sample_command(ev_next.pose, goal, rng);
            mc_[n_mc] = McNode{cd.q_next, cd.v_next, un, cd.z, n_cand, node.layer + 1, 0.0};
            ++n_mc;
          }
        }
        ++n_cand;
      }
    }
    // Leaves to root (eqs. 5-7): children have larger indices, so one reverse sweep suffices.
    for (int i = n_mc - 1; i >= 0; --i) {  // bound: kMaxMc
      McNode& node = mc_[i];
      double best = -HUGE_VAL;
      for (int c = 0; c < p_.branch_q; ++c) {  // bound: kMaxBranchQ
        Cand& cd = cand_[node.first_cand + c];
        if (cd.first_child >= 0) {
          double s = 0.0;
          for (int b = 0; b < p_.branch_u; ++b) s += mc_[cd.first_child + b].value;  // bound: |U|
          cd.value_up = p_.tree_gamma * s / p_.branch_u;  // eq. 6, p(u | s, U) = 1/|U|
        }
        const double val = cd.reward + cd.value_up;
        if (val > best) best = val;
      }
      node.value = best;
    }
    // Root decision (eq. 8).
    int best_c = 0;
    double best_val = -HUGE_VAL;
    for (int c = 0; c < p_.branch_q; ++c) {  // bound: kMaxBranchQ
      const Cand& cd = cand_[c];
      const double val = cd.reward + cd.value_up;
      if (val > best_val) {
        best_val = val;
        best_c = c;
      }
    }
    z_prev_ = cand_[best_c].z;
    nodes_used_ = n_mc;
    cands_used_ = n_cand;
    return cand_[best_c].qdot;
  }

  const Vec& nullspace_vector() const { return z_prev_; }
  int nodes_used() const { return nodes_used_; }
  int candidates_used() const { return cands_used_; }

 private:
  struct McNode {
    Vec q, v;
    Vec6 u;
    Vec z_prev;
    int parent_cand;
    int layer;
    double value;
    int first_cand = 0;
  };
  struct Cand {
    Vec z, qdot, q_next, v_next;
    double reward, value_up;
    int first_child;
  };

  Params p_;
  const Chain<N>* chain_ = nullptr;
  PlantLimits plant_ = {};
  double layer_dt_ = 0.0;
  Vec z_prev_ = Vec::Zero();
  McNode mc_[kMaxMc];
  Cand cand_[kMaxCand];
  int nodes_used_ = 0, cands_used_ = 0;
};

}  // namespace pks
