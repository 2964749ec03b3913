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
// depends on the MC node alone. Independent work is done side by side in lanes (the lane index
// innermost, so that the dependency chains of a 6x6 factorization or a substitution overlap): the
// |Q| next states of an MC node are factored together, the N solves of a gradient together, and
// in the last layer, where no random draw depends on a next state, the |Q| solves of eq. 2 too.
// The factorization and solves repeat PseudoInverse's operations in the same order, and the
// random draws come in the order of a plain breadth-first build, so the result equals that
// build's (the version before this one, tests/core/test_predikct.cpp) bit for bit.
//
// Stack: everything larger than a few scalars lives in this object (the pool and the lanes'
// scratch), and the work is split into non-inlined steps, so that the deepest call below
// decide() is a few small frames plus the robot's generated FK+J (embedded/run.py reports it).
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
    lane_.state[0] = 0;
    factor_states(1);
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

  // sqrt(det(J J^T)) as the tree computes it for |Q| Jacobians side by side; for tests, which
  // compare it with PseudoInverse::factor(J, 0.0) + manipulability() bit for bit.
  void lane_manipulability(const Jacobian<N>* J, int n, double* m) {
    if (n < 1 || n > kLanes) return;  // m untouched
    for (int l = 0; l < n; ++l) lane_.J[l] = J[l];  // bound: kLanes
    for (int l = 0; l < n; ++l) lane_.Jp[l] = &lane_.J[l];  // bound: kLanes
    gram(n);
    ldl(nullptr);
    for (int l = 0; l < n; ++l) m[l] = lane_.m[l];  // bound: kLanes
  }
  static constexpr int kLanes = Profile::kMaxBranchQ;

 private:
  static constexpr int kRhs = N > kLanes ? N : kLanes;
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
  // Up to |Q| candidates of one MC node side by side (lane c = candidate c), with the lane index
  // innermost so that the lanes' independent dependency chains overlap (and vectorize).
  struct LaneScratch {
    Vec z[kLanes], q[kLanes], qdot[kLanes];
    Vec v;                      // the plant's next velocity at a leaf (unused)
    Pose pose[kLanes];
    Jacobian<N> J[kLanes];      // the leaves' J
    const Jacobian<N>* Jp[kLanes];
    int state[kLanes];          // the inner candidates' next states
    double A[6][6][kLanes];     // lower triangle of J J^T
    double L[6][6][kLanes];     // strictly lower part used
    double d[6][kLanes];
    double inv_d[6][kLanes];
    double damping2[kLanes];
    bool ok[kLanes];
    double m[kLanes];
    double B[6][kRhs], X[6][kRhs];  // right-hand sides and solutions of solve6_many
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
  // eq. 2, the plant, FK at the next state (a new entry of the pool) and the UP node's |U|
  // sampled commands (section 3.1.2), which need only that pose. Then, with no random draw
  // left, the |Q| next states are factored side by side, and the rewards follow.
  [[gnu::noinline]] void inner_node(int i, const OpModel& op, Rng* rng) {
    const McNode& node = mc_[i];
    const State& s = states_[node.state];
    const int bq = p_.branch_q;
    const int first = cands_used_;
    for (int c = 0; c < bq; ++c) {  // bound: kMaxBranchQ
      const int si = states_used_++;
      State& next = states_[si];
      lane_.state[c] = si;
      draw_z(s, c, &next.z, rng);
      move(node, s, next.z, &next.q, &next.v, &lane_.qdot[c]);
      kinematics(next.q, &next.pose, &next.J);
      if (node.layer == 0) {
        root_z_[c] = next.z;
        root_qdot_[c] = lane_.qdot[c];
      }
      Cand& cd = cand_[cands_used_++];
      cd.first_child = nodes_used_;
      sample_commands(si, node.layer + 1, op, rng);
    }
    factor_states(bq);
    for (int c = 0; c < bq; ++c) {  // bound: kMaxBranchQ
      const State& next = states_[lane_.state[c]];
      cand_[first + c].reward = reward(s, lane_.qdot[c], next.q, next.pose, lane_.m[c]);
    }
  }

  // The |Q| candidates of an MC node in the last layer. Nothing random happens between their z
  // draws (no UP nodes follow), so the draws come first, in candidate order as above; then the
  // |Q| solves of eq. 2 side by side, the plant and FK per candidate, and the |Q|
  // manipulabilities (their J's only use) side by side.
  [[gnu::noinline]] void leaf_node(int i, Rng* rng) {
    const McNode& node = mc_[i];
    const State& s = states_[node.state];
    const int bq = p_.branch_q;
    for (int c = 0; c < bq; ++c) draw_z(s, c, &lane_.z[c], rng);  // bound: kMaxBranchQ
    solve_lanes(s, node.u, bq);
    for (int c = 0; c < bq; ++c) {  // bound: kMaxBranchQ
      lane_.q[c] = s.q;
      lane_.v = s.v;
      plant_step_closed<N>(plant_, lane_.qdot[c], layer_dt_, &lane_.q[c], &lane_.v);
      kinematics(lane_.q[c], &lane_.pose[c], &lane_.J[c]);
      lane_.Jp[c] = &lane_.J[c];
    }
    gram(bq);
    ldl(nullptr);
    for (int c = 0; c < bq; ++c) {  // bound: kMaxBranchQ
      Cand& cd = cand_[cands_used_++];
      cd.reward = reward(s, lane_.qdot[c], lane_.q[c], lane_.pose[c], lane_.m[c]);
      cd.first_child = -1;
      if (node.layer == 0) {
        root_z_[c] = lane_.z[c];
        root_qdot_[c] = lane_.qdot[c];
      }
    }
  }

  // leaf_node() for MC nodes first .. nodes_used_-1 (the last layer, in order), with the plant,
  // FK+J, manipulability and reward of kLanes candidates at a time (pks/rollout_lanes.hpp's
  // LaneOps: each lane the scalar operations). The z draws and eq. 2 stay scalar and in
  // leaf_node's order, so the rng and every value are leaf_node's. Cost: per candidate one
  // scalar solve and 1/kLanes of the lane work.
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
      // eq. 2 as move() computes it, z + J^T A^-1 (u - J z), with each lane's state's J and
      // factor (gathered).
      double g[6 * N + 21 + 6][W];  // J, the strictly lower L (row by row), inv_d
      for (int l = 0; l < W; ++l) {  // bound: kLanes
        const State& s = states_[L.state[l]];
        for (int i = 0; i < 6 * N; ++i) g[i][l] = s.J.data()[i];  // bound: 6N
        int e = 6 * N;
        for (int r = 0; r < 6; ++r)  // bound: 6
          for (int k = 0; k < r; ++k) g[e++][l] = s.L[r][k];  // bound: r
        for (int r = 0; r < 6; ++r) g[6 * N + 15 + r][l] = s.inv_d[r];  // bound: 6
      }
      V Js[6 * N], Ls[6][6], inv_ds[6], z[N];
      for (int i = 0; i < 6 * N; ++i) Js[i] = lanes::load(g[i]);  // bound: 6N
      {
        int e = 6 * N;
        for (int r = 0; r < 6; ++r)  // bound: 6
          for (int k = 0; k < r; ++k) Ls[r][k] = lanes::load(g[e++]);  // bound: r
      }
      for (int r = 0; r < 6; ++r) inv_ds[r] = lanes::load(g[6 * N + 15 + r]);  // bound: 6
      for (int j = 0; j < N; ++j) z[j] = lanes::load(L.z[j]);  // bound: N joints
      V y[6], x[6];
      for (int r = 0; r < 6; ++r) {  // bound: 6 rows: forward substitution on u - J z
        V t[N];
        for (int k = 0; k < N; ++k) t[k] = Js[6 * k + r] * z[k];  // bound: N
        V acc = lanes::load(L.u[r]) - lanes::Halves<0, N>::of(t);
        for (int k = 0; k < r; ++k) acc -= Ls[r][k] * y[k];  // bound: r
        y[r] = acc;
      }
      for (int r = 5; r >= 0; --r) {  // bound: 6
        V acc = y[r] * inv_ds[r];
        for (int k = r + 1; k < 6; ++k) acc -= Ls[k][r] * x[k];  // bound: 5 - r
        x[r] = acc;
      }
      V qdot[N];
      for (int j = 0; j < N; ++j) {  // bound: N joints
        V t[6];
        for (int r = 0; r < 6; ++r) t[r] = Js[6 * j + r] * x[r];  // bound: 6
        qdot[j] = z[j] + lanes::Halves<0, 6>::of(t);
      }
      Ops::plant(plant_, layer_dt_, qdot, L.q, L.v);
      chain_->model()->fk_jacobian_lanes(&L.q[0][0], &L.pos[0][0], &L.R[0][0], &L.J[0][0]);
      V Lf[6][6], d[6], inv_d[6];
      lanes::Mask ok;
      Ops::factor(&L.J[0][0], lanes::splat(0.0), Lf, d, inv_d, &ok);
      V prod = lanes::splat(1.0);
      for (int c = 0; c < 6; ++c) prod *= d[c];  // bound: 6
      const V m = lanes::select(ok, lanes::vsqrt(prod), lanes::splat(0.0));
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
    // N normals in draw order (with lanes side by side, LaneOps::normals: the same values).
    double n[N];
    if constexpr (Profile::kRolloutLanes) {
      std::uint64_t bits[N];
      for (int j = 0; j < N; ++j) bits[j] = rng->next_u64();  // bound: N joints
      LaneOps<N>::normals(bits, N, n, 1);
    } else {
      for (int j = 0; j < N; ++j) n[j] = rng->normal();  // bound: N joints
    }
    for (int j = 0; j < N; ++j) {  // bound: N joints (eqs. 3-4)
      const double mean = 0.5 * (s.z(j) + s.grad(j));
      const double d = s.z(j) - s.grad(j);
      (*z)(j) = mean + std::sqrt(0.5 * d * d) * n[j];
    }
  }

  // (J J^T + lambda^2 I)^-1 b for the K columns of lane_.B into lane_.X, with state s's factor:
  // PseudoInverse::solve6's operations per column, the columns innermost.
  template <int K>
  void solve6_many(const State& s) {
    const auto& B = lane_.B;
    auto& X = lane_.X;
    double y[6][K];
    for (int r = 0; r < 6; ++r) {  // bound: 6
      double acc[K];
      for (int i = 0; i < K; ++i) acc[i] = B[r][i];  // bound: K
      for (int k = 0; k < r; ++k) {  // bound: r
        for (int i = 0; i < K; ++i) acc[i] -= s.L[r][k] * y[k][i];  // bound: K
      }
      for (int i = 0; i < K; ++i) y[r][i] = acc[i];  // bound: K
    }
    for (int r = 5; r >= 0; --r) {  // bound: 6
      double acc[K];
      for (int i = 0; i < K; ++i) acc[i] = y[r][i] * s.inv_d[r];  // bound: K
      for (int k = r + 1; k < 6; ++k) {  // bound: 5 - r
        for (int i = 0; i < K; ++i) acc[i] -= s.L[k][r] * X[k][i];  // bound: K
      }
      for (int i = 0; i < K; ++i) X[r][i] = acc[i];  // bound: K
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

  // eq. 2 (as in move()) for the leaves' lane_.z[0..nl) side by side into lane_.qdot.
  [[gnu::noinline]] void solve_lanes(const State& s, const Vec6& u, int nl) {
    for (int c = 0; c < kLanes; ++c) {  // bound: kLanes
      const Vec6 r = u - s.J * lane_.z[c < nl ? c : 0];
      for (int k = 0; k < 6; ++k) lane_.B[k][c] = r(k);  // bound: 6
    }
    solve6_many<kLanes>(s);
    for (int c = 0; c < nl; ++c) {  // bound: kLanes
      Vec6 y;
      for (int k = 0; k < 6; ++k) y(k) = lane_.X[k][c];  // bound: 6
      lane_.qdot[c] = lane_.z[c] + s.J.transpose() * y;
    }
  }

  // A = J J^T (lower triangle) for lanes [0, nl) from lane_.Jp; lanes >= nl repeat lane 0.
  // PseudoInverse::factor's operations.
  [[gnu::noinline]] void gram(int nl) {
    constexpr int W = kLanes;
    LaneScratch& t = lane_;
    for (int l = nl; l < W; ++l) t.Jp[l] = t.Jp[0];  // bound: W lanes
    for (int r = 0; r < 6; ++r) {  // bound: 6 rows
      for (int c = 0; c <= r; ++c) {  // bound: r + 1 columns
        double acc[W];
        for (int l = 0; l < W; ++l) acc[l] = 0.0;  // bound: W lanes
        for (int k = 0; k < N; ++k) {  // bound: N
          for (int l = 0; l < W; ++l) acc[l] += (*t.Jp[l])(r, k) * (*t.Jp[l])(c, k);  // bound: W
        }
        for (int l = 0; l < W; ++l) t.A[r][c][l] = acc[l];  // bound: W lanes
      }
    }
  }

  // LDL^T of A + diag(damping2) per lane (PseudoInverse::factor's operations; damping2 null:
  // zero), and m = sqrt(prod D) (0 where A + damping2 is not numerically positive definite).
  [[gnu::noinline]] void ldl(const double* damping2) {
    constexpr int W = kLanes;
    LaneScratch& t = lane_;
    for (int l = 0; l < W; ++l) t.ok[l] = true;  // bound: W lanes
    for (int c = 0; c < 6; ++c) {  // bound: 6 columns
      double d[W];
      for (int l = 0; l < W; ++l) d[l] = t.A[c][c][l] + (damping2 ? damping2[l] : 0.0);  // bound: W
      for (int k = 0; k < c; ++k) {  // bound: c
        for (int l = 0; l < W; ++l) d[l] -= t.L[c][k][l] * t.L[c][k][l] * t.d[k][l];  // bound: W
      }
      for (int l = 0; l < W; ++l) {  // bound: W lanes
        t.ok[l] = t.ok[l] && d[l] > 0.0;
        t.d[c][l] = d[l];
        t.inv_d[c][l] = 1.0 / d[l];
      }
      for (int r = c + 1; r < 6; ++r) {  // bound: 5 - c rows
        double acc[W];
        for (int l = 0; l < W; ++l) acc[l] = t.A[r][c][l];  // bound: W lanes
        for (int k = 0; k < c; ++k) {  // bound: c
          for (int l = 0; l < W; ++l) acc[l] -= t.L[r][k][l] * t.L[c][k][l] * t.d[k][l];  // bound: W
        }
        for (int l = 0; l < W; ++l) t.L[r][c][l] = acc[l] * t.inv_d[c][l];  // bound: W lanes
      }
    }
    for (int l = 0; l < W; ++l) {  // bound: W lanes
      double m = 1.0;
      for (int c = 0; c < 6; ++c) m *= t.d[c][l];  // bound: 6
      t.m[l] = t.ok[l] ? std::sqrt(m) : 0.0;
    }
  }

  // The states lane_.state[0..nl) (their J from FK): the undamped LDL^T (its m is the reward's
  // R2), the gradient from it, then the damping of Chain::evaluate (lambda^2 = damping_max^2
  // (1 - m/m0)^2 below m0) where it applies; the final factor is stored in each state. Equal,
  // bit for bit, to Chain::evaluate and manipulability_gradient() per state. lane_.m keeps
  // the undamped m.
  [[gnu::noinline]] void factor_states(int nl) {
    LaneScratch& t = lane_;
    for (int l = 0; l < nl; ++l) t.Jp[l] = &states_[t.state[l]].J;  // bound: kLanes
    gram(nl);
    ldl(nullptr);
    double m[kLanes];
    for (int l = 0; l < kLanes; ++l) m[l] = t.m[l];  // bound: kLanes
    bool damp = false;
    const double m0 = p_.damping_manip_threshold, dmax = p_.damping_max;
    for (int l = 0; l < nl; ++l) {  // bound: kLanes
      State& s = states_[t.state[l]];
      store_factor(l, &s);
      if (p_.branch_q > 1) gradient(l, &s);
      t.damping2[l] = 0.0;
      if (damping_applies(m[l], dmax, m0)) {
        t.damping2[l] = damping_lambda2(m[l], dmax, m0);
        damp = true;
      }
    }
    if (damp) {
      // Every lane refactored, with 0 for the undamped ones (A + 0.0 == A: the same factor).
      for (int l = nl; l < kLanes; ++l) t.damping2[l] = 0.0;  // bound: kLanes
      ldl(t.damping2);
      for (int l = 0; l < nl; ++l) store_factor(l, &states_[t.state[l]]);  // bound: kLanes
    }
    for (int l = 0; l < kLanes; ++l) t.m[l] = m[l];  // bound: kLanes
  }

  // Lane l's factor into s; zeros where it failed, as PseudoInverse::factor leaves them (the
  // solves then return 0).
  void store_factor(int l, State* s) const {
    const bool ok = lane_.ok[l];
    for (int r = 0; r < 6; ++r) {  // bound: 6
      for (int k = 0; k < r; ++k) s->L[r][k] = ok ? lane_.L[r][k][l] : 0.0;  // bound: r
      s->inv_d[r] = ok ? lane_.inv_d[r][l] : 0.0;
    }
  }

  // manipulability_gradient() at state s from lane l's undamped factor (stored in s): the N
  // solves for W side by side, then manipulability_gradient_combine.
  [[gnu::noinline]] void gradient(int l, State* s) {
    s->grad.setZero();
    if (!lane_.ok[l] || !(lane_.m[l] > 0.0)) return;
    for (int r = 0; r < 6; ++r) {  // bound: 6
      for (int i = 0; i < N; ++i) lane_.B[r][i] = s->J(r, i);  // bound: N
    }
    solve6_many<N>(*s);
    for (int i = 0; i < N; ++i) {  // bound: N
      for (int r = 0; r < 6; ++r) w_[i](r) = lane_.X[r][i];  // bound: 6
    }
    manipulability_gradient_combine<N>(s->J, w_, lane_.m[l], chain_->types(), &s->grad);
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
  LaneScratch lane_;
  Vec6 w_[N];                      // the gradient's W = (J J^T)^-1 J
};

}  // namespace pks
