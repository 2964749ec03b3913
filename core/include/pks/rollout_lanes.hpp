// SPDX-License-Identifier: MIT
// PrediKCS rollouts in lanes: up to kLanes rollouts of one arm (the same start state, the same
// target, each with its own goal and noise) advanced in lockstep, one lane per rollout
// (docs/design.md, "Rollouts in lanes").
//
// Each lane computes exactly what PrediKCS::step_once computes for its rollout, operation for
// operation, so every reward and state is the scalar path's bit for bit
// (tests/core/test_lanes.cpp compares them on random states). The scalar functions this mirrors:
//   OperatorModel::sample_command (goal model)  -> command()
//   Chain::difference, PseudoInverse::solve_with_nullspace -> joint_command()
//   plant_step_closed                              -> plant()
//   Chain::evaluate (fk_jacobian, factor, damping) -> evaluate()
//   transition_reward                              -> reward()
// Most of these are the scalar code's own templates instantiated on V (docs/design.md, "One
// definition for a double and for lanes"): the goal model's command (twist_toward,
// rotation_log, goal_model_command), the LDL^T and its substitution, eq. 10
// (ldl6_solve_with_nullspace), the damping rule, the angle reduction, the plant
// (plant_detail::joints_step_closed), the J J^T and the whole reward (transition_reward<T>).
// Eigen's fixed-size products and norms sum in halves (lanes::Halves); the hand-written loops
// of PseudoInverse sum in order. Branches become selects; the one branch taken too rarely to
// be worth a select (rotation_log near pi) runs the scalar function for the lanes that need it.
//
// Cost: kLanes rollouts of L steps side by side, every part in lanes (atan2 and log too:
// lanes::vatan2, lanes::vlog); the search's rate against one rollout at a time is in
// docs/benchmarks.md (make bench).
// Memory: this object, ~(13 L + 2 L N + 9 N + 73) * kLanes doubles, 6 L ints and 6 L kLanes
// 16-bit indices (L = MaxSteps); nothing else, nothing allocated.
#pragma once

#include <cmath>

#include "pks/chain.hpp"
#include "pks/lanes.hpp"
#include "pks/operator_model.hpp"
#include "pks/plant.hpp"
#include "pks/pose.hpp"
#include "pks/rng.hpp"

namespace pks {

// The lane versions of scalar functions that both the PrediKCS rollout lanes and the PrediKCT
// leaves use; each lane computes the scalar function's operations on its own values.
template <int N>
struct LaneOps {
  static constexpr int W = lanes::kLanes;
  using V = lanes::V;
  using Mask = lanes::Mask;
  static Mask all() { return Mask{} - 1; }

  // PseudoInverse::factor on every lane (failed lanes get the zeros the scalar code leaves): J
  // stored [entry][lane], 6 N entries (the one definitions gram6 and ldl6).
  static void factor(const double* J, V damping2, V (&L)[6][6], V (&d)[6], V (&inv_d)[6], Mask* ok_out) {
    V A[6][6];
    gram6<N, V>(J, A);
    for (int r = 0; r < 6; ++r) A[r][r] += damping2;  // bound: 6 rows
    const Mask ok = ldl6(A, L, d, inv_d);
    *ok_out = ok;
    if (lanes::bits(ok) == (1u << W) - 1u) return;  // every lane positive (nearly always)
    const V zero = lanes::splat(0.0);
    for (int r = 0; r < 6; ++r) {  // bound: 6
      d[r] = lanes::select(ok, d[r], zero);
      inv_d[r] = lanes::select(ok, inv_d[r], zero);
      for (int k = 0; k < r; ++k) L[r][k] = lanes::select(ok, L[r][k], zero);  // bound: r
    }
  }

  // plant_step_closed on every lane (the one definition, plant_detail::joints_step_closed): from
  // (q, v) into (q_out, v_out), which may be the same arrays, for the substeps S of one step
  // (plant_substeps_of).
  static void plant(const PlantLimits& P, const PlantSubsteps& S, const V* qdot,
                    const double (*q)[W], const double (*v)[W], double (*q_out)[W],
                    double (*v_out)[W]) {
    V qj[N], vj[N];
    for (int j = 0; j < N; ++j) {  // bound: N joints
      qj[j] = lanes::load(q[j]);
      vj[j] = lanes::load(v[j]);
    }
    plant_detail::joints_step_closed<V, N>(qdot, P, 0, S.n, S.d, S.ad, qj, vj);
    for (int j = 0; j < N; ++j) {  // bound: N joints
      lanes::store(q_out[j], qj[j]);
      lanes::store(v_out[j], vj[j]);
    }
  }

  // Rng::normal_from_bits of kLanes raw rng words side by side, both branches as selects (the
  // tails, 4.85% of draws, only where a lane has one). The one lane form of the normals, for
  // normals() and the rollout lanes' words (RolloutLanes::normals_from_rng).
  static V normal_of(Mask b) {
    const V u = uniform_of(b);
    const V x = Rng::NormalCoefficients::central(u);
    return lanes::bits(tail_of(u)) != 0u ? with_tail(u, x) : x;
  }
  // Its pieces (normals_from_rng defers the tails): Rng::uniform_open of the words (the top 53
  // bits, + 0.5, times 2^-53), the lanes in a tail, and x with those lanes' tail formula.
  static V uniform_of(Mask b) {
    const V u0 = (lanes::top53(b) + 0.5) * 0x1.0p-53;
    return lanes::select(u0 < 1.0, u0, lanes::splat(Rng::kBelowOne));
  }
  static Mask tail_of(V u) {
    using C = Rng::NormalCoefficients;
    return (u < C::p_low) | (u > 1.0 - C::p_low);
  }
  static V with_tail(V u, V x) { return lanes::select(tail_of(u), tail_value(u), x); }
  // The tail formula's value in every lane (in a central lane it runs on log(0.5 .. 1), harmless
  // and discarded by the caller).
  static V tail_value(V u) {
    using C = Rng::NormalCoefficients;
    const Mask lo = u < C::p_low;
    const V t = lanes::vsqrt(-2.0 * lanes::vlog(lanes::select(lo, u, 1.0 - u)));
    const V xt = C::tail(t);
    return lanes::select(lo, xt, -xt);
  }

  // Rng::normal_from_bits of count raw rng words into out[0 .. count): kLanes draws at a time
  // (normal_of; PrediKCT's z draws).
  static void normals(const std::uint64_t* bits, int count, double* out) {
    for (int f = 0; f < count; f += W) {  // bound: count / kLanes + 1
      // A last partial group is padded with the word of u = 0.5 (central; never stored).
      const int n = count - f < W ? count - f : W;
      Mask b;
      if (n == W) {
        __builtin_memcpy(&b, bits + f, sizeof b);  // straight from the words (no copy to stall on)
      } else {
        std::uint64_t word[W];
        for (int i = 0; i < W; ++i) word[i] = i < n ? bits[f + i] : 0x8000000000000000ULL;  // bound: kLanes
        __builtin_memcpy(&b, word, sizeof b);
      }
      const V x = normal_of(b);
      double xs[W];
      __builtin_memcpy(xs, &x, sizeof xs);
      for (int i = 0; i < n; ++i) out[f + i] = xs[i];  // bound: kLanes
    }
  }
};

// N normal draws of *rng into out[0 .. N): Rng::normal() N times, the same words and values;
// with Lanes (a profile with rollout lanes, on a target where they pay) kLanes of them side by
// side (LaneOps::normals), one division and no branch per draw. VOO's Gaussian tries and
// PrediKCT's z draws.
template <int N, bool Lanes>
inline void normal_draws(Rng* rng, double* out) {
  if constexpr (Lanes && lanes::kPays) {
    std::uint64_t bits[N];
    for (int j = 0; j < N; ++j) bits[j] = rng->next_u64();  // bound: N
    LaneOps<N>::normals(bits, N, out);
  } else {
    for (int j = 0; j < N; ++j) out[j] = rng->normal();  // bound: N
  }
}

// What a batch of rollout lanes starts from (RolloutLanes::begin): the start state, each lane's
// arm target and goal, and the search's parameters.
template <int N>
struct LaneSetup {
  const Chain<N>* chain;
  PlantLimits plant;
  double dt, alpha, damping_max, damping_m0;
  RewardWeights reward;
  const double* target[lanes::kLanes];  // each lane's arm's q* (eq. 9), N entries
  const double* q0;        // N: start state of every rollout
  const double* v0;        // N
  const ChainEval<N>* ev0; // evaluation at q0
  const Pose* goal[lanes::kLanes];  // each lane's goal (section 4.2.2)
  double noise_frac;       // OperatorModel::noise_frac()
  double speed;            // OperatorModel::command_speed()
  int steps;               // L <= MaxSteps
};

template <int N, int MaxSteps>
class RolloutLanes {
 public:
  static constexpr int W = lanes::kLanes;
  using V = lanes::V;
  using Mask = lanes::Mask;
  using Ops = LaneOps<N>;

  using Setup = LaneSetup<N>;

  // Inputs: normal[6 s + i][l] is the i-th normal draw of step s of lane l, in the order
  // sample_command draws them (normals_from_rng), kLanes lanes' draws side by side. (One
  // row per draw, so that every access stays inside its row: pointer arithmetic across the
  // rows of a [MaxSteps][6][W] array is undefined, and g++ 12 warned of it in a variant.)
  alignas(lanes::kAlign) double normal[MaxSteps * 6][W];
  // Outputs: the reward of each step, and the state before each step (hist[s]; hist[L] after
  // the last), for storing alignment states and for continuing a lane in scalar code.
  alignas(lanes::kAlign) double reward_out[MaxSteps][W];
  alignas(lanes::kAlign) double q_hist[MaxSteps + 1][N][W];
  alignas(lanes::kAlign) double v_hist[MaxSteps + 1][N][W];

  // The normal draws 0 .. count-1 of every lane (Rng::normal_from_bits of each rng word, the
  // values of the scalar search's draws), lane l's words drawn from the generator state
  // st[0 .. 3][l]: Rng::advance in lanes, one vector of words per draw, each turned at once into
  // its normals by LaneOps::normal_of's pieces, the same operations. Cost: count generator steps
  // and normal_of in lanes. (Not inlined: its time is its own in make profile.)
  [[gnu::noinline]] void normals_from_rng(const std::uint64_t (&st)[4][W], int count) {
    lanes::UMask s[4];
    for (int i = 0; i < 4; ++i) __builtin_memcpy(&s[i], st[i], sizeof s[i]);  // bound: 4 words
    // First every vector's central values, listing the vectors with a tail lane (and their u)
    // without a branch: a third of them have one at 8 lanes, unpredictably, and the branch's
    // misses cost more than the list (docs/benchmarks.md).
    int n = 0;
    for (int k = 0; k < count; ++k) {  // bound: 6 MaxSteps
      const lanes::UMask w = Rng::advance(s);
      const V u = Ops::uniform_of(reinterpret_cast<Mask>(w));
      lanes::store(normal[k], Rng::NormalCoefficients::central(u));
      lanes::store(tail_u_ + n * W, u);
      tail_k_[n] = k;
      n += lanes::bits(Ops::tail_of(u)) != 0u ? 1 : 0;
    }
    // Then the listed vectors' tail lanes packed into tail_u_'s front (in place: vector i's
    // lanes go to c <= i kLanes, over lanes already read), kLanes of them per vector of the tail
    // formula, each value stored back into its lane: a listed vector has ~1.2 tail lanes of 8,
    // so this computes ~1/6 of the tail formulas that one per listed vector would
    // (docs/benchmarks.md, "The normals' tails packed"). Each tail lane gets the same
    // operations, so the same bits.
    int c = 0;
    for (int i = 0; i < n; ++i) {  // bound: 6 MaxSteps
      const V u = lanes::load(tail_u_ + i * W);
      c += lanes::pack(lanes::bits(Ops::tail_of(u)), u, tail_k_[i] * W, tail_u_ + c, tail_at_ + c);
    }
    // A last partial vector reads entries past c: u's of this call or the zeros AVX-512's pack
    // leaves; the formula is finite on both (log(0) is -1023 log 2 here), and they are discarded.
    for (int g = 0; g < c; g += W) {  // bound: 6 MaxSteps
      double x[W];
      lanes::store(x, Ops::tail_value(lanes::load(tail_u_ + g)));
      const int e = c - g < W ? c - g : W;
      for (int i = 0; i < e; ++i) {  // bound: kLanes
        const int at = tail_at_[g + i];
        normal[at / W][at % W] = x[i];
      }
    }
  }

  // Starts the lanes at S (kept: step() uses it; its pointers must stay valid until the last
  // step). Cost: one factorization in lanes.
  void begin(const Setup& S) {
    S_ = S;
    sub_ = plant_substeps_of(S.plant, S.dt);
    for (int j = 0; j < N; ++j) {  // bound: N joints
      for (int l = 0; l < W; ++l) {  // bound: kLanes
        q_hist[0][j][l] = S.q0[j];
        v_hist[0][j][l] = S.v0[j];
      }
    }
    broadcast(*S.ev0);
    for (int j = 0; j < N; ++j) {  // bound: N joints
      for (int l = 0; l < W; ++l) target_[j][l] = S.target[l][j];  // bound: kLanes
    }
    for (int i = 0; i < 3; ++i) {  // bound: 3
      for (int l = 0; l < W; ++l) gp_[i][l] = S.goal[l]->p(i);  // bound: kLanes
    }
    for (int i = 0; i < 9; ++i) {  // bound: 9
      for (int l = 0; l < W; ++l) gR_[i][l] = S.goal[l]->R.data()[i];  // bound: kLanes
    }
  }

  // Step s (0, 1, ... in order) of every lane: from the state hist[s], reward_out[s] and the
  // state hist[s + 1]. Cost: one lane step.
  void step(int s) {
    const Setup& S = S_;
    V u[6];
    command(S, s, u);
    V qdot[N];
    joint_command(S, q_hist[s], u, qdot);
    // The current pose is needed by the reward after the state moves on.
    V cp[3], cR[9];
    for (int i = 0; i < 3; ++i) cp[i] = lanes::load(pos_[i]);  // bound: 3
    for (int i = 0; i < 9; ++i) cR[i] = lanes::load(R_[i]);    // bound: 9
    Ops::plant(S.plant, sub_, qdot, q_hist[s], v_hist[s], q_hist[s + 1], v_hist[s + 1]);
    evaluate(S, q_hist[s + 1]);
    lanes::store(reward_out[s], reward(S, cp, cR, u, q_hist[s + 1]));
  }

 private:
  static V ld(const double* p) { return lanes::load(p); }

  void broadcast(const ChainEval<N>& e) {
    for (int l = 0; l < W; ++l) {  // bound: kLanes
      for (int i = 0; i < 3; ++i) pos_[i][l] = e.pose.p(i);          // bound: 3
      for (int i = 0; i < 9; ++i) R_[i][l] = e.pose.R.data()[i];     // bound: 9
      for (int i = 0; i < 6 * N; ++i) J_[i][l] = e.J().data()[i];      // bound: 6N
      m_[l] = e.m;
    }
    // The factorization: re-factor from J with the same damping (the same operations as the
    // scalar factor() that produced e.P, so the same bits).
    Mask ok;
    V L[6][6], d[6], inv_d[6];
    Ops::factor(&J_[0][0], lanes::splat(e.lambda2), L, d, inv_d, &ok);
    store_factor(L, d, inv_d);
  }

  // The factor is kept as doubles, each array aligned to one V (lanes::kAlign).
  void store_factor(const V (*L)[6], const V* d, const V* inv_d) {
    for (int r = 0; r < 6; ++r) {  // bound: 6
      lanes::store(d_[r], d[r]);
      lanes::store(inv_d_[r], inv_d[r]);
      for (int k = 0; k < r; ++k) lanes::store(L_[r][k], L[r][k]);  // bound: r
    }
  }

  // OperatorModel::sample_command, goal model (the one definition: twist_toward toward the
  // lane's goal, then goal_model_command).
  void command(const Setup& S, int s, V* u) const {
    V ustar[6], nrm[6];
    twist_toward<V>(&pos_[0][0], &R_[0][0], &gp_[0][0], &gR_[0][0], ustar);
    for (int i = 0; i < 6; ++i) nrm[i] = ld(normal[6 * s + i]);  // bound: 6
    goal_model_command<V>(ustar, nrm, S.noise_frac, S.speed, u);
  }

  // z = alpha * difference(target, q) (eq. 9), then solve_with_nullspace(u, z) (eq. 10: the one
  // definition, ldl6_solve_with_nullspace in pks/kinematics.hpp).
  void joint_command(const Setup& S, const double (*q)[W], const V* u, V* qdot) const {
    const JointType* types = S.chain->types();
    V z[N];
    for (int j = 0; j < N; ++j) {  // bound: N joints
      V dj = ld(target_[j]) - ld(q[j]);
      if (types[j] == JointType::kContinuous) dj = lanes::wrap_angle(dj);
      z[j] = S.alpha * dj;
    }
    ldl6_solve_with_nullspace<N, V>(&J_[0][0], &L_[0][0][0], &inv_d_[0][0], u, z, qdot);
  }

  // Chain::evaluate at the new state q.
  void evaluate(const Setup& S, const double (*q)[W]) {
    S.chain->model()->fk_jacobian_lanes(&q[0][0], &pos_[0][0], &R_[0][0], &J_[0][0]);
    Mask ok;
    V L[6][6], d[6], inv_d[6];
    Ops::factor(&J_[0][0], lanes::splat(0.0), L, d, inv_d, &ok);
    const V m = lanes::select(ok, ldl6_manipulability<V>(d), lanes::splat(0.0));
    lanes::store(m_, m);
    const Mask need = damping_applies(m, S.damping_max, S.damping_m0);
    if (lanes::bits(need) != 0u) {
      const V lambda2 =
          lanes::select(need, damping_lambda2(m, S.damping_max, S.damping_m0), lanes::splat(0.0));
      V L2[6][6], d2[6], inv2[6];
      Ops::factor(&J_[0][0], lambda2, L2, d2, inv2, &ok);
      for (int c = 0; c < 6; ++c) {  // bound: 6
        d[c] = lanes::select(need, d2[c], d[c]);
        inv_d[c] = lanes::select(need, inv2[c], inv_d[c]);
        for (int k = 0; k < c; ++k) L[c][k] = lanes::select(need, L2[c][k], L[c][k]);  // bound: c
      }
    }
    store_factor(L, d, inv_d);
  }

  // transition_reward (the one definition, pks/chain.hpp): from the pose before the step (cp,
  // cR), the command u, and the new state (q and the pose in pos_, R_).
  V reward(const Setup& S, const V* cp, const V* cR, const V* u, const double (*q)[W]) const {
    V pn[3], nR[9];
    for (int i = 0; i < 3; ++i) pn[i] = ld(pos_[i]);  // bound: 3
    for (int i = 0; i < 9; ++i) nR[i] = ld(R_[i]);    // bound: 9
    return transition_reward<V, N>(*S.chain, S.reward, cp, cR, u, S.dt, pn, nR, ld(m_),
                                   &q[0][0]);
  }

  // Lane state, [entry][lane]. Public like the outputs above only because the C ABI needs the
  // controller state standard-layout (one access level for all data members).
 public:
  alignas(lanes::kAlign) double pos_[3][W];
  alignas(lanes::kAlign) double R_[9][W];
  alignas(lanes::kAlign) double J_[6 * N][W];
  alignas(lanes::kAlign) double m_[W];
  alignas(lanes::kAlign) double L_[6][6][W];
  alignas(lanes::kAlign) double d_[6][W];
  alignas(lanes::kAlign) double inv_d_[6][W];
  alignas(lanes::kAlign) double target_[N][W];  // each lane's arm target
  alignas(lanes::kAlign) double gp_[3][W];  // each lane's goal pose
  alignas(lanes::kAlign) double gR_[9][W];
  // normals_from_rng's list of the vectors with a tail lane (their u, kLanes doubles each, and
  // their draw index), then of the tail lanes packed (u, and draw * kLanes + lane).
  alignas(lanes::kAlign) double tail_u_[6 * MaxSteps * W];
  int tail_k_[6 * MaxSteps];
  std::uint16_t tail_at_[6 * MaxSteps * W];
  static_assert(6 * MaxSteps * W <= 65536, "tail_at_ holds draw * kLanes + lane");
  Setup S_;
  PlantSubsteps sub_ = {1, 0.0, 0.0};  // S_'s plant substeps (begin)
};

// The rollout engine's lane side, as PrediKCS's search uses it: a batch of up to kLanes
// rollouts of the arm in progress computed side by side (RolloutLanes), which of the arm's
// rollouts it holds, how many lockstep steps are done, and the rng at each rollout's start (for
// PrediKCS::settle, which goes back to the draws made so far). A profile without lanes
// (Enabled false) gets the empty specialization below: never usable, never active, nothing
// stored, so that the search reads the same either way (no `if constexpr` in predikcs.hpp).
//
// The lanes an arm's last batch leaves free compute the first rollouts of the arm the search
// is expected to draw next ("ahead"; docs/design.md, "The next arm's rollouts ahead"). They
// are used only if that arm turns out to have the same target and start state and to start
// at the same point of the rng's sequence; then they are the rollouts the search would compute.
template <int N, int MaxSteps, bool Enabled>
class RolloutBatch {
 public:
  static constexpr int W = lanes::kLanes;
  using Setup = LaneSetup<N>;
  static constexpr bool kAhead = true;  // computes rollouts ahead (and so VOO guesses)

  // Whether the lanes compute what the scalar rollouts would: the paper's law only (eq. 10
  // undamped away from singularities, no executor, no pull cap), a robot whose generated code
  // has fk_jacobian_lanes, and an operator model the lanes implement (lanes_compatible).
  template <class OpModel>
  static bool usable(const Params& p, const Chain<N>& chain, const OpModel& op) {
    return p.rollout_lanes && !p.rollout_executor && !(p.law_damping > 0.0) &&
           !(p.pull_speed_max > 0.0) && chain.model()->fk_jacobian_lanes != nullptr &&
           op.lanes_compatible();
  }
  bool active() const { return active_; }
  void end() { active_ = false; }
  // Whether rollout r of the arm in progress is one of the batch's.
  bool holds(int r) const { return active_ && r >= r0_ && r < r1_; }
  int lane_of(int r) const { return r - r0_ + lane0_; }
  int first() const { return r0_; }
  int last() const { return r1_; }
  int steps_done() const { return steps_done_; }
  const Rng& start_rng(int l) const { return start_[l]; }

  // For rollouts of `draws` normal draws each (6 L, the Setup's steps; PrediKCS::init). Cost:
  // 256 x draws rng steps.
  void init(int draws) { jump_.build(draws); }
  // Starting rollouts [r0, r1): lane l's rng at its rollout's start, then its 6 L normal draws
  // (in the scalar search's order); an idle lane (l >= r1 - r0) repeats lane 0's draws.
  void begin_lane(int l, const Rng& at_start) { start_[l] = at_start; }
  // Lane l's draws are the next words of *rng, as many as init() was given: the lane keeps its
  // generator's state (begin() draws every lane's words side by side) and *rng is advanced past
  // them with one jump. Cost: one RngJump.
  void draw_normals(int l, Rng* rng) {
    for (int w = 0; w < 4; ++w) lane_rng_[w][l] = rng->word(w);  // bound: 4 words
    jump_.apply(rng);
  }
  void idle_lane(int l) {
    for (int w = 0; w < 4; ++w) lane_rng_[w][l] = lane_rng_[w][0];  // bound: 4 words
  }
  // Then the lanes start at S (S.chain valid until the last step). Cost: 6 L draws and normals
  // in lanes, and one factorization in lanes.
  void begin(const Setup& S, int r0, int r1) {
    lanes_.normals_from_rng(lane_rng_, 6 * S.steps);
    lanes_.begin(S);
    active_ = true;
    r0_ = r0;
    r1_ = r1;
    lane0_ = 0;
    steps_done_ = 0;
    drop_ahead();  // until plan_ahead
  }
  // One lockstep step of every lane; true after the last of `steps`. Cost: one lane step.
  bool step(int steps) {
    lanes_.step(steps_done_);
    if (++steps_done_ < steps) return false;
    ahead_.ready = ahead_.n > 0;
    return true;
  }
  // Rollout r's outputs for its first `steps` steps: the rewards and the stored states
  // (at most `states` of them, as floats).
  void out(int r, int steps, int states, double* reward, float (*q)[N]) const {
    const int l = lane_of(r);
    for (int st = 0; st < steps; ++st) reward[st] = lanes_.reward_out[st][l];  // bound: MaxSteps
    const int n = steps + 1 < states ? steps + 1 : states;
    for (int st = 0; st < n; ++st)  // bound: states
      for (int j = 0; j < N; ++j) q[st][j] = static_cast<float>(lanes_.q_hist[st][j][l]);  // bound: N
  }
  // Lane l's state before step s (for continuing its rollout in scalar code).
  void state(int s, int l, double* q, double* v) const {
    for (int j = 0; j < N; ++j) {  // bound: N joints
      q[j] = lanes_.q_hist[s][j][l];
      v[j] = lanes_.v_hist[s][j][l];
    }
  }

  // The rollouts ahead, after begin() (their lanes' words drawn before it, with begin_lane and
  // draw_normals): lanes [l0, l0 + n) hold rollouts 0 .. n-1 of an arm with this target, n > 0,
  // in cycle `cycle`; `at` is
  // the rng at the first one's start, `after` after the last one's draws, goal and p_gen the
  // goals they drew. Ready once the batch's lockstep steps are all done.
  void plan_ahead(int l0, int n, std::uint32_t cycle, const double* target, const Rng& at,
                  const Rng& after, const int* goal, const double* p_gen) {
    ahead_.l0 = l0;
    ahead_.n = n;
    ahead_.cycle = cycle;
    for (int j = 0; j < N; ++j) ahead_.target[j] = target[j];  // bound: N joints
    ahead_.at = at;
    ahead_.after = after;
    for (int i = 0; i < n; ++i) {  // bound: kLanes
      ahead_.goal[i] = goal[i];
      ahead_.p_gen[i] = p_gen[i];
    }
  }
  // Forgets them (a settle or a reset: the cycle or the window they assumed is gone).
  void drop_ahead() { ahead_.ready = false; ahead_.n = 0; }
  // For an arm starting its first rollout in cycle `cycle` with this target and the rng at
  // `rng`: how many of its rollouts are ready ahead (0 if they are another arm's). O(N).
  int ahead_for(std::uint32_t cycle, const double* target, const Rng& rng) const {
    if (active_ || !ahead_.ready || ahead_.cycle != cycle || !ahead_.at.same_state(rng)) return 0;
    for (int j = 0; j < N; ++j)  // bound: N joints
      if (!(ahead_.target[j] == target[j])) return 0;
    return ahead_.n;
  }
  // Takes them as the batch of rollouts [0, n) of the arm in progress, all steps done: their
  // goals (goal, p_gen; n entries) and the rng after their draws, as if drawn now.
  void take_ahead(int* goal, double* p_gen, Rng* rng) {
    for (int i = 0; i < ahead_.n; ++i) {  // bound: kLanes
      goal[i] = ahead_.goal[i];
      p_gen[i] = ahead_.p_gen[i];
    }
    *rng = ahead_.after;
    active_ = true;
    r0_ = 0;
    r1_ = ahead_.n;
    lane0_ = ahead_.l0;
    drop_ahead();
  }

 private:
  struct Ahead {
    bool ready = false;
    int l0 = 0, n = 0;
    std::uint32_t cycle = 0;
    double target[N] = {};
    Rng at, after;
    int goal[W] = {};
    double p_gen[W] = {};
  };
  bool active_ = false;
  int r0_ = 0, r1_ = 0;  // rollouts [r0, r1) of the arm in progress
  int lane0_ = 0;        // the lane of rollout r0
  int steps_done_ = 0;   // lockstep steps computed (during rollout r0: its step count)
  Rng start_[lanes::kLanes];
  std::uint64_t lane_rng_[4][W] = {};  // each lane's generator after its goal's draw
  RngJump jump_;                        // the rng past one rollout's normal draws
  Ahead ahead_;
  RolloutLanes<N, MaxSteps> lanes_;
};

template <int N, int MaxSteps>
class RolloutBatch<N, MaxSteps, false> {
 public:
  using Setup = LaneSetup<N>;
  static constexpr bool kAhead = false;
  template <class OpModel>
  static bool usable(const Params&, const Chain<N>&, const OpModel&) {
    return false;
  }
  bool active() const { return false; }
  void end() {}
  bool holds(int) const { return false; }
  int lane_of(int) const { return 0; }
  int first() const { return 0; }
  int last() const { return 0; }
  int steps_done() const { return 0; }
  Rng start_rng(int) const { return Rng(); }
  void init(int) {}
  void begin_lane(int, const Rng&) {}
  void draw_normals(int, Rng*) {}
  void idle_lane(int) {}
  void begin(const Setup&, int, int) {}
  bool step(int) { return true; }
  void out(int, int, int, double*, float (*)[N]) const {}
  void state(int, int, double*, double*) const {}
  void plan_ahead(int, int, std::uint32_t, const double*, const Rng&, const Rng&, const int*,
                  const double*) {}
  void drop_ahead() {}
  int ahead_for(std::uint32_t, const double*, const Rng&) const { return 0; }
  void take_ahead(int*, double*, Rng*) {}
};

}  // namespace pks
