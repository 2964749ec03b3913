// SPDX-License-Identifier: MIT
#include "pks_study/operator.hpp"

#include <cmath>

namespace pks_study {

namespace {

double draw(const Dist& d, pks::Rng* rng) { return d.lo + (d.hi - d.lo) * rng->uniform(); }

// The operator stops pushing a mode when its error is below this fraction of the tolerance
// (aiming at the middle of "close enough"), and interrupts a mode to fix the other one when the
// other's error exceeds this multiple of its tolerance.
constexpr double kAimFraction = 0.5;
constexpr double kInterruptFactor = 3.0;  // and 1.5 times what it was when the mode began
// Stuck: over `patience` seconds, the error fell by less than this fraction of what the
// commanded speed toward the goal would have achieved, and that was at least kMinExpected*tol.
constexpr double kStuckFraction = 0.3;
constexpr double kMinExpected = 1.0;
// A stick the operator means to move is pushed at least this far past the dead zone.
constexpr double kPastDeadZone = 0.05;

}  // namespace

OperatorParams draw_operator(const Population& pop, std::uint64_t seed, int participant) {
  pks::Rng rng(mix_seed(seed, 0x09e7a7041ULL, static_cast<std::uint64_t>(participant)));
  OperatorParams p;
  p.crossover = draw(pop.crossover, &rng);
  p.noise = draw(pop.noise, &rng);
  p.noise_tau = draw(pop.noise_tau, &rng);
  p.delay = draw(pop.delay, &rng);
  p.dwell = draw(pop.dwell, &rng);
  p.dead_zone = draw(pop.dead_zone, &rng);
  p.overshoot = draw(pop.overshoot, &rng);
  p.tol_pos = draw(pop.tol_pos, &rng);
  p.tol_ang = draw(pop.tol_ang, &rng);
  p.patience = draw(pop.patience, &rng);
  p.detour = draw(pop.detour, &rng);
  p.rotate_first = rng.uniform() < pop.rotate_first;
  return p;
}

SimOperator::SimOperator(const OperatorParams& p, const Scenario& sc, const Task& task,
                         double period_s, std::uint64_t seed)
    : p_(p), sc_(&sc), task_(&task), period_(period_s), rng_(seed) {
  ar_ = std::exp(-period_ / p_.noise_tau);
  // The crossover model: the operator's gain adapts to the loop's delay (learnt in practice).
  gain_ = p_.crossover / (p_.delay + 1.0 / sc.control_hz + 0.5 * period_);
  for (int i = 0; i < 6; ++i) noise_(i) = p_.noise * rng_.normal();  // stationary start
}

const Phase& SimOperator::phase() const { return task_->portions[portion_].phases[phase_]; }

const std::string& SimOperator::portion_name() const { return task_->portions[portion_].name; }

std::string SimOperator::phase_name() const {
  if (done_) return "done";
  return portion_name() + "/" + phase().name;
}

void SimOperator::next_phase(double t) {
  phase_started_ = false;
  mode_active_ = false;
  releasing_ = false;
  detour_ = false;
  last_u_.setZero();
  if (++phase_ < static_cast<int>(task_->portions[portion_].phases.size())) return;
  phase_ = 0;
  if (++portion_ < static_cast<int>(task_->portions.size())) {
    portion_t0_ = t;
    return;
  }
  portion_ = static_cast<int>(task_->portions.size()) - 1;
  done_ = true;
}

void SimOperator::reset_progress(double t, double err) {
  ref_t_ = t;
  ref_err_ = err;
  expected_ = 0.0;
}

// Stick deflections for the error e (a position or rotation-vector error) in mode m: a
// proportional push, at least past the dead zone when the operator means to move, plus the
// operator's noise, then clamped and read through the gamepad's dead zones (x/y stick radial,
// z stick alone).
pks::Vec6 SimOperator::stick(Mode m, const pks::Vec3& e, double tol) {
  const bool lin = m == Mode::kLinear;
  const double cap = lin ? sc_->lin_cap : sc_->ang_cap;
  const double gain = gain_;
  const int off = lin ? 0 : 3;
  pks::Vec3 s = gain * e / cap;
  const double push = p_.dead_zone + kPastDeadZone;
  const double exy = std::hypot(e(0), e(1));
  const double sxy = std::hypot(s(0), s(1));
  if (exy > 0.25 * tol && sxy < push && sxy > 0.0) {
    s(0) *= push / sxy;
    s(1) *= push / sxy;
  }
  if (std::fabs(e(2)) > 0.25 * tol && std::fabs(s(2)) < push) s(2) = std::copysign(push, s(2));
  for (int i = 0; i < 3; ++i) s(i) = std::fmax(-1.0, std::fmin(1.0, s(i) + noise_(off + i)));
  if (std::hypot(s(0), s(1)) < p_.dead_zone) s(0) = s(1) = 0.0;
  if (std::fabs(s(2)) < p_.dead_zone) s(2) = 0.0;
  pks::Vec6 u = pks::Vec6::Zero();
  for (int i = 0; i < 3; ++i) u(off + i) = cap * s(i);
  return u;
}

OperatorCommand SimOperator::update(double t, const pks::Pose& seen) {
  OperatorCommand out;
  // The noise evolves whether or not the sticks are used (AR(1), stationary sigma = noise).
  const double innov = p_.noise * std::sqrt(1.0 - ar_ * ar_);
  for (int i = 0; i < 6; ++i) noise_(i) = ar_ * noise_(i) + innov * rng_.normal();
  if (done_) {
    out.done = true;
    return out;
  }
  const Phase& ph = phase();
  if (ph.kind == Phase::Kind::kGripper) {
    if (!phase_started_) {
      phase_started_ = true;
      phase_t0_ = t;
      out.gripper_event = true;
    }
    if (t - phase_t0_ >= ph.seconds - 1e-9) next_phase(t);
    out.done = done_;
    return out;
  }
  if (!phase_started_) {
    phase_started_ = true;
    phase_t0_ = t;
    target_ = sc_->root_pose(ph.pose);
  }
  const pks::Pose& goal = detour_ ? detour_target_ : target_;
  const double tp = (detour_ ? 2.0 : ph.tol_scale) * p_.tol_pos;
  const double ta = ph.tol_scale * p_.tol_ang;
  const pks::Vec3 ep = goal.p - seen.p;
  const pks::Vec3 ea = pks::rotation_log(goal.R * seen.R.transpose());
  const double np = ep.norm();
  const double na = detour_ ? 0.0 : ea.norm();  // a detour is a position move only

  if (t < busy_until_) return out;  // finding the other bumper, re-gripping the sticks
  if (releasing_) {
    if (t < release_until_) {
      out.u = last_u_;
      return out;
    }
    releasing_ = false;
    mode_active_ = false;
    last_u_.setZero();
  }

  if (!mode_active_) {
    if (np < tp && na < ta) {
      if (detour_) {
        detour_ = false;  // back to the phase's goal
      } else {
        next_phase(t);
        out.done = done_;
      }
      return out;
    }
    const bool need_p = np >= tp, need_a = na >= ta;
    const Mode m = (need_p && need_a) ? (p_.rotate_first ? Mode::kAngular : Mode::kLinear)
                                      : (need_a ? Mode::kAngular : Mode::kLinear);
    mode_active_ = true;
    other_at_start_ = m == Mode::kLinear ? na : np;
    reset_progress(t, m == Mode::kLinear ? np : na);
    if (m != stick_mode_) {
      const bool first = stick_mode_ == Mode::kNone;
      stick_mode_ = m;
      ++switches_;
      if (!first) {
        busy_until_ = t + p_.dwell;
        return out;
      }
    }
  }

  const bool lin = stick_mode_ == Mode::kLinear;
  const double err = lin ? np : na;
  const double tol = lin ? tp : ta;
  // The other error has grown past the operator's notice since this mode began.
  const double other = lin ? na : np;
  const bool other_bad = other > kInterruptFactor * (lin ? ta : tp) && other > 1.5 * other_at_start_;
  if (err < kAimFraction * tol || other_bad) {
    if (p_.overshoot > 0.0 && last_u_.squaredNorm() > 0.0) {
      releasing_ = true;
      release_until_ = t + p_.overshoot;
      out.u = last_u_;
      return out;
    }
    mode_active_ = false;
    last_u_.setZero();
    return out;
  }

  // Progress check: is the arm doing what the sticks ask?
  if (t - ref_t_ >= p_.patience) {
    const bool stuck = expected_ > kMinExpected * tol && (ref_err_ - err) < kStuckFraction * expected_;
    if (stuck) {
      if (detour_) {
        detour_ = false;  // the detour is blocked too: try the goal again
      } else {
        static const double dirs[4][3] = {{0, 0, 1}, {0, 1, 0}, {0, -1, 0}, {1, 0, 0}};
        const int d = rng_.below(4);
        detour_ = true;
        ++detours_;
        detour_target_ = seen;
        for (int i = 0; i < 3; ++i) detour_target_.p(i) += p_.detour * dirs[d][i];
      }
      mode_active_ = false;
      last_u_.setZero();
      return out;
    }
    reset_progress(t, err);
  }

  const pks::Vec6 u = stick(stick_mode_, lin ? ep : ea, tol);
  // Progress the command asks for, toward the goal, over this update.
  const pks::Vec3 dir = (lin ? ep : ea) / (err > 0.0 ? err : 1.0);
  expected_ += std::fmax(0.0, (lin ? u.head<3>() : u.tail<3>()).dot(dir)) * period_;
  last_u_ = u;
  out.u = u;
  return out;
}

}  // namespace pks_study
