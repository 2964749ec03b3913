// SPDX-License-Identifier: MIT
// One controller interface for every algorithm, chosen at init: min-norm (eq. 1), damped least
// squares, gradient projection (eq. 2), PrediKCT (section 3) and PrediKCS (section 4).
//
// Per cycle, step() runs the fast path (the newest twist into joint velocities with the current
// nullspace target: one FK+J, one factorization, two solves) and then, for PrediKCS, spends the
// rest of the budget on search. search() alone spends idle time. Every output passes the same
// guards: finite, within the velocity limits, never driving a bounded joint past its limit
// within one period, zero when the twist is zero, and ramped to rest when it is stale.
#pragma once

#include <cstdint>
// Placement new only, in SearchState::activate: it begins the lifetime of the union member
// inside the controller's own storage (as the C ABI's pks_init does for the whole controller in
// the caller's memory). No heap: the placement form is inline and references no operator new
// symbol, which check_symbols_core/predikcs and the embedded firmware's symbol check verify.
#include <new>
#include <type_traits>

#include "pks/executor.hpp"
#include "pks/params.hpp"
#include "pks/predikcs.hpp"
#include "pks/predikct.hpp"

namespace pks {

enum class CoreStatus : int {
  kOk = 0,
  // (-1, a parameter out of range, is no longer the core's: capi/config/pks_config_table.h)
  kConfigExceedsProfile = -2,  // the parameters need more than the profile's capacity
  kRobotMismatch = -3,         // the robot's dof is not the profile's
};

// Output flags (bit mask).
enum : std::uint32_t {
  kFlagSaturated = 1u << 0,      // a velocity or position guard changed the law's output
  kFlagNearSingular = 1u << 1,   // damping was active (manipulability below threshold)
  kFlagStale = 1u << 2,          // the twist is older than the timeout: ramping to rest
  kFlagZeroTwist = 1u << 3,      // the operator commands nothing: output zero
  kFlagNoTarget = 1u << 4,       // PrediKCS has no arm yet: min-norm with no nullspace term
  kFlagOutsideLimits = 1u << 5,  // a bounded joint is outside its range: only motion back
  kFlagAccelLimited = 1u << 6,   // the optional output acceleration limit acted
  // Bit 7 is the C ABI's PKS_FLAG_DEADLINE_OVERRUN (the C layer's own); the core never sets it.
  kFlagNullspaceScaled = 1u << 8,  // the nullspace term was shortened to stay within limits
  kFlagTwistScaled = 1u << 9,      // the executor (or the servo-like rules) scaled the twist down
  kFlagTwistBent = 1u << 10,       // the executor's bend (sns_bend_steps) left the twist's direction
};

// A budget: at most `steps` search units, and, when a clock is given, until `deadline_ns`.
struct Budget {
  std::int64_t steps = 0;
  std::int64_t deadline_ns = 0;
  std::int64_t (*now_ns)(void* ctx) = nullptr;
  void* clock_ctx = nullptr;
};

template <int N>
struct StepInput {
  VecN<N> q;            // measured joint positions
  VecN<N> v;            // measured joint velocities (or the last output, when not measured)
  Vec6 twist;           // operator twist, root frame, m/s and rad/s
  double twist_time_s;  // when the twist was issued
  double now_s;         // now
  bool gripper_event;   // a gripper command happened since the last step (resets the belief)
};

// step() writes every field (no zero-initialisation here: it would cost the fast path stores).
template <int N>
struct StepOutput {
  VecN<N> qdot;
  VecN<N> target;                    // nullspace target q* in use (PrediKCS), else q
  std::uint32_t flags = 0;
  double manipulability = 0.0;
  double task_scale = 1.0;           // share of the twist executed (kFlagTwistScaled when < 1)
  std::int64_t search_units = 0;     // units spent by this call
};

template <class Profile>
class Controller {
 public:
  static constexpr int N = Profile::kDof;
  using Vec = VecN<N>;
  using OpModel = OperatorModel<Profile::kMaxGoals>;

  // What depends on the profile: whether the configured algorithm's sizes fit its capacities
  // (PrediKCS: k, the rewards and aligned states per rollout; PrediKCT: depth, |Q|, |U|).
  // Every other rule on Params (ranges, finiteness, fields tied together) is the C ABI's
  // configuration table (capi/config/pks_config_table.h), checked by pks_init before this: a
  // caller of the core itself passes a preset or values inside that table. O(1).
  static CoreStatus validate(const Params& p) {
    if (p.algorithm == Algorithm::kPrediKCS && !PrediKCS<Profile>::fits(p))
      return CoreStatus::kConfigExceedsProfile;
    if (p.algorithm == Algorithm::kPrediKCT && !PrediKCT<Profile>::fits(p))
      return CoreStatus::kConfigExceedsProfile;
    return CoreStatus::kOk;
  }

  // Initialises in place. Cost: O(kMaxArms) to clear the window.
  CoreStatus init(const Params& p, const RobotModel* robot) {
    const CoreStatus st = validate(p);
    if (st != CoreStatus::kOk) return st;
    if (!chain_.init(robot)) return CoreStatus::kRobotMismatch;
    p_ = p;
    search_.activate(p.algorithm);
    rng_.reseed(p.seed);
    op_.configure(p);
    op_.reset_commands();
    configure_algorithms();
    last_qdot_.setZero();
    last_null_.setZero();
    has_imposed_ = false;
    return CoreStatus::kOk;
  }

  // Imposes the nullspace target q* of the fast path, for every algorithm, until
  // clear_nullspace_target() or init(): the law becomes eq. 10 with the pull of eq. 9 toward q*
  // (nullspace_pull: alpha, pull_speed_max) instead of the algorithm's own nullspace term (the
  // search's best arm, PrediKCT's tree, the gradient; none for min-norm and damped), projected
  // with the cycle's factorization of the algorithm's task part (law_damping for PrediKCS, the
  // constant damping of the damped baseline). Everything after the law is unchanged (the
  // nullspace change limit, the executor or the nullspace scaling, the servo rules, the guards).
  // PrediKCS's search still runs on step()'s budget and PrediKCT builds no tree.
  // StepOutput::target reports q*. q must be finite and inside the limits (the C ABI checks);
  // reset() keeps it. O(N).
  void set_nullspace_target(const Vec& q) {
    imposed_ = q;
    has_imposed_ = true;
  }
  void clear_nullspace_target() { has_imposed_ = false; }
  // Whether a target is imposed (and which, when target is not null). O(N).
  bool nullspace_target(Vec* target) const {
    if (has_imposed_ && target != nullptr) *target = imposed_;
    return has_imposed_;
  }

  // Narrows a joint's limits (never widens them: the URDF's range is the hard bound). Call
  // before the first step. Returns false for an invalid request.
  bool narrow_limits(int j, double lower, double upper, double velocity) {
    if (j < 0 || j >= N || !(lower <= upper) || !(velocity > 0.0)) return false;
    const RobotModel* m = chain_.model();
    if (lower < m->lower[j] || upper > m->upper[j] || velocity > m->velocity[j]) return false;
    chain_.lower()[j] = lower;
    chain_.upper()[j] = upper;
    chain_.velocity()[j] = velocity;
    configure_algorithms();
    return true;
  }

  OpModel& operator_model() { return op_; }
  const OpModel& operator_model() const { return op_; }
  const Chain<N>& chain() const { return chain_; }
  const Params& params() const { return p_; }
  // The search state, which exists only for its algorithm (SearchState): predikcs() only when
  // params().algorithm is PrediKCS, predikct() only when it is PrediKCT.
  const PrediKCS<Profile>& predikcs() const { return search_.kcs; }
  PrediKCS<Profile>& predikcs() { return search_.kcs; }
  const PrediKCT<Profile>& predikct() const { return search_.kct; }
  // PrediKCS's counters, zero for every other algorithm. O(1).
  SearchStats search_stats() const {
    return p_.algorithm == Algorithm::kPrediKCS ? search_.kcs.stats() : SearchStats{};
  }
  Rng& rng() { return rng_; }

  // One control cycle. Inputs must be finite and validated by the caller (the C ABI does).
  // Cost: the fast path (one evaluate + two solves; PrediKCT: one tree) plus at most
  // budget.steps search units, each bounded (docs/algorithms.md gives the worst case).
  void step(const StepInput<N>& in, const Budget& budget, StepOutput<N>* out) {
    out->flags = 0;
    out->search_units = 0;
    out->task_scale = 1.0;
    if (in.gripper_event) op_.reset_belief();
    const bool stale = !(in.now_s - in.twist_time_s <= p_.stale_timeout_s);
    const bool zero = !(in.twist.squaredNorm() > 0.0);

    // The cycle's kinematics live in the state, not on the stack (a 6x7 Jacobian and its
    // factorization are most of a kilobyte: docs/embedded.md's stack bound).
    ChainEval<N>& ev = ev_;
    if (p_.algorithm == Algorithm::kPrediKCS && p_.law_damping > 0.0) {
      // The law refactors with its own damping (law_factor) from the undamped factor: the
      // rule's lambda only flags the cycle (the same output, one LDL^T fewer).
      chain_.evaluate(in.q, 0.0, p_.damping_manip_threshold, &ev);
      if (damping_applies(ev.m, p_.damping_max, p_.damping_manip_threshold))
        ev.lambda2 = damping_lambda2(ev.m, p_.damping_max, p_.damping_manip_threshold);
    } else {
      chain_.evaluate(in.q, p_.damping_max, p_.damping_manip_threshold, &ev);
    }
    out->manipulability = ev.m;
    if (!stale && !zero) op_.observe(ev.pose, in.twist);

    // Each joint's safety box, once per cycle: the nullspace scaling and the guard share it.
    Boxes box;
    for (int j = 0; j < N; ++j)  // bound: N joints
      safety_box(in.q, j, &box.lo[j], &box.hi[j], &box.outside[j]);

    Vec qdot;
    out->target = in.q;
    if (stale || zero) last_null_.setZero();
    if (stale) {
      out->flags |= kFlagStale;
      // Ramp to rest within the acceleration limit, nullspace motion included.
      const double dv = p_.accel_limit * p_.period_s;
      for (int j = 0; j < N; ++j)  // bound: N joints
        qdot(j) = plant_detail::clampd(0.0, last_qdot_(j) - dv, last_qdot_(j) + dv);
    } else if (zero) {
      out->flags |= kFlagZeroTwist;  // no nullspace drift when the operator stops
      qdot.setZero();
    } else {
      // The servo-like rules scale the twist before the law (Servo scales its command).
      const double servo = servo_scale(in, ev);
      // The law's twist: servo-scaled, and W u for PrediKCS's weighted law (law_twist).
      Vec6 u = in.twist;
      if (servo < 1.0) u *= servo;
      if (p_.algorithm == Algorithm::kPrediKCS) law_twist(p_, &u);  // W u: the weighted law
      Vec task, null;
      fast_path(in, u, ev, out, &task, &null);
      if (p_.pull_accel_share > 0.0) limit_null_change(ev, &null);
      if (p_.sns) {
        last_null_ = execute(box, ev, u, task, null, out, &qdot) * null;
      } else {
        const double s = p_.nullspace_within_limits ? nullspace_scale(box, task, null, out) : 1.0;
        qdot = task + s * null;
        last_null_ = s * null;
      }
      if (servo < 1.0) {
        out->task_scale *= servo;
        out->flags |= kFlagTwistScaled;
      }
      if (servo_limit_halt(in.q, qdot)) {
        qdot.setZero();
        out->task_scale = 0.0;
        out->flags |= kFlagTwistScaled;
      }
    }
    if (ev.lambda2 > 0.0) out->flags |= kFlagNearSingular;
    guard(box, &qdot, out);
    last_qdot_ = qdot;
    out->qdot = qdot;

    if (p_.algorithm == Algorithm::kPrediKCS) {
      search_.kcs.settle(&rng_);  // a batch of rollout lanes ends with the cycle
      search_.kcs.begin_cycle(in.now_s, in.q, in.v, &op_);
      out->search_units = run_search(budget);
    }
  }

  // Idle-time search (PrediKCS only; other algorithms return 0). Cost: at most budget.steps
  // units.
  std::int64_t search(const Budget& budget) {
    if (p_.algorithm != Algorithm::kPrediKCS) return 0;
    return run_search(budget);
  }

  // Tells the controller what was really sent to the drives when it differs from its last
  // output (the C ABI commands zero on a rejected call): the stale ramp and the acceleration
  // boxes start from here. Cost O(N).
  void set_last_output(const Vec& qdot) { last_qdot_ = qdot; }

  // Forgets the search window, the tree's memory and the commands (not goals, not parameters,
  // not an imposed nullspace target).
  void reset() {
    if (p_.algorithm == Algorithm::kPrediKCS) {
      search_.kcs.settle(&rng_);
      search_.kcs.reset();
    }
    if (p_.algorithm == Algorithm::kPrediKCT) search_.kct.reset();
    op_.reset_commands();
    op_.reset_belief();
    last_qdot_.setZero();
    last_null_.setZero();
  }

 private:
  void configure_algorithms() {
    if (p_.algorithm == Algorithm::kPrediKCS) search_.kcs.init(p_, &chain_);
    if (p_.algorithm == Algorithm::kPrediKCT) search_.kct.init(p_, &chain_);
  }

  std::int64_t run_search(const Budget& b) {
    if (b.now_ns == nullptr) return search_.kcs.search(b.steps, &rng_, [] { return false; });
    return search_.kcs.search(b.steps, &rng_,
                       [&b] { return b.now_ns(b.clock_ctx) >= b.deadline_ns; });
  }

  // The law, as its task part J^+ u and its nullspace part (I - J^+ J) z (zero for the
  // algorithms without one): two solves with the cycle's factorization. With an imposed target
  // (set_nullspace_target) z is the pull toward it, for every algorithm. u: the law's twist (the
  // caller's, servo-scaled and weighted: Controller::step).
  void fast_path(const StepInput<N>& in, const Vec6& u, ChainEval<N>& ev, StepOutput<N>* out,
                 Vec* task, Vec* null) {
    task_part(u, ev, task);
    // (null set in each case rather than zeroed first: on the target a zeroing is a memset call.)
    if (has_imposed_) {
      out->target = imposed_;
      *null = ev.P.project_nullspace(nullspace_pull<N>(chain_, p_, imposed_, in.q),  // eqs. 9-10
                                     law_nullspace_passes(p_));
      return;
    }
    switch (p_.algorithm) {
      case Algorithm::kMinNorm:
      case Algorithm::kDamped:
        null->setZero();
        return;
      case Algorithm::kGradientProjection:  // eq. 2
        *null = ev.P.project_nullspace(p_.gradient_gain * manipulability_gradient<N>(ev.J(), chain_.types()));
        return;
      case Algorithm::kPrediKCT:
        *null = search_.kct.decide(in.q, in.v, u, op_, &rng_) - *task;
        return;
      case Algorithm::kPrediKCS: {
        Vec target;
        if (!search_.kcs.best(&target, nullptr)) {
          out->flags |= kFlagNoTarget;
          null->setZero();
          return;
        }
        out->target = target;
        *null = ev.P.project_nullspace(search_.kcs.pull(target, in.q),  // eqs. 9-10
                                       search_.kcs.nullspace_passes());
        return;
      }
    }
    task->setZero();
    null->setZero();
  }

  // The task part J^+ u of the algorithm's law, with the cycle's factorization: eq. 1 (damped
  // only near singularities) for min-norm, gradient projection and PrediKCT; damped least
  // squares with the constant damping for the damped baseline, and with law_damping for PrediKCS
  // when set (as in the rollouts, PrediKCS::evaluate). ev.P holds ev.J: the refactor reuses
  // evaluate's J J^T. Cost: at most one LDL^T and one solve.
  void task_part(const Vec6& u, ChainEval<N>& ev, Vec* task) const {
    if (p_.algorithm == Algorithm::kDamped) ev.P.refactor(p_.damping * p_.damping);
    if (p_.algorithm == Algorithm::kPrediKCS && p_.law_damping > 0.0) law_factor<N>(p_, &ev);
    *task = ev.P.solve(u);  // (the caller weighted the twist with law_twist)
  }

  // The safety boxes of one cycle (see safety_box).
  struct Boxes {
    double lo[N], hi[N];
    bool outside[N];
  };

  // The constraint-aware executor (pks/executor.hpp) on the law's twist and nullspace term: the
  // boxes are the safety box intersected with the acceleration box around the last output (the
  // safety box alone for a joint where that is empty; each widened to reach 0 when no scale
  // fits them).
  // The law's damping is the one its task part used (the cycle's, or the damped baseline's).
  // Returns the share of the nullspace term kept.
  double execute(const Boxes& box, const ChainEval<N>& ev, const Vec6& u, const Vec& task,
                 const Vec& null, StepOutput<N>* out, Vec* qdot) {
    const ExecutorResult r =
        execute_in_boxes<N>(ev.P, u, task, null, box.lo, box.hi, last_qdot_,
                            p_.accel_limit * p_.period_s, p_.sns_max_iterations, p_.sns_bend_steps,
                            &exec_, qdot);
    out->task_scale = r.scale;
    if (r.scale < 1.0) out->flags |= kFlagTwistScaled;
    if (r.bent) out->flags |= kFlagTwistBent;
    if (r.null_scale < 1.0) out->flags |= kFlagNullspaceScaled;
    return r.null_scale;
  }

  // pull_accel_share > 0: the nullspace term moves from last cycle's (projected into this
  // cycle's nullspace) by at most that share of the acceleration box per joint, the change's
  // direction kept (both ends are in the nullspace, so the result is too). O(N) and two solves.
  void limit_null_change(const ChainEval<N>& ev, Vec* null) const {
    const Vec prev = ev.P.project_nullspace(last_null_, law_nullspace_passes(p_));
    const Vec d = *null - prev;
    const double big = d.cwiseAbs().maxCoeff();
    const double lim = p_.pull_accel_share * p_.accel_limit * p_.period_s;
    if (big > lim) *null = prev + (lim / big) * d;
  }

  // MoveIt Servo's documented singularity rule (servo_cond_* > 0): with the condition number
  // kappa of J at q and kappa' one period ahead along the unscaled law's min-norm motion, the
  // twist is scaled by 1 - (kappa - slowdown) / (halt - slowdown) when slowdown < kappa < halt
  // and kappa' > kappa (moving toward the singularity), and to 0 at kappa >= halt when moving
  // toward it. Moving away is not scaled. Cost: off, nothing; on, two condition numbers and one
  // FK + J + factorization.
  double servo_scale(const StepInput<N>& in, const ChainEval<N>& ev) {
    if (!(p_.servo_cond_halt > 0.0)) return 1.0;
    PseudoInverse<N>& P = exec_.P;
    P.factor(ev.J(), 0.0);
    const double k0 = condition_number<N>(P);
    if (!(k0 > p_.servo_cond_slowdown)) return 1.0;
    // A 1 mrad step along the min-norm motion J^+ u (Servo probes a small step too).
    Vec dir = ev.P.ok() ? ev.P.solve(in.twist) : Vec(Vec::Zero());
    const double big = dir.cwiseAbs().maxCoeff();
    if (!(big > 0.0) || !std::isfinite(big)) return k0 >= p_.servo_cond_halt ? 0.0 : 1.0;
    const Vec ahead = in.q + (1e-3 / big) * dir;
    Pose pose;
    chain_.kinematics(ahead, &pose, &exec_.JW);
    P.factor(exec_.JW, 0.0);
    const double k1 = condition_number<N>(P);
    if (!(k1 > k0)) return 1.0;  // leaving the singularity
    if (k0 >= p_.servo_cond_halt) return 0.0;
    return 1.0 - (k0 - p_.servo_cond_slowdown) / (p_.servo_cond_halt - p_.servo_cond_slowdown);
  }

  // MoveIt Servo's documented joint-limit rule (servo_limit_margin > 0): halt when a bounded
  // joint within the margin of a limit would move toward it.
  bool servo_limit_halt(const Vec& q, const Vec& qdot) const {
    if (!(p_.servo_limit_margin > 0.0)) return false;
    for (int j = 0; j < N; ++j) {  // bound: N joints
      if (!chain_.bounded(j)) continue;
      if (q(j) > chain_.upper()[j] - p_.servo_limit_margin && qdot(j) > 0.0) return true;
      if (q(j) < chain_.lower()[j] + p_.servo_limit_margin && qdot(j) < 0.0) return true;
    }
    return false;
  }


  // Joint j's safety box over one control period (pks/executor.hpp).
  void safety_box(const Vec& q, int j, double* lo, double* hi, bool* outside) const {
    pks::safety_box<N>(chain_, q, j, p_.period_s, lo, hi, outside);
  }

  // The largest s in [0, 1] such that task + s * null stays inside every joint's safety box and
  // acceleration box (accel_limit * period around the last output), over the joints whose task
  // part is inside them. Shortening the nullspace term keeps its direction, so the end-effector
  // twist is untouched, where clamping joints one by one would bend it; and a switch of the
  // nullspace target ramps in within the acceleration limit instead of jolting the arm.
  double nullspace_scale(const Boxes& box, const Vec& task, const Vec& null,
                         StepOutput<N>* out) const {
    double s = 1.0;
    if (null.isZero(0.0)) return s;
    const double dv = p_.accel_limit * p_.period_s;
    for (int j = 0; j < N; ++j) {  // bound: N joints
      double lo = box.lo[j], hi = box.hi[j];
      const double alo = last_qdot_(j) - dv, ahi = last_qdot_(j) + dv;
      if (task(j) >= alo && task(j) <= ahi) {
        lo = lo > alo ? lo : alo;
        hi = hi < ahi ? hi : ahi;
      }
      if (task(j) < lo || task(j) > hi) continue;  // the task alone leaves the box: the guard's job
      if (null(j) > 0.0) {
        const double r = (hi - task(j)) / null(j);
        s = r < s ? r : s;
      } else if (null(j) < 0.0) {
        const double r = (lo - task(j)) / null(j);
        s = r < s ? r : s;
      }
    }
    if (s < 0.0) s = 0.0;
    if (s < 1.0) out->flags |= kFlagNullspaceScaled;
    return s;
  }

  // The output guarantees. Boxes are intersected so that the safety ones win: the optional
  // acceleration box first, then velocity and position boxes (which always contain 0).
  void guard(const Boxes& box, Vec* qdot, StepOutput<N>* out) const {
    Vec& v = *qdot;
    for (int j = 0; j < N; ++j)  // bound: N joints
      if (!std::isfinite(v(j))) {
        v.setZero();
        out->flags |= kFlagSaturated;
        break;
      }
    if (p_.limit_output_accel) {
      const double dv = p_.accel_limit * p_.period_s;
      for (int j = 0; j < N; ++j) {  // bound: N joints
        const double c = plant_detail::clampd(v(j), last_qdot_(j) - dv, last_qdot_(j) + dv);
        if (c != v(j)) out->flags |= kFlagAccelLimited;
        v(j) = c;
      }
    }
    if (p_.clamp == ClampMode::kScale) {
      double s = 1.0;
      for (int j = 0; j < N; ++j) {  // bound: N joints
        const double r = std::fabs(v(j)) / chain_.velocity()[j];
        if (r > s) s = r;
      }
      if (s > 1.0) {
        v /= s;
        out->flags |= kFlagSaturated;
      }
    }
    for (int j = 0; j < N; ++j) {  // bound: N joints
      if (box.outside[j]) out->flags |= kFlagOutsideLimits;
      const double c = plant_detail::clampd(v(j), box.lo[j], box.hi[j]);
      if (c != v(j)) out->flags |= kFlagSaturated;
      v(j) = c;
    }
  }

  Params p_;
  Chain<N> chain_;
  Rng rng_;
  OpModel op_;
  // Only the configured algorithm's search state: PrediKCS's window or PrediKCT's tree, never
  // both (a union; the other algorithms use neither). init() begins the member's lifetime
  // (default-initialised in place: its member initialisers run, nothing else is cleared); both
  // members are trivially destructible, so switching algorithms needs no destructor.
  union SearchState {
    SearchState() : none() {}
    void activate(Algorithm a) {
      if (a == Algorithm::kPrediKCS) new (&kcs) PrediKCS<Profile>;
      if (a == Algorithm::kPrediKCT) new (&kct) PrediKCT<Profile>;
    }
    struct None {} none;
    PrediKCS<Profile> kcs;
    PrediKCT<Profile> kct;
  };
  static_assert(std::is_trivially_destructible<PrediKCS<Profile>>::value &&
                    std::is_trivially_destructible<PrediKCT<Profile>>::value,
                "SearchState switches members without destructors");
  SearchState search_;
  Vec last_qdot_ = Vec::Zero();
  Vec last_null_ = Vec::Zero();  // last cycle's executed nullspace term (limit_null_change)
  Vec imposed_ = Vec::Zero();    // the caller's nullspace target (set_nullspace_target)
  bool has_imposed_ = false;
  ChainEval<N> ev_;  // step()'s scratch: the cycle's pose, Jacobian and factorization
  ExecutorScratch<N> exec_;  // the executor's and the servo rules' factorization
};

}  // namespace pks
