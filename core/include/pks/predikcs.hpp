// SPDX-License-Identifier: MIT
// PrediKCS (section 4): a continuous-bandit search over nullspace targets q* (eq. 9) with
// Voronoi Optimistic Optimization (4.1.2), k Monte Carlo rollouts per arm (eq. 11) scored by
// their discounted return (eq. 12), a rolling window of tau seconds of arms (4.1.1) reused by
// temporal alignment (eq. 13) and importance sampling (eq. 21).
//
// The search is resumable and spends its budget in units: one unit is one rollout step (with
// rollout lanes: one lockstep step of the batch, the first also drawing the batch's random
// numbers; the batch's other rollouts' units only count, and so do those of the rollouts an
// earlier batch computed ahead in its free lanes), one re-evaluation of a stored arm, or one
// VOO try of a new arm (a try replayed from its guess: without its Voronoi scan). Between
// units the caller may check a deadline. Capacities come from the Profile; nothing is
// allocated.
#pragma once

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "pks/chain.hpp"
#include "pks/executor.hpp"
#include "pks/operator_model.hpp"
#include "pks/rollout_lanes.hpp"
#include "pks/voronoi.hpp"

namespace pks {

struct SearchStats {
  std::uint64_t rollout_steps = 0;   // every rollout step ever taken
  std::uint64_t rollouts = 0;        // completed rollouts
  std::uint64_t arms_completed = 0;  // arms whose k rollouts finished
  std::uint64_t arms_dropped = 0;    // arms whose rollouts all failed alignment
  std::uint64_t arms_expired = 0;    // arms older than tau
  std::uint64_t reevaluations = 0;   // arms re-scored at a newer state
  std::uint64_t voo_uniform = 0, voo_gaussian = 0, voo_cell_misses = 0;
  std::uint64_t lane_batches = 0;  // batches of rollouts computed in lanes (rollout_lanes.hpp)
  std::uint64_t lane_settles = 0;  // batches ended early by the next cycle or a reset
  std::uint64_t lane_ahead = 0;    // arms whose first rollouts were computed ahead
  std::uint64_t voo_guessed = 0;   // Gaussian draws replayed from a guess (next_target)
};

// The nullspace pull of eq. 9, z = alpha (q* - q) (continuous joints wrapped), capped at
// pull_speed_max (largest joint speed; direction kept). The one definition of the pull: the
// PrediKCS fast path and rollouts (PrediKCS::pull) and a caller's target
// (Controller::set_nullspace_target) use it. O(N).
template <int N>
VecN<N> nullspace_pull(const Chain<N>& chain, const Params& p, const VecN<N>& target,
                       const VecN<N>& q) {
  VecN<N> z = p.alpha * chain.difference(target, q);
  if (p.pull_speed_max > 0.0) {
    const double big = z.cwiseAbs().maxCoeff();
    if (big > p.pull_speed_max) z *= p.pull_speed_max / big;
  }
  return z;
}

// Passes of eq. 10's nullspace projection (PseudoInverse::project_nullspace): two with
// law_damping (the damped projection's leak into the task squared), else eq. 10's one. O(1).
inline int law_nullspace_passes(const Params& p) { return p.law_damping > 0.0 ? 2 : 1; }

// PrediKCS's law with law_damping: damped least squares with the constant lambda, its task
// weighted as the study's pose distance (eq. 22) when law_angular_weight != 1: the angular rows
// of J and of the twist times that weight, so that where the twist cannot be followed exactly
// the solve trades linear against angular error as eq. 22 does (W J qdot = W u is J qdot = u
// where it can). The one definition of the law's factorization and twist: the fast path
// (Controller::task_part) and the rollouts (PrediKCS::evaluate, law) use them. ev holds the
// unweighted J and m; ev->P its weighted factor. Cost: the LDL^T alone, or with the weight
// 3 N + 15 multiplications more (PseudoInverse::refactor_weighted). Must follow the undamped
// factor of ev->J (Chain::evaluate).
template <int N>
void law_factor(const Params& p, ChainEval<N>* ev) {
  if (p.law_angular_weight != 1.0)
    ev->P.refactor_weighted(p.law_angular_weight, p.law_damping * p.law_damping);
  else
    ev->P.refactor(p.law_damping * p.law_damping);  // J J^T from the undamped factor
}
inline bool law_weighted(const Params& p) { return p.law_damping > 0.0 && p.law_angular_weight != 1.0; }
// The twist as the law's factorization takes it: u becomes W u (law_factor), in place. O(1).
inline void law_twist(const Params& p, Vec6* u) {
  if (law_weighted(p)) u->template tail<3>() *= p.law_angular_weight;
}

template <class Profile>
class PrediKCS {
 public:
  static constexpr int N = Profile::kDof;
  using Vec = VecN<N>;
  // Short units (a re-scoring of a stored arm, a VOO try) run in groups of up to this many after
  // one stop() question: a re-scoring takes ~115-260 ns (pks-bench-core --rescore), a timed
  // call's question (a clock read) ~26 ns plus two indirect calls (pks-bench-deadline).
  static constexpr int kShortGroup = 4;
  using OpModel = OperatorModel<Profile::kMaxGoals>;

  // Derived sizes of a parameter set (also used to validate it against the profile).
  struct Sizes {
    int horizon_steps;  // H = h / dt: eq. 12 sums i = 0..H
    int steps;          // L = ceil((tau + h) / dt) + 1 rewards per rollout
    int align_states;   // predicted states kept for alignment: round(tau / dt) + 2, at most L
  };
  static Sizes sizes_for(const Params& p) {
    Sizes s;
    s.horizon_steps = static_cast<int>(std::lround(p.h / p.dt));
    s.steps = static_cast<int>(std::ceil((p.tau + p.h) / p.dt - 1e-9)) + 1;
    s.align_states = static_cast<int>(std::lround(p.tau / p.dt)) + 2;
    if (s.align_states > s.steps) s.align_states = s.steps;
    return s;
  }
  static bool fits(const Params& p) {
    if (!(p.dt > 0.0) || !(p.h >= 0.0) || !(p.tau >= 0.0)) return false;
    // Far too long (or not finite) before the sizes are converted to integers.
    if (!((p.tau + p.h) / p.dt <= Profile::kMaxSteps)) return false;
    const Sizes s = sizes_for(p);
    return p.k >= 1 && p.k <= Profile::kMaxRollouts && s.steps <= Profile::kMaxSteps &&
           s.align_states <= Profile::kMaxAlignStates && p.voo_tries >= 1 && p.voo_tries <= 64;
  }

  void init(const Params& p, const Chain<N>* chain) {
    p_ = p;
    chain_ = chain;
    sz_ = sizes_for(p);
    batch_.init(6 * sz_.steps);
    plant_ = chain->plant_limits(p.accel_limit, p.plant_substep_s);
    plant_sub_ = plant_substeps_of(plant_, p.dt);
    cells_.init(*chain);
    for (int j = 0; j < N; ++j) {  // bound: N joints
      const double range = chain->bounded(j) ? chain->upper()[j] - chain->lower()[j] : kTwoPi;
      sigma_[j] = std::sqrt(p.voo_sigma_frac * range);  // the original's variance convention
    }
    double g = 1.0;
    for (int i = 0; i < Profile::kMaxSteps; ++i) {  // bound: kMaxSteps
      discount_[i] = g;
      g *= p.gamma;
    }
    reset();
  }

  // Forgets every arm (not the statistics).
  void reset() {
    head_ = 0;
    count_ = 0;
    for (int i = 0; i < Profile::kMaxArms; ++i) set_alive(i, false);  // bound: kMaxArms
    work_.active = false;
    work_.ev0_set = false;
    batch_.end();
    batch_.drop_ahead();
    draw_.active = false;
    guess_.valid = false;
    has_best_ = false;
    best_slot_ = -1;
    incumbent_slot_ = -1;
    pending_reeval_ = false;
    reeval_cursor_ = 0;
    cycle_ = 0;
  }

  // Ends a batch of rollout lanes early (call before begin_cycle() and reset()): the search then
  // continues exactly where the one-rollout-at-a-time search would be. The rng goes back to
  // the draws the rollouts so far have consumed, and a rollout in progress continues in scalar
  // code from its lane's state. Later rollouts of the arm are computed afresh, with the next
  // cycle's operator model, as the scalar search computes them. Cost: one Chain::evaluate and at
  // most 1 + 6 kMaxSteps rng draws.
  void settle(Rng* rng) {
    batch_.drop_ahead();
    if (!batch_.active()) return;
    const bool mine = work_.active && batch_.holds(work_.rollout);
    batch_.end();
    ++stats_.lane_settles;
    if (!mine) return;
    const int l = batch_.lane_of(work_.rollout);
    *rng = batch_.start_rng(l);
    // Rollout r's draws so far: none before its first step, then its goal and 6 per step.
    const int draws = work_.step == 0 ? 0 : 1 + 6 * work_.step;
    for (int i = 0; i < draws; ++i) rng->next_u64();  // bound: 1 + 6 kMaxSteps
    if (work_.step == 0) return;
    // The batch's first rollout, midway: its steps so far into the arm, then scalar code on.
    lanes_out(work_.rollout, work_.step);
    batch_.state(work_.step, l, work_.q.data(), work_.v.data());
    work_.goal = arms_[work_.slot].r[work_.rollout].goal;
    work_.cur = 0;
    evaluate(work_.q, &work_.ev[0]);
  }

  // A new control cycle: the actual state the window is aligned to. Evicts arms older than tau
  // (an expiring best arm is queued for fresh rollouts) and marks all arms for re-evaluation.
  // Cost: O(expired arms), at most kMaxArms.
  void begin_cycle(double now_s, const Vec& q, const Vec& v, const OpModel* op) {
    now_ = now_s;
    q_now_ = q;
    v_now_ = v;
    op_ = op;
    ++cycle_;
    incumbent_slot_ = best_slot_;
    reeval_cursor_ = 0;
    draw_.active = false;  // the best arm may change with this cycle's state: draw afresh
    // Evict from the oldest end. An arm exactly tau old is still in the window.
    while (count_ > 0) {  // bound: kMaxArms
      const int tail = slot_at(0);
      if (work_.active && tail == work_.slot) break;  // the arm being rolled out stays
      Arm& a = arms_[tail];
      if (a.alive && !(now_ - a.t_gen > p_.tau + 1e-9)) break;
      evict_tail();
    }
  }

  // Spends at most `units` units of search. Returns the units spent (less only when a unit
  // cannot be made, which does not happen once initialised). stop is asked before every unit
  // that computes, and stops the search when it returns true, except inside a group of short
  // units: up to kShortGroup re-scorings or VOO tries in a row follow one question (a timed
  // call's question is a clock read: asked before each, the reads took ~8% of a 1 ms call's
  // samples; grouped, the search completed ~6% more arms per
  // call, docs/benchmarks.md, "Fewer clock reads"). The units that only count (the steps of a
  // batch's rollouts that the lanes computed with its first, counts_only()) take no time and
  // are spent without asking it. Which units run, in which order, depends only on `units` and
  // on when stop says yes, so a budget in units gives the same search as before.
  template <class StopFn>
  std::int64_t search(std::int64_t units, Rng* rng, StopFn&& stop) {
    std::int64_t spent = 0;
    while (spent < units) {  // bound: units
      if (stop()) break;
      const bool short_unit = reeval_cursor_ <= count_ || !work_.active;
      run_unit(rng);
      ++spent;
      for (int g = 1; short_unit && g < kShortGroup && spent < units &&
                      (reeval_cursor_ <= count_ || !work_.active);
           ++g) {  // bound: kShortGroup
        run_unit(rng);
        ++spent;
      }
      while (spent < units && counts_only()) {  // bound: units
        // All but the last of this rollout's remaining steps at once (what finish_step counts
        // for each); the last goes through rollout_step: it ends the rollout, maybe the batch.
        std::int64_t bulk = sz_.steps - 1 - work_.step;
        if (bulk > units - spent) bulk = units - spent;
        if (bulk > 0) {
          count_steps(static_cast<int>(bulk));
          spent += bulk;
          continue;
        }
        rollout_step(rng);
        ++spent;
      }
    }
    return spent;
  }
  // Whether the next unit only counts: a step of a rollout of the batch in lanes that the batch
  // computed while stepping its first rollout, but not the step that completes the arm (that one
  // scores it). O(1).
  bool counts_only() const {
    return reeval_cursor_ > count_ && work_.active && batch_.holds(work_.rollout) &&
           batch_.steps_done() >= sz_.steps &&
           !(work_.rollout == p_.k - 1 && work_.step == sz_.steps - 1);
  }

  // The nullspace target of the best arm, if any.
  bool best(Vec* target, double* value) const {
    if (!has_best_) return false;
    *target = best_target_;
    if (value) *value = best_value_;
    return true;
  }
  int alive_arms() const {
    int n = 0;
    for (int i = 0; i < count_; ++i) n += arms_[slot_at(i)].alive ? 1 : 0;  // bound: kMaxArms
    return n;
  }
  const SearchStats& stats() const { return stats_; }
  // The Voronoi cells' squared joint-space distance (tests compare it with Chain::difference).
  double voronoi_dist2(const Vec& a, const Vec& b) const { return cells_.dist2(a.data(), b.data()); }
  // Whether an arm with exactly this target is alive in the window (tests). O(kMaxArms).
  bool target_alive(const Vec& target) const {
    for (int i = 0; i < Profile::kMaxArms; ++i)  // bound: kMaxArms
      if (arms_[i].alive && arms_[i].target == target) return true;
    return false;
  }
  const Sizes& sizes() const { return sz_; }
  // The nullspace pull of eq. 9 (nullspace_pull) with this search's parameters. O(N).
  Vec pull(const Vec& target, const Vec& q) const { return nullspace_pull<N>(*chain_, p_, target, q); }
  // Passes of the nullspace projection in the fast path and the rollouts (law_nullspace_passes).
  int nullspace_passes() const { return law_nullspace_passes(p_); }

  // One transition of the rollout model (eq. 11) toward target q*: from (q, v) with the
  // state's kinematics cur and the command u, the law (eqs. 9-10, or the executor with
  // rollout_executor), the plant model over dt, and next = the kinematics at the new q. What
  // every rollout of the search does per step, for tools that score a target with the
  // controller's own model (tools/tune). Cost: one law (see law()) and one evaluate().
  void model_step(const Vec& target, const ChainEval<N>& cur, const Vec6& u, Vec* q, Vec* v,
                  ChainEval<N>* next) const {
    const Vec z = pull(target, *q);  // eq. 9
    const Vec qdot = law(cur, u, z, *q, *v);
    plant_step_closed<N>(plant_, plant_sub_, qdot, q, v);
    evaluate(*q, next);
  }

  // FK, J and the law's factorization at q, as the rollouts compute them (evaluate()).
  void evaluate_state(const Vec& q, ChainEval<N>* ev) const { evaluate(q, ev); }

  // Estimated value of target q* at the current state with a fresh set of `rollouts` rollouts
  // (used by tests and by the anytime benchmark as the reference evaluation). Does not touch the
  // window. Cost: rollouts * L rollout steps.
  double evaluate_target(const Vec& target, int rollouts, Rng* rng) const {
    double sum = 0.0;
    for (int r = 0; r < rollouts; ++r) {  // bound: rollouts
      RolloutBuf buf;
      const int goal = op_->sample_goal(rng);
      run_rollout(target, q_now_, v_now_, goal, rng, &buf, sz_.horizon_steps + 1);
      sum += discounted<double>(buf.reward);
    }
    return sum / rollouts;
  }

 private:
  struct Rollout {
    // value[s]: the discounted return from shift s (eq. 12's sum from the state s steps in),
    // for every shift the alignment may pick (s < align_states, s + H < steps; the rest unused),
    // computed once when the rollout completes (store_values): the rewards themselves are kept
    // only while the arm is rolled out (Work::reward), and a re-scoring reads one value instead
    // of H + 1 rewards, at every cycle of the arm's life.
    double value[Profile::kMaxAlignStates];
    float q[Profile::kMaxAlignStates][N];
    double p_gen;  // p(goal | xi_t) when generated (eq. 21's denominator)
    int goal;      // -1: no goal (line model)
  };
  struct Arm {
    Vec target;
    double t_gen;
    double value;
    double sem2;  // squared standard error of value (best_confidence)
    std::uint32_t eval_cycle;
    bool alive;
    int n_rollouts;
    Rollout r[Profile::kMaxRollouts];
  };
  struct RolloutBuf {
    double reward[Profile::kMaxSteps];
  };
  // A Gaussian VOO draw in progress, resumable across units; replay: the draw a guess recorded
  // (voo_replay_unit).
  struct Draw {
    bool active = false;
    bool replay = false;
    int tries = 0;
    Vec closest = Vec::Zero();
    double closest_d = 0.0;
  };
  // next_target's guess of the next VOO draw, a Gaussian one: true for a draw that starts with
  // the rng at `at` in cycle `cycle` while the window and the best arm are as it assumed
  // (window_version_). Its outcome: `units` units (tries), the target, whether no try fell in
  // the cell.
  struct Guess {
    bool valid = false;
    std::uint32_t cycle = 0;
    std::uint64_t version = 0;
    Rng at;
    int units = 0;
    bool miss = false;
    Vec target = Vec::Zero();
  };
  // The arm being rolled out, resumable across calls.
  struct Work {
    bool active = false;
    int slot = -1;
    int rollout = 0;
    int step = 0;
    Vec q0, v0;   // start state of every rollout of this arm
    std::uint32_t cycle = 0;  // the cycle it started in (q0 and v0 are that cycle's)
    Vec q, v;     // current rollout state
    int goal = -1;
    int cur = 0;  // which of ev[] holds the current state's evaluation
    ChainEval<N> ev[2];
    ChainEval<N> ev0;  // evaluation at the start state, shared by the arm's k rollouts
    bool ev0_set = false;  // ev0 is the evaluation at the start state of cycle `cycle`
    // The arm's rollouts' rewards until each completes (then Rollout::value), with room for a
    // vector of returns read from the last shift on (store_values).
    double reward[Profile::kMaxRollouts][Profile::kMaxSteps + Profile::kMaxAlignStates] = {};
  };

  int slot_at(int i) const {  // i-th oldest
    int s = head_ - count_ + i;
    if (s < 0) s += Profile::kMaxArms;
    return s;
  }
  // Drops the oldest slot. An expiring best arm is queued to be rolled out afresh ("when the
  // best arm's slot expires it is re-evaluated with fresh rollouts"); its target stays in use by
  // the fast path meanwhile.
  void evict_tail() {
    const int tail = slot_at(0);
    Arm& a = arms_[tail];
    if (a.alive) {
      ++stats_.arms_expired;
      if (tail == best_slot_) {
        pending_target_ = a.target;
        pending_reeval_ = true;
        best_slot_ = -1;
      }
    }
    if (tail == incumbent_slot_) incumbent_slot_ = -1;
    set_alive(tail, false);
    --count_;
  }

  void run_unit(Rng* rng) {
    // 1. Re-score the window at the new state, the previous best first.
    if (reeval_cursor_ <= count_) {
      reevaluate_next();
      return;
    }
    // 2. Roll out the arm in progress, or draw a new one (one VOO try per unit).
    if (!work_.active) {
      voo_unit(rng);
      return;
    }
    rollout_step(rng);
  }

  void reevaluate_next() {
    // Cursor 0 is the previous best arm; then every arm, oldest first (skipping the best).
    int slot = -1;
    if (reeval_cursor_ == 0) {
      slot = best_slot_;
    } else {
      slot = slot_at(reeval_cursor_ - 1);
      if (slot == best_slot_) slot = -1;
    }
    ++reeval_cursor_;
    // The arm this loop scores two units from now, fetched while this one is scored.
    if (reeval_cursor_ + 1 <= count_) prefetch_arm(slot_at(reeval_cursor_));
    if (slot < 0) return;
    Arm& a = arms_[slot];
    if (!a.alive || (work_.active && slot == work_.slot) || a.eval_cycle == cycle_) return;
    score_arm(slot);
    ++stats_.reevaluations;
  }

  // Asks the caches for the part of arm `slot` that score_arm reads (kWrite 0) or that a new
  // arm writes (kWrite 1): its header and its first k rollouts (their returns and stored
  // states), ~2.2 KB at k = 7, contiguous. A cycle's re-scoring reads every arm of the window
  // once (~2.2 MB on the desktop profile), 2.2 KB of every 4.9 KB slot: a stream the hardware
  // prefetchers lose at each 4 KiB page. After a sleep between calls the window is out of the
  // caches and score_arm waited on memory: with cold caches the re-scoring took 425 -> 203 ns
  // per arm with this alone (pks-bench-core --rescore, docs/benchmarks.md). Only where the
  // window is larger than a cache: none on the Cortex-M7 profile (its 24 arms sit in SRAM).
  // A hint: no result depends on it. O(k) prefetches.
  template <int kWrite = 0>
  void prefetch_arm(int slot) const {
    if constexpr (sizeof(Arm) * Profile::kMaxArms > (1u << 20)) {
      const char* p = reinterpret_cast<const char*>(&arms_[slot]);
      const char* end = reinterpret_cast<const char*>(arms_[slot].r + p_.k);
      for (; p < end; p += 64) __builtin_prefetch(p, kWrite);  // bound: sizeof(Arm) / 64 lines
    } else {
      (void)slot;
    }
  }
  // Eq. 12's discounted sum of H + 1 rewards from reward[0] on, for T a double, or a V of the
  // returns from kLanes consecutive shifts (lane l from reward[l] on): the same operations per
  // lane, in the same order, so each lane's return is the double's bit for bit. The one
  // definition of the return (store_values, evaluate_target). Cost: H + 1 multiply-adds.
  template <class T>
  T discounted(const double* reward) const {
    T acc = lanes::splat<T>(0.0);
    for (int i = 0; i <= sz_.horizon_steps; ++i)  // bound: H + 1 <= kMaxSteps
      acc += discount_[i] * lanes::load<T>(reward + i);
    return acc;
  }
  // A completed rollout's returns from every shift the alignment may pick (its rewards from
  // Work::reward, which has room for a vector's reads past the last shift). kLanes shifts at a
  // time where lanes pay and the shifts fill whole vectors (the desktop profile's 8), else one
  // at a time. Cost: align_states (H + 1) multiply-adds, side by side where lanes pay.
  void store_values(Rollout& ro, const double* reward) const {
    int n = sz_.steps - sz_.horizon_steps;  // shifts s with s + H < steps
    if (n > sz_.align_states) n = sz_.align_states;
    int s = 0;
    if constexpr (lanes::kPays && Profile::kMaxAlignStates % lanes::kLanes == 0)
      for (; s < n; s += lanes::kLanes)  // bound: kMaxAlignStates / kLanes
        lanes::store(ro.value + s, discounted<lanes::V>(reward + s));
    for (; s < n; ++s) ro.value[s] = discounted<double>(reward + s);  // bound: kMaxAlignStates
  }

  // Aligns every rollout of the arm to the current state (eq. 13, the discard rule), weights
  // it by importance sampling (eq. 21) and averages. An arm with no surviving rollout is dropped.
  // Cost: k * (3 distance checks + H + 1 terms).
  void score_arm(int slot) {
    Arm& a = arms_[slot];
    const double age = now_ - a.t_gen;
    const int a0 = static_cast<int>(std::lround(age / p_.dt));
    // The candidate shifts, the same for every rollout. Both ends checked: the state must be
    // stored, and the H+1 rewards from it must exist (the original read one element past the
    // end here).
    int cand[3];
    int nc = 0;
    const int shift[3] = {a0, a0 - 1, a0 + 1};
    for (int c = 0; c < 3; ++c) {  // bound: 3 candidate shifts
      const int i = shift[c];
      if (i >= 0 && i < sz_.align_states && i + sz_.horizon_steps < sz_.steps) cand[nc++] = i;
    }
    double qn[N];
    for (int j = 0; j < N; ++j) qn[j] = q_now_(j);  // bound: N joints
    const JointType* types = chain_->types();
    const double thr2 = p_.align_threshold * p_.align_threshold;
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (int r = 0; r < a.n_rollouts; ++r) {  // bound: kMaxRollouts
      const Rollout& ro = a.r[r];
      // The closest candidate, the first of equals: selects, not branches, since which one is
      // closest is data (with the bounds checked once per arm: the warm re-scoring 178 -> 140 ns
      // per arm, docs/benchmarks.md, "The window's re-scoring").
      int best_i = -1;
      double best_d = HUGE_VAL;
      for (int c = 0; c < nc; ++c) {  // bound: 3 candidate shifts
        const float* qs = ro.q[cand[c]];
        double d2 = 0.0;
        for (int j = 0; j < N; ++j) {  // bound: N joints
          const double d = joint_difference(static_cast<double>(qs[j]), qn[j], types[j]);
          d2 += d * d;
        }
        const bool closer = d2 < best_d;
        best_i = closer ? cand[c] : best_i;
        best_d = closer ? d2 : best_d;
      }
      if (best_i < 0 || !(best_d <= thr2)) continue;
      const double val = ro.value[best_i];
      double wgt = 1.0;
      if (ro.goal >= 0 && op_->uses_goals() && ro.goal < op_->goal_count())
        wgt = op_->goal_probability(ro.goal) / ro.p_gen;
      sum += val * wgt;
      sum2 += (val * wgt) * (val * wgt);
      ++n;
    }
    a.eval_cycle = cycle_;
    if (n == 0) {
      set_alive(slot, false);
      ++stats_.arms_dropped;
      if (slot == best_slot_) best_slot_ = -1;  // its target stays in use until another is scored
      if (slot == incumbent_slot_) incumbent_slot_ = -1;
      return;
    }
    a.value = sum / n;
    // The spread of the weighted returns: var / n; with one surviving return, infinite (such an
    // arm never displaces the incumbent under best_confidence).
    const double var = n > 1 ? (sum2 - sum * a.value) / (n - 1) : HUGE_VAL;
    a.sem2 = var > 0.0 ? var / n : 0.0;
    consider_best(slot);
  }

  // The best arm is the argmax over the arms scored in the current cycle; until one is, the
  // previous cycle's best target stays in use. With best_hysteresis > 0, the previous cycle's
  // best arm (the incumbent) counts as worth |value| * best_hysteresis more than its value, so
  // that noise between estimates of similar arms does not flip the target every cycle.
  double biased_value(int slot) const {
    const double v = arms_[slot].value;
    return slot == incumbent_slot_ ? v + p_.best_hysteresis * std::fabs(v) : v;
  }
  // Whether arm `slot` displaces the current best arm `best`: with best_confidence z > 0, when
  // one of them is the incumbent, the other must be better by z standard errors of the
  // difference as well (the incumbent is kept unless the challenger is better with confidence).
  bool displaces(int slot, int best) const {
    if (!(biased_value(slot) > biased_value(best))) return false;
    if (!(p_.best_confidence > 0.0) || (slot != incumbent_slot_ && best != incumbent_slot_))
      return true;
    const double margin = p_.best_confidence * std::sqrt(arms_[slot].sem2 + arms_[best].sem2);
    if (best == incumbent_slot_) return biased_value(slot) - biased_value(best) > margin;
    return true;  // the incumbent back over a challenger: no margin asked of it
  }
  void consider_best(int slot) {
    const Arm& a = arms_[slot];
    const bool current = best_slot_ >= 0 && arms_[best_slot_].alive &&
                         arms_[best_slot_].eval_cycle == cycle_ && best_slot_ != slot;
    if (current && !displaces(slot, best_slot_)) return;
    // While the incumbent is not yet re-scored this cycle, no other arm displaces its target.
    if (!current && slot != incumbent_slot_ && incumbent_slot_ >= 0 &&
        arms_[incumbent_slot_].alive && arms_[incumbent_slot_].eval_cycle != cycle_ &&
        (p_.best_hysteresis > 0.0 || p_.best_confidence > 0.0))
      return;
    best_slot_ = slot;
    best_target_ = a.target;
    best_value_ = a.value;
    has_best_ = true;
    ++window_version_;
  }

  // Alive flag of a slot, mirrored in the Voronoi cells.
  void set_alive(int slot, bool v) {
    arms_[slot].alive = v;
    cells_.set_alive(slot, v);
    ++window_version_;
  }

  // Whether x lies in the Voronoi cell of the best arm: closer to it than to any other alive
  // arm (VoronoiCells). Cost: O(alive arms * N), exits at the first closer arm.
  bool in_best_cell(const Vec& x) const {
    int first = head_ - count_;
    if (first < 0) first += Profile::kMaxArms;
    return cells_.in_cell(x, best_target_, best_slot_, first, count_,
                          Profile::kRolloutLanes && p_.rollout_lanes);
  }

  Vec uniform_target(Rng* rng) const {
    Vec x;
    for (int j = 0; j < N; ++j)  // bound: N joints
      x(j) = chain_->bounded(j) ? rng->uniform(chain_->lower()[j], chain_->upper()[j])
                                : rng->uniform(-kPi, kPi);
    return x;
  }

  Vec clamp_target(Vec x) const {
    for (int j = 0; j < N; ++j) {  // bound: N joints
      if (chain_->bounded(j))
        x(j) = plant_detail::clampd(x(j), chain_->lower()[j], chain_->upper()[j]);
      else
        x(j) = wrap_angle(x(j));
    }
    return x;
  }

  // VOO (section 4.1.2): with probability w (or with no best arm) a uniform target; otherwise
  // Gaussian samples around the best arm until one falls in its Voronoi cell, at most voo_tries
  // tries, then the try closest to the best arm. Each Gaussian try is one unit of search (its
  // Voronoi test costs O(alive arms * N)), so a deadline is never overshot by a whole draw.
  // (Not inlined: its target vector would sit in run_search's frame, on the stack's deepest
  // path through rollout_step: 72 bytes more in make embedded.)
  [[gnu::noinline]] void voo_unit(Rng* rng) {
    if (pending_reeval_) {
      pending_reeval_ = false;
      start_arm(pending_target_);
      return;
    }
    // A new draw replays the guess if it came true (only where lanes compute ahead: elsewhere
    // no guess is made, and the constant condition leaves no replay code in the firmware).
    if (Batch::kAhead && !draw_.active) {
      draw_.replay = guess_.valid && guess_.cycle == cycle_ && guess_.version == window_version_ &&
                     guess_.at.same_state(*rng);
      guess_.valid = false;
    }
    Vec x;
    if (Batch::kAhead && draw_.replay ? voo_replay_unit(rng, &x)
                                      : voo_draw_unit(&draw_, rng, &x, &stats_))
      start_arm(x);
  }
  // One unit of the Gaussian draw a guess recorded, without its Voronoi tests: the rng words its
  // live unit takes (the first unit's w test, then one word per normal, N per try), its
  // counters, and at its last unit the recorded target. tests/core/test_lanes.cpp checks the
  // search against one rollout at a time, which never replays. O(N).
  bool voo_replay_unit(Rng* rng, Vec* x) {
    Draw& D = draw_;
    if (!D.active) {
      rng->next_u64();  // the w test's uniform
      ++stats_.voo_gaussian;
      ++stats_.voo_guessed;
      D.active = true;
      D.tries = 0;
    }
    for (int j = 0; j < N; ++j) rng->next_u64();  // bound: N joints (the try's normals)
    if (++D.tries < guess_.units) return false;
    D.active = false;
    D.replay = false;
    if (guess_.miss) ++stats_.voo_cell_misses;
    *x = guess_.target;
    return true;
  }
  // One unit of a VOO draw on the draw state D: true once it has chosen the target *x. The one
  // definition of the draw, for voo_unit and for next_target's prediction (on copies).
  bool voo_draw_unit(Draw* D, Rng* rng, Vec* x, SearchStats* st) const {
    const bool best_alive = has_best_ && best_slot_ >= 0 && arms_[best_slot_].alive;
    if (!D->active || !best_alive) {
      D->active = false;
      // An empty window starts from the current configuration: the arm that keeps the joints
      // where they are, so the search always has the "no reconfiguration" option scored.
      if (!best_alive && count_ == 0) {
        *x = q_now_;
        return true;
      }
      if (!best_alive || rng->uniform() < p_.w) {
        ++st->voo_uniform;
        *x = uniform_target(rng);
        return true;
      }
      ++st->voo_gaussian;
      D->active = true;
      D->tries = 0;
      D->closest = best_target_;
      D->closest_d = HUGE_VAL;
    }
    normal_draws<N, Profile::kRolloutLanes>(rng, x->data());  // the try's N normals, in order
    for (int j = 0; j < N; ++j) (*x)(j) = best_target_(j) + sigma_[j] * (*x)(j);  // bound: N
    *x = clamp_target(*x);
    if (in_best_cell(*x)) {
      D->active = false;
      return true;
    }
    const double d = cells_.dist2(x->data(), best_target_.data());
    if (d < D->closest_d) {
      D->closest_d = d;
      D->closest = *x;
    }
    if (++D->tries >= p_.voo_tries) {
      D->active = false;
      ++st->voo_cell_misses;
      *x = D->closest;
      return true;
    }
    return false;
  }
  // The target VOO will draw for the next arm, from the rng at *rng (advanced past the draw), if
  // the arm in progress completes in this cycle without changing the best arm: the same draw
  // with that arm alive. A guess only: the rollouts ahead are used only if the next arm has this
  // target and rng, and a Gaussian draw's outcome (guess_) only if the window and the best arm
  // are then as assumed (window_version_ one set_alive on). Cost: one VOO draw.
  void next_target(Rng* rng, Vec* x) {
    guess_.valid = false;
    if (pending_reeval_) {
      *x = pending_target_;
      return;
    }
    const Rng at = *rng;
    Draw D;
    SearchStats st;
    int units = 0;
    cells_.set_alive(work_.slot, true);
    for (int t = 0; t <= p_.voo_tries; ++t) {  // bound: voo_tries + 1 units
      ++units;
      if (voo_draw_unit(&D, rng, x, &st)) break;
    }
    cells_.set_alive(work_.slot, false);
    guess_.valid = st.voo_gaussian == 1;
    guess_.cycle = cycle_;
    guess_.version = window_version_ + 1;
    guess_.at = at;
    guess_.units = units;
    guess_.miss = st.voo_cell_misses == 1;
    guess_.target = *x;
  }

  // Claims the next ring slot (evicting the oldest arm when the ring is full) and starts the
  // rollouts of a new arm from the current state.
  void start_arm(const Vec& target) {
    if (count_ == Profile::kMaxArms) evict_tail();
    const int slot = head_;
    head_ = (head_ + 1) % Profile::kMaxArms;
    ++count_;
    // The next arm's slot (in a full window also the next arm to expire), fetched for writing
    // while this arm's rollouts run: its header and rollouts were a miss each, in a window much
    // larger than the caches (the AVX-512 search +2.7%, the median of 16 alternated pairs).
    prefetch_arm<1>(head_);
    Arm& a = arms_[slot];
    set_alive(slot, false);  // not visible to the window until its rollouts are done
    a.target = target;
    cells_.set_target(slot, target);
    a.t_gen = now_;
    a.n_rollouts = 0;
    a.eval_cycle = 0;
    work_.active = true;
    work_.slot = slot;
    work_.rollout = 0;
    work_.step = 0;
    work_.q0 = q_now_;
    work_.v0 = v_now_;
    // Every arm of a cycle starts from its state: evaluated once per cycle.
    if (!work_.ev0_set || work_.cycle != cycle_) {
      evaluate(q_now_, &work_.ev0);
      work_.ev0_set = true;
    }
    work_.cycle = cycle_;
  }

  // One step of eq. 11 for the arm in progress, storing what alignment and eq. 12 need. With
  // rollout lanes, the first step of a rollout starts it and the next kLanes - 1 rollouts side
  // by side; each unit of that rollout is then one lockstep step of all of them, and the units
  // of the others only count.
  void rollout_step(Rng* rng) {
    if (work_.step == 0 && !batch_.holds(work_.rollout) && Batch::usable(p_, *chain_, *op_) &&
        !(work_.rollout == 0 && take_ahead(rng)))
      start_lanes(rng);
    if (batch_.holds(work_.rollout)) {
      // The batch's first rollout steps all lanes, one lockstep step per unit (so a unit stays
      // one step's cost); the batch's other rollouts are then complete and only counted. After
      // the last lockstep step, every lane's rollout goes into the arm.
      if (batch_.steps_done() < sz_.steps && batch_.step(sz_.steps))
        for (int r = batch_.first(); r < batch_.last(); ++r) lanes_out(r, sz_.steps);  // bound: kLanes
      finish_step();
      if (!batch_.holds(work_.rollout)) batch_.end();
      return;
    }
    Arm& a = arms_[work_.slot];
    Rollout& ro = a.r[work_.rollout];
    if (work_.step == 0) {
      work_.q = work_.q0;
      work_.v = work_.v0;
      work_.ev[0] = work_.ev0;
      work_.cur = 0;
      work_.goal = op_->sample_goal(rng);
      ro.goal = work_.goal;
      ro.p_gen = work_.goal >= 0 ? op_->goal_probability(work_.goal) : 1.0;
      for (int j = 0; j < N; ++j) ro.q[0][j] = static_cast<float>(work_.q(j));  // bound: N
    }
    const ChainEval<N>& cur = work_.ev[work_.cur];
    ChainEval<N>& next = work_.ev[1 - work_.cur];
    step_once(a.target, cur, work_.goal, rng, &work_.q, &work_.v, &next,
              &work_.reward[work_.rollout][work_.step]);
    if (work_.step + 1 < sz_.align_states)
      for (int j = 0; j < N; ++j) ro.q[work_.step + 1][j] = static_cast<float>(work_.q(j));  // bound: N
    work_.cur = 1 - work_.cur;
    finish_step();
  }

  // Counts n rollout steps of the arm in progress that do not complete its rollout (the one
  // place the step counters advance; a new rollout resets work_.step). O(1).
  void count_steps(int n) {
    stats_.rollout_steps += static_cast<std::uint64_t>(n);
    work_.step += n;
  }
  // Counts one rollout step of the arm in progress; completes the rollout and the arm.
  void finish_step() {
    Arm& a = arms_[work_.slot];
    count_steps(1);
    if (work_.step < sz_.steps) return;
    // Rollout done.
    store_values(a.r[work_.rollout], work_.reward[work_.rollout]);
    ++stats_.rollouts;
    ++a.n_rollouts;
    ++work_.rollout;
    work_.step = 0;
    if (work_.rollout < p_.k) return;
    // Arm done: into the window, scored at the current state.
    work_.active = false;
    set_alive(work_.slot, true);
    ++stats_.arms_completed;
    score_arm(work_.slot);
  }

  // Rollout r's lane outputs for its first `steps` steps into the arm in progress: the
  // rewards and the stored states.
  void lanes_out(int r, int steps) {
    Rollout& ro = arms_[work_.slot].r[r];
    batch_.out(r, steps, sz_.align_states, work_.reward[r], ro.q);
  }
  // Starts rollouts work_.rollout .. +kLanes-1 (at most k) of the arm in progress side by
  // side (pks/rollout_lanes.hpp, RolloutBatch). The rng is drawn in the scalar search's order:
  // each rollout's goal, then its steps' normals. The arm's last batch fills its free lanes
  // with the first rollouts of the arm VOO is expected to draw next (next_target), drawn from a
  // copy of the rng as the scalar search would draw them after this arm. Cost: (1 + 6 L) draws
  // per lane, one factorization in lanes, and with free lanes one VOO draw.
  void start_lanes(Rng* rng) {
    constexpr int W = lanes::kLanes;
    Arm& a = arms_[work_.slot];
    const int r0 = work_.rollout;
    const int r1 = r0 + W < p_.k ? r0 + W : p_.k;
    typename Batch::Setup S;
    S.chain = chain_;
    S.plant = plant_;
    S.dt = p_.dt;
    S.alpha = p_.alpha;
    S.damping_max = p_.damping_max;
    S.damping_m0 = p_.damping_manip_threshold;
    S.reward = p_.reward;
    S.q0 = work_.q0.data();
    S.v0 = work_.v0.data();
    S.ev0 = &work_.ev0;
    S.noise_frac = op_->noise_frac();
    S.speed = op_->command_speed();
    S.steps = sz_.steps;
    for (int l = 0; l < r1 - r0; ++l) {  // bound: kLanes
      Rollout& ro = a.r[r0 + l];
      fill_lane(l, a.target, rng, &S, &ro.goal, &ro.p_gen);
    }
    // The lanes ahead: only while the arm's start state is this cycle's (the next arm's).
    int ahead = r1 == p_.k && work_.cycle == cycle_ ? W - (r1 - r0) : 0;
    if (ahead > p_.k) ahead = p_.k;
    Vec next;
    Rng r = *rng;
    int goal[W];
    double p_gen[W];
    if (ahead > 0) next_target(&r, &next);
    const Rng at = r;
    for (int i = 0; i < ahead; ++i)  // bound: kLanes
      fill_lane(r1 - r0 + i, next, &r, &S, &goal[i], &p_gen[i]);
    for (int l = r1 - r0 + ahead; l < W; ++l) {  // bound: kLanes
      // An idle lane repeats lane 0 (its results are not used).
      S.goal[l] = S.goal[0];
      S.target[l] = S.target[0];
      batch_.idle_lane(l);
    }
    batch_.begin(S, r0, r1);
    if (ahead > 0) batch_.plan_ahead(r1 - r0, ahead, cycle_, next.data(), at, r, goal, p_gen);
    ++stats_.lane_batches;
  }
  // Lane l of a batch starting: a rollout toward `target` drawn from *rng in the scalar
  // search's order (its goal, then its steps' normals), its goal and p(goal) into *goal, *p_gen.
  void fill_lane(int l, const Vec& target, Rng* rng, LaneSetup<N>* S, int* goal,
                 double* p_gen) {
    batch_.begin_lane(l, *rng);
    *goal = op_->sample_goal(rng);
    *p_gen = op_->goal_probability(*goal);
    S->goal[l] = &op_->goal(*goal);
    S->target[l] = target.data();
    batch_.draw_normals(l, rng);
  }
  // Whether the first rollouts of the arm in progress were computed ahead (start_lanes): then
  // the batch holds them, all steps done, and the rng is past their draws, as after start_lanes.
  bool take_ahead(Rng* rng) {
    // (The cycle's check covers the arm's start state: rollouts ahead are made only for an
    // arm started in their cycle, and this arm started after them.)
    const int n = batch_.ahead_for(cycle_, arms_[work_.slot].target.data(), *rng);
    if (n == 0) return false;
    int goal[lanes::kLanes];
    double p_gen[lanes::kLanes];
    batch_.take_ahead(goal, p_gen, rng);
    for (int r = 0; r < n; ++r) {  // bound: kLanes
      Rollout& ro = arms_[work_.slot].r[r];
      ro.goal = goal[r];
      ro.p_gen = p_gen[r];
      lanes_out(r, sz_.steps);
    }
    ++stats_.lane_ahead;
    return true;
  }

  // FK, J and the law's factorization at q: the manipulability rule's damping, or with
  // law_damping the constant lambda of the fast path (Controller::fast_path). Cost: one
  // fk_jacobian, one 6x6 factorization and at most one more LDL^T (PseudoInverse::refactor).
  void evaluate(const Vec& q, ChainEval<N>* ev) const {
    if (!(p_.law_damping > 0.0)) {
      chain_->evaluate(q, p_.damping_max, p_.damping_manip_threshold, ev);
      return;
    }
    chain_->evaluate(q, 0.0, p_.damping_manip_threshold, ev);  // m from the undamped factor
    ev->lambda2 = p_.law_damping * p_.law_damping;
    law_factor<N>(p_, ev);
  }

  // The law's joint velocity for one rollout step of dt from (q, v): eq. 10, or with
  // rollout_executor the fast path's executor (pks/executor.hpp: the same safety boxes over
  // the step, the acceleration box around v, Saturation in the Null Space). Cost: two solves;
  // with the executor at most 2 min(sns_max_iterations, N - 5) factorizations more.
  Vec law(const ChainEval<N>& cur, const Vec6& u_in, const Vec& z, const Vec& q, const Vec& v) const {
    Vec6 u = u_in;
    law_twist(p_, &u);  // W u for the weighted factor (law_factor)
    if (!p_.rollout_executor && nullspace_passes() == 1)
      return cur.P.solve_with_nullspace(u, z);  // eq. 10
    // The rollout law's vectors and boxes live in the state (law_), not on the stack: this is the
    // deepest call of the search (docs/embedded.md's stack bound).
    law_.task = cur.P.solve(u);
    law_.null = cur.P.project_nullspace(z, nullspace_passes());
    if (!p_.rollout_executor) return law_.task + law_.null;
    bool outside;
    for (int j = 0; j < N; ++j)  // bound: N joints
      safety_box<N>(*chain_, q, j, p_.dt, &law_.lo[j], &law_.hi[j], &outside);
    (void)execute_in_boxes<N>(cur.P, u, law_.task, law_.null, law_.lo, law_.hi, v,
                              p_.accel_limit * p_.dt, p_.sns_max_iterations, p_.sns_bend_steps, &exec_,
                              &law_.qdot);
    return law_.qdot;
  }

  // s_i -> s_{i+1} (eq. 11) and the reward of that transition (eqs. 14-17).
  void step_once(const Vec& target, const ChainEval<N>& cur, int goal, Rng* rng, Vec* q, Vec* v,
                 ChainEval<N>* next, double* reward) const {
    const Vec6 u = op_->sample_command(cur.pose, goal, rng);
    model_step(target, cur, u, q, v, next);
    *reward = transition_reward<N>(*chain_, p_.reward, cur.pose, u, p_.dt, *next, *q);
  }

  // A whole rollout into buf (for evaluate_target). Cost: steps rollout steps.
  void run_rollout(const Vec& target, const Vec& q0, const Vec& v0, int goal, Rng* rng,
                   RolloutBuf* buf, int steps) const {
    Vec q = q0, v = v0;
    ChainEval<N> ev[2];
    evaluate(q, &ev[0]);
    int c = 0;
    for (int i = 0; i < steps; ++i) {  // bound: steps <= kMaxSteps
      step_once(target, ev[c], goal, rng, &q, &v, &ev[1 - c], &buf->reward[i]);
      c = 1 - c;
    }
  }

  Params p_;
  const Chain<N>* chain_ = nullptr;
  const OpModel* op_ = nullptr;
  Sizes sz_ = {0, 0, 0};
  PlantLimits plant_ = {};
  PlantSubsteps plant_sub_ = {1, 0.0, 0.0};  // the substeps of one rollout step (p_.dt)
  double sigma_[N] = {};
  double discount_[Profile::kMaxSteps] = {};

  Arm arms_[Profile::kMaxArms];
  // The rollouts of the arm in progress that are computed in lanes (pks/rollout_lanes.hpp; on a
  // profile without lanes an empty type that is never active).
  using Batch = RolloutBatch<N, Profile::kMaxSteps, Profile::kRolloutLanes>;
  Batch batch_;
  VoronoiCells<N, Profile::kMaxArms, Profile::kRolloutLanes> cells_;  // the arms' targets, compact
  int head_ = 0, count_ = 0;
  Work work_;
  Draw draw_;
  Guess guess_;
  // Changes with every alive flag and best arm: what a VOO draw's Voronoi answers depend on.
  std::uint64_t window_version_ = 0;
  double now_ = 0.0;
  Vec q_now_ = Vec::Zero(), v_now_ = Vec::Zero();
  std::uint32_t cycle_ = 0;
  int reeval_cursor_ = 0;

  bool has_best_ = false;
  int best_slot_ = -1;
  int incumbent_slot_ = -1;  // last cycle's best arm (hysteresis)
  Vec best_target_ = Vec::Zero();
  double best_value_ = 0.0;
  bool pending_reeval_ = false;
  Vec pending_target_ = Vec::Zero();

  SearchStats stats_;
  mutable ExecutorScratch<N> exec_;  // the rollouts' executor (rollout_executor)
  struct LawScratch {
    Vec task, null, qdot;
    double lo[N], hi[N];
  };
  mutable LawScratch law_;  // law()'s working vectors
};

}  // namespace pks
