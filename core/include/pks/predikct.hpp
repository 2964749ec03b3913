// SPDX-License-Identifier: MIT
// PrediKCT (section 3): a tree of alternating motion-candidate (MC) and user-prediction (UP)
// layers, built breadth-first in a static node pool whose size follows from the profile's
// maximum depth and branching, then valued from the leaves up (eqs. 5-8).
//
// Each MC node at state s with command u samples |Q| nullspace velocities z: candidate 0 reuses
// the previous nullspace vector, the others are drawn from N((z_prev + g)/2, diag((z_prev-g)^2/2))
// with g the Yoshikawa manipulability gradient (eqs. 3-4). A candidate's joint velocity is
// J^+ u + (I - J^+ J) z (eq. 2); the plant model integrates it over one layer's duration. Each UP
// node samples |U| commands from the operator model, equally weighted (they are draws from p).
//
// Work is shared where it is identical (docs/algorithms.md, "PrediKCT states"). A state with
// children (the root, and the next state of every candidate above the last layer) is a pool
// entry holding its FK, J, the LDL^T of J J^T (+ lambda^2 I near a singularity) and the gradient
// of eqs. 3-4: computed once, reused by all |U| MC children and all their candidates. A leaf
// candidate's next state needs only the pose and the manipulability. The ideal pose of eq. 14
// depends on the MC node alone. The factorizations, solves and gradients are PseudoInverse's
// and manipulability_gradient's own code (one definition: a state's factor is computed in a
// PseudoInverse and copied into the pool), and the random draws come in the order of a plain
// breadth-first build, so the result equals that build's bit for bit
// (tests/core/test_predikct.cpp). On the desktop profile the last layer, where no random draw
// depends on a next state, runs kLanes candidates side by side in rollout lanes
// (leaves_in_lanes: the same templates on lanes::V, the same bits).
//
// Stack: everything larger than a few scalars lives in this object (the pool, the
// factorization at hand, the leaves' lanes), and the work is split into non-inlined steps, so
// that the deepest call below decide() is a few small frames plus the robot's generated FK+J
// (embedded/run.py reports it).
#pragma once

#include <cmath>
#include <cstdint>

#include <type_traits>

#include "pks/chain.hpp"
#include "pks/operator_model.hpp"
#include "pks/rollout_lanes.hpp"

namespace pks {

// sum_{l=0}^{d-1} (q*u)^l motion-candidate nodes for depth d (0 for d <= 0).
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
  // States with children: the root and the next state of every candidate above the last layer.
  static constexpr int kMaxStates =
      1 + predikct_mc_nodes(Profile::kMaxTreeDepth - 1, Profile::kMaxBranchQ,
                            Profile::kMaxBranchU) * Profile::kMaxBranchQ;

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
    nodes_used_ = cands_used_ = states_used_ = 0;
  }
  void reset() { z_prev_.setZero(); }

  // One decision at state (q, v) for the operator's command u: builds and values the tree, and
  // returns the root's best joint velocity (eq. 8). Cost at depth d, branching |Q|, |U|: per
  // state with children (1 + |Q| x the MC nodes above the last layer), one FK+J, one LDL^T (two
  // near a singularity) and one gradient (N solves); per candidate (|Q| per MC node), one solve,
  // one plant step, one FK+J and, in the last layer, one LDL^T for its manipulability; per MC
  // node, one ideal pose and (above the last layer) |Q| |U| sampled commands. At the defaults
  // (depth 4, |Q| 3, |U| 2): 259 MC nodes, 777 candidates, 130 states, 778 FK+J.
  [[gnu::noinline]] Vec decide(const Vec& q, const Vec& v, const Vec6& u, const OpModel& op,
                               Rng* rng) {
    // Breadth-first build. MC node i's state is its parent candidate's next state (the root's is
    // (q, v)); children always have larger indices than their parents.
    State& root = states_[0];
    root.q = q;
    root.v = v;
    root.z = z_prev_;
    kinematics(root.q, &root.pose, &root.J);
    factor_state(&root);
    states_used_ = 1;
    McNode& r = mc_[0];
    r.u = u;
    r.state = 0;
    r.layer = 0;
    nodes_used_ = 1;
    cands_used_ = 0;
    for (int i = 0; i < nodes_used_; ++i) {  // bound: kMaxMc (nodes_used_ grows up to it)
      if constexpr (Profile::kRolloutLanes) {
        // The whole last layer at once, kLanes candidates side by side (the root stays scalar).
        if (mc_[i].layer == p_.tree_depth - 1 && i > 0 && p_.rollout_lanes &&
            chain_->model()->fk_jacobian_lanes != nullptr) {
          leaves_in_lanes(i, rng);
          break;
        }
      }
      begin_node(i);
      if (mc_[i].layer == p_.tree_depth - 1) {
        leaf_node(i, rng);
      } else {
        inner_node(i, op, rng);
      }
    }
    const int best_c = backup();
    z_prev_ = root_z_[best_c];
    return root_qdot_[best_c];
  }

  const Vec& nullspace_vector() const { return z_prev_; }
  int nodes_used() const { return nodes_used_; }
  int candidates_used() const { return cands_used_; }
  int states_used() const { return states_used_; }


 private:
  // A tree state with children (the pool's large entries): the state, FK, J and the LDL^T of
  // J J^T + lambda^2 I (PseudoInverse's factorization, the same operations).
  struct State {
    Vec q, v;
    Vec z;                // the nullspace vector that led here: z_prev of its MC children
    Vec grad;             // Yoshikawa gradient at q (eqs. 3-4); unset when |Q| = 1
    Pose pose;
    Jacobian<N> J;
    double L[6][6];       // strictly lower part used
    double inv_d[6];
  };
  struct McNode {
    Vec6 u;               // the command this node answers
    int state;            // index into states_
    int layer;            // 0 at the root
    double value;         // eq. 7 (the best candidate's value)
  };
  struct Cand {
    double reward;        // R of the transition (eqs. 14-17, plus the acceleration term)
    double value;         // reward + the UP node's value (eqs. 5-6)
    int first_child;      // its UP node's first MC child, -1 for a leaf
  };
  // A leaf candidate's next state: only its pose and manipulability are used (its J is
  // factored in place in P_).
  struct Leaf {
    Vec z, q, v, qdot;
    Pose pose;
  };

  // FK and J at q, written in place (the pose and J of Chain::kinematics, without its local
  // rotation buffer: the generated code writes R column-major, which is Mat3's storage).
  [[gnu::noinline]] void kinematics(const Vec& q, Pose* pose, Jacobian<N>* J) const {
    chain_->model()->fk_jacobian(q.data(), pose->p.data(), pose->R.data(), J->data());
  }

  // The ideal pose of eq. 14 for MC node i: its state's pose moved by its command over a layer.
  [[gnu::noinline]] void begin_node(int i) {
    const McNode& node = mc_[i];
    ideal_ = apply_twist(states_[node.state].pose, node.u, layer_dt_);
  }

  // The |Q| candidates of an MC node above the last layer, in candidate order: z (eqs. 3-4),
  // eq. 2, the plant, FK and the factorization at the next state (a new entry of the pool), its
  // reward, and the UP node's |U| sampled commands (section 3.1.2), which need only its pose.
  [[gnu::noinline]] void inner_node(int i, const OpModel& op, Rng* rng) {
    const McNode& node = mc_[i];
    const State& s = states_[node.state];
    for (int c = 0; c < p_.branch_q; ++c) {  // bound: kMaxBranchQ
      const int si = states_used_++;
      State& next = states_[si];
      Vec qdot;
      draw_z(s, c, &next.z, rng);
      move(node, s, next.z, &next.q, &next.v, &qdot);
      kinematics(next.q, &next.pose, &next.J);
      const double m = factor_state(&next);
      if (node.layer == 0) {
        root_z_[c] = next.z;
        root_qdot_[c] = qdot;
      }
      Cand& cd = cand_[cands_used_++];
      cd.reward = reward(s, qdot, next.q, next.pose, m);
      cd.first_child = nodes_used_;
      sample_commands(si, node.layer + 1, op, rng);
    }
  }

  // The |Q| candidates of an MC node in the last layer, in candidate order: z, eq. 2, the
  // plant, FK and the manipulability (its J's only use) at the next state, and the reward.
  [[gnu::noinline]] void leaf_node(int i, Rng* rng) {
    const McNode& node = mc_[i];
    const State& s = states_[node.state];
    Leaf& f = leaf_;
    for (int c = 0; c < p_.branch_q; ++c) {  // bound: kMaxBranchQ
      draw_z(s, c, &f.z, rng);
      move(node, s, f.z, &f.q, &f.v, &f.qdot);
      kinematics(f.q, &f.pose, P_.jacobian_to_fill());
      P_.factor_in_place(0.0);
      Cand& cd = cand_[cands_used_++];
      cd.reward = reward(s, f.qdot, f.q, f.pose, P_.manipulability());
      cd.first_child = -1;
      if (node.layer == 0) {
        root_z_[c] = f.z;
        root_qdot_[c] = f.qdot;
      }
    }
  }

  // leaf_node() for MC nodes first .. nodes_used_-1 (the last layer, in order), with eq. 2, the
  // plant, FK+J, manipulability and reward of kLanes candidates at a time (the scalar code's
  // templates on lanes::V, and pks/rollout_lanes.hpp's LaneOps: each lane the scalar
  // operations). The z draws stay scalar and in leaf_node's order, so the rng and every value
  // are leaf_node's. Cost: per candidate its z draw and 1/kLanes of the lane work.
  [[gnu::noinline]] void leaves_in_lanes(int first, Rng* rng) {
    if constexpr (Profile::kRolloutLanes) {
      const int bq = p_.branch_q;
      int nl = 0;
      for (int i = first; i < nodes_used_; ++i) {  // bound: kMaxMc
        const McNode& node = mc_[i];
        const State& s = states_[node.state];
        const Pose ideal = apply_twist(s.pose, node.u, layer_dt_);
        for (int c = 0; c < bq; ++c) {  // bound: kMaxBranchQ
          Vec z;
          draw_z(s, c, &z, rng);
          LeafLanes& L = leaves_;
          for (int j = 0; j < N; ++j) {  // bound: N joints
            L.q[j][nl] = s.q(j);
            L.v[j][nl] = s.v(j);
            L.v0[j][nl] = s.v(j);
            L.z[j][nl] = z(j);
          }
          for (int k = 0; k < 6; ++k) L.u[k][nl] = node.u(k);  // bound: 6
          L.state[nl] = node.state;
          for (int k = 0; k < 3; ++k) L.ip[k][nl] = ideal.p(k);     // bound: 3
          for (int k = 0; k < 9; ++k) L.iR[k][nl] = ideal.R.data()[k];  // bound: 9
          L.cand[nl] = i * bq + c;
          if (++nl == lanes::kLanes) {
            flush_leaves(nl);
            nl = 0;
          }
        }
      }
      if (nl > 0) flush_leaves(nl);
      cands_used_ = nodes_used_ * bq;
    } else {
      (void)first, (void)rng;
    }
  }

  // The lane part of leaves_in_lanes for lanes [0, nl); idle lanes repeat lane 0.
  [[gnu::noinline]] void flush_leaves(int nl) {
    if constexpr (Profile::kRolloutLanes) {
      using lanes::V;
      using Ops = LaneOps<N>;
      constexpr int W = lanes::kLanes;
      LeafLanes& L = leaves_;
      for (int l = nl; l < W; ++l) {  // bound: kLanes
        for (int j = 0; j < N; ++j) {  // bound: N joints
          L.q[j][l] = L.q[j][0];
          L.v[j][l] = L.v[j][0];
          L.v0[j][l] = L.v0[j][0];
        }
        for (int k = 0; k < 3; ++k) L.ip[k][l] = L.ip[k][0];  // bound: 3
        for (int k = 0; k < 9; ++k) L.iR[k][l] = L.iR[k][0];  // bound: 9
        for (int j = 0; j < N; ++j) L.z[j][l] = L.z[j][0];  // bound: N joints
        for (int k = 0; k < 6; ++k) L.u[k][l] = L.u[k][0];  // bound: 6
        L.state[l] = L.state[0];
      }
      // eq. 2 as move() computes it (the one definition, ldl6_solve_with_nullspace), with each
      // lane's state's J and factor gathered [entry][lane] (L's strictly lower part only).
      alignas(lanes::kAlign) double Jg[6 * N][W];
      alignas(lanes::kAlign) double Lg[36][W];
      alignas(lanes::kAlign) double ig[6][W];
      for (int l = 0; l < W; ++l) {  // bound: kLanes
        const State& s = states_[L.state[l]];
        for (int i = 0; i < 6 * N; ++i) Jg[i][l] = s.J.data()[i];  // bound: 6N
        for (int r = 0; r < 6; ++r) {  // bound: 6
          for (int k = 0; k < r; ++k) Lg[6 * r + k][l] = s.L[r][k];  // bound: r
          ig[r][l] = s.inv_d[r];
        }
      }
      V u[6], z[N], qdot[N];
      for (int k = 0; k < 6; ++k) u[k] = lanes::load(L.u[k]);  // bound: 6
      for (int j = 0; j < N; ++j) z[j] = lanes::load(L.z[j]);  // bound: N joints
      ldl6_solve_with_nullspace<N, V>(&Jg[0][0], &Lg[0][0], &ig[0][0], u, z, qdot);
      Ops::plant(plant_, plant_substeps_of(plant_, layer_dt_), qdot, L.q, L.v, L.q, L.v);
      chain_->model()->fk_jacobian_lanes(&L.q[0][0], &L.pos[0][0], &L.R[0][0], &L.J[0][0]);
      V Lf[6][6], d[6], inv_d[6];
      lanes::Mask ok;
      Ops::factor(&L.J[0][0], lanes::splat(0.0), Lf, d, inv_d, &ok);
      const V m = lanes::select(ok, ldl6_manipulability<V>(d), lanes::splat(0.0));
      V pn[3], Rn[9], ip[3], iR[9];
      for (int k = 0; k < 3; ++k) {  // bound: 3
        pn[k] = lanes::load(L.pos[k]);
        ip[k] = lanes::load(L.ip[k]);
      }
      for (int k = 0; k < 9; ++k) {  // bound: 9
        Rn[k] = lanes::load(L.R[k]);
        iR[k] = lanes::load(L.iR[k]);
      }
      // reward(): transition_reward's terms in its order, then the acceleration term.
      const RewardWeights& w = p_.tree_reward;
      const V r = reward_terms<V>(w, pose_sq_distance<V>(pn, Rn, ip, iR), m,
                                  chain_->template near_limit_count<V>(&L.q[0][0], w.limit_zone));
      V sq[N];
      for (int j = 0; j < N; ++j) {  // bound: N joints
        const V dv = qdot[j] - lanes::load(L.v0[j]);
        sq[j] = dv * dv;
      }
      const V total = r + w.acceleration * lanes::Halves<0, N>::of(sq);
      for (int l = 0; l < nl; ++l) {  // bound: kLanes
        Cand& cd = cand_[L.cand[l]];
        cd.reward = total[l];
        cd.first_child = -1;
      }
    } else {
      (void)nl;
    }
  }

  [[gnu::noinline]] void draw_z(const State& s, int c, Vec* z, Rng* rng) const {
    if (c == 0) {
      *z = s.z;
      return;
    }
    double n[N];  // N normals in draw order
    normal_draws<N, Profile::kRolloutLanes>(rng, n);
    for (int j = 0; j < N; ++j) {  // bound: N joints (eqs. 3-4)
      const double mean = 0.5 * (s.z(j) + s.grad(j));
      const double d = s.z(j) - s.grad(j);
      (*z)(j) = mean + std::sqrt(0.5 * d * d) * n[j];
    }
  }

  // eq. 2 as PseudoInverse::solve_with_nullspace computes it, z + J^T A^-1 (u - J z) (the one
  // definition, ldl6_solve_with_nullspace), and one plant step from s into (q, v).
  [[gnu::noinline]] void move(const McNode& node, const State& s, const Vec& z, Vec* q, Vec* v,
                              Vec* qdot) const {
    ldl6_solve_with_nullspace<N, double>(s.J.data(), &s.L[0][0], s.inv_d, node.u.data(), z.data(),
                                         qdot->data());  // eq. 2
    *q = s.q;
    *v = s.v;
    plant_step_closed<N>(plant_, *qdot, layer_dt_, q, v);
  }

  // The factorization of state s (its J from FK), as Chain::evaluate and
  // manipulability_gradient() compute it, with PseudoInverse's one definition: the undamped
  // LDL^T of J J^T (its m is the reward's R2), the gradient of eqs. 3-4 from it (only when
  // |Q| > 1 draws use it), then Nakamura-Hanafusa damping (lambda^2 = damping_max^2
  // (1 - m/m0)^2 below m0) where it applies; the final factor is stored in s. Returns the
  // undamped m. Cost: one factor(), N solves, and a second LDL^T near a singularity.
  [[gnu::noinline]] double factor_state(State* s) {
    P_.factor(s->J, 0.0);
    const double m = P_.manipulability();
    if (p_.branch_q > 1) manipulability_gradient_of<N>(P_, chain_->types(), w_, &s->grad);
    const double m0 = p_.damping_manip_threshold, dmax = p_.damping_max;
    if (damping_applies(m, dmax, m0)) P_.refactor(damping_lambda2(m, dmax, m0));
    P_.copy_factor(s->L, s->inv_d);
    return m;
  }

  // transition_reward() with the node's ideal pose (the same terms in the same order), plus the
  // acceleration term.
  [[gnu::noinline]] double reward(const State& s, const Vec& qdot, const Vec& q_next,
                                  const Pose& pose_next, double m_next) const {
    const RewardWeights& w = p_.tree_reward;
    const double r = reward_terms<double>(
        w, pose_sq_distance(pose_next, ideal_), m_next,
        chain_->template near_limit_count<double>(q_next.data(), w.limit_zone));
    return r + w.acceleration * (qdot - s.v).squaredNorm();
  }

  // The UP node of a candidate whose next state is states_[si]: |U| commands from the operator
  // model, each an MC child in the next layer.
  [[gnu::noinline]] void sample_commands(int si, int layer, const OpModel& op, Rng* rng) {
    for (int b = 0; b < p_.branch_u; ++b) {  // bound: kMaxBranchU
      McNode& child = mc_[nodes_used_];
      const int goal = op.sample_goal(rng);
      child.u = op.sample_command(states_[si].pose, goal, rng);
      child.state = si;
      child.layer = layer;
      ++nodes_used_;
    }
  }

  // Leaves to root (eqs. 5-7): children have larger indices, so one reverse sweep suffices.
  // Returns the root's best candidate (eq. 8).
  [[gnu::noinline]] int backup() {
    for (int i = nodes_used_ - 1; i >= 0; --i) {  // bound: kMaxMc
      double best = -HUGE_VAL;
      for (int c = 0; c < p_.branch_q; ++c) {  // bound: kMaxBranchQ
        Cand& cd = cand_[i * p_.branch_q + c];
        double value_up = 0.0;
        if (cd.first_child >= 0) {
          double s = 0.0;
          for (int b = 0; b < p_.branch_u; ++b) s += mc_[cd.first_child + b].value;  // bound: |U|
          value_up = p_.tree_gamma * s / p_.branch_u;  // eq. 6, p(u | s, U) = 1/|U|
        }
        cd.value = cd.reward + value_up;
        if (cd.value > best) best = cd.value;
      }
      mc_[i].value = best;
    }
    int best_c = 0;
    double best_val = -HUGE_VAL;
    for (int c = 0; c < p_.branch_q; ++c) {  // bound: kMaxBranchQ
      if (cand_[c].value > best_val) {
        best_val = cand_[c].value;
        best_c = c;
      }
    }
    return best_c;
  }

  Params p_;
  const Chain<N>* chain_ = nullptr;
  PlantLimits plant_ = {};
  double layer_dt_ = 0.0;
  Vec z_prev_ = Vec::Zero();
  // The pool.
  State states_[kMaxStates];
  McNode mc_[kMaxMc];
  Cand cand_[kMaxCand];
  Vec root_z_[Profile::kMaxBranchQ];
  Vec root_qdot_[Profile::kMaxBranchQ];
  int nodes_used_ = 0, cands_used_ = 0, states_used_ = 0;
  // The last layer's candidates in lanes ([entry][lane]), desktop profile only.
  struct LeafLanes {
    // Each array aligned to one V (lanes::kAlign).
    alignas(lanes::kAlign) double q[N][lanes::kLanes];
    alignas(lanes::kAlign) double v[N][lanes::kLanes];
    alignas(lanes::kAlign) double v0[N][lanes::kLanes];
    alignas(lanes::kAlign) double z[N][lanes::kLanes];
    alignas(lanes::kAlign) double u[6][lanes::kLanes];
    int state[lanes::kLanes];
    alignas(lanes::kAlign) double ip[3][lanes::kLanes];  // the MC node's ideal pose
    alignas(lanes::kAlign) double iR[9][lanes::kLanes];
    alignas(lanes::kAlign) double pos[3][lanes::kLanes];
    alignas(lanes::kAlign) double R[9][lanes::kLanes];
    alignas(lanes::kAlign) double J[6 * N][lanes::kLanes];
    int cand[lanes::kLanes];
  };
  struct NoLeafLanes {};
  typename std::conditional<Profile::kRolloutLanes, LeafLanes, NoLeafLanes>::type leaves_;
  // Scratch.
  Pose ideal_;                     // of the MC node being expanded
  PseudoInverse<N> P_;             // the factorization of the state or leaf at hand
  Leaf leaf_;                      // the last layer's candidate at hand (without lanes)
  Vec6 w_[N];                      // the gradient's W = (J J^T)^-1 J
};

}  // namespace pks
