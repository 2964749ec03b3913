// SPDX-License-Identifier: MIT
// The closed-loop scenario (see scenario.hpp). The controller is used through the C ABI only;
// the simulated arm uses pks::plant_step_closed from core/ (the plant is not part of the
// controller, it stands for the real arm).
#include "scenario.hpp"

#include <cmath>
#include <cstring>

#include "pks/plant.hpp"
#include "predikcs.h"

namespace pks_scenario {

const char* call_name(Call c) {
  switch (c) {
    case Call::kConfig: return "pks_config_default";
    case Call::kInit: return "pks_init";
    case Call::kGoals: return "pks_set_goals";
    case Call::kFk: return "pks_fk";
    case Call::kStep: return "pks_step(budget)";
    case Call::kFast: return "pks_step(fast path)";
    case Call::kUnit: return "pks_search(1 unit)";
    case Call::kDiag: return "pks_get_diagnostics";
    case Call::kStepSns: return "pks_step(budget, sns)";
    case Call::kFastSns: return "pks_step(fast path, sns)";
    case Call::kUnitSns: return "pks_search(1 unit, sns)";
    case Call::kCount: break;
  }
  return "?";
}

namespace {

constexpr int N = 7;
constexpr double kStart[N] = {0.0, -1.0, 0.0, 0.95, 0.0, 1.06, 0.0};
constexpr std::uint64_t kSeed = 20240607;

// The operator's task: four poses in torso_lift_link, visited in order and then again. The
// gripper points down (x axis along -z of the root, a rotation of +90 deg about y) at the two
// table goals and keeps the root's orientation at the two shelf goals.
constexpr int kGoals = 4;
constexpr double kHalfSqrt2 = 0.70710678118654752440;
const pks_pose_t kGoalPoses[kGoals] = {
    {{0.75, 0.0, -0.35}, {kHalfSqrt2, 0.0, kHalfSqrt2, 0.0}},
    {{0.55, 0.45, -0.30}, {kHalfSqrt2, 0.0, kHalfSqrt2, 0.0}},
    {{0.80, -0.30, 0.10}, {1.0, 0.0, 0.0, 0.0}},
    {{0.45, 0.55, 0.15}, {1.0, 0.0, 0.0, 0.0}},
};

// A gamepad-like operator closing the loop on the pose it sees: proportional on the position
// and orientation errors, each axis capped like a stick (0.075 m/s, 0.2 rad/s). At a goal it
// closes the gripper (a gripper event: the controller resets its belief), pauses, and heads
// for the next goal; a goal it cannot reach within kGiveUpCycles is abandoned the same way.
struct Operator {
  static constexpr double kLinGain = 1.0, kAngGain = 1.0;  // 1/s
  static constexpr double kLinCap = 0.075, kAngCap = 0.2;   // m/s, rad/s per axis
  static constexpr double kReachPos = 0.03, kReachAng = 0.05;  // m, rad
  static constexpr int kPauseCycles = 5, kGiveUpCycles = 120;

  int goal = 0;
  int on_goal = 0;  // cycles spent on the current goal
  int pause = 0;    // cycles left standing still
  int reached = 0, abandoned = 0;

  static double clamp(double x, double c) { return x < -c ? -c : (x > c ? c : x); }

  // R column-major from a unit quaternion (w, x, y, z).
  static void rotation(const double* qt, double* R) {
    const double w = qt[0], x = qt[1], y = qt[2], z = qt[3];
    R[0] = 1.0 - 2.0 * (y * y + z * z);
    R[1] = 2.0 * (x * y + w * z);
    R[2] = 2.0 * (x * z - w * y);
    R[3] = 2.0 * (x * y - w * z);
    R[4] = 1.0 - 2.0 * (x * x + z * z);
    R[5] = 2.0 * (y * z + w * x);
    R[6] = 2.0 * (x * z + w * y);
    R[7] = 2.0 * (y * z - w * x);
    R[8] = 1.0 - 2.0 * (x * x + y * y);
  }

  // The twist for the pose seen now; *gripper is set when the operator closes the gripper.
  void command(const double* pos, const double* rot, double* lin, double* ang,
               std::uint32_t* gripper) {
    *gripper = 0;
    for (int i = 0; i < 3; ++i) lin[i] = ang[i] = 0.0;  // bound: 3 axes
    if (pause > 0) {
      --pause;
      return;
    }
    const pks_pose_t& g = kGoalPoses[goal];
    double Rg[9];
    rotation(g.quat_wxyz, Rg);
    double dp[3], ew[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < 3; ++i) dp[i] = g.pos_m[i] - pos[i];  // bound: 3 axes
    // Orientation error 1/2 sum_c (r_c x g_c) over the columns: the rotation vector for small
    // errors, and always a direction that reduces the error.
    for (int c = 0; c < 3; ++c) {  // bound: 3 columns
      const double* r = rot + 3 * c;
      const double* h = Rg + 3 * c;
      ew[0] += 0.5 * (r[1] * h[2] - r[2] * h[1]);
      ew[1] += 0.5 * (r[2] * h[0] - r[0] * h[2]);
      ew[2] += 0.5 * (r[0] * h[1] - r[1] * h[0]);
    }
    const double dpn = std::sqrt(dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2]);
    const double ewn = std::sqrt(ew[0] * ew[0] + ew[1] * ew[1] + ew[2] * ew[2]);
    ++on_goal;
    const bool at_goal = dpn < kReachPos && ewn < kReachAng;
    if (at_goal || on_goal > kGiveUpCycles) {
      if (at_goal) ++reached; else ++abandoned;
      *gripper = 1;
      pause = kPauseCycles;
      on_goal = 0;
      goal = (goal + 1) % kGoals;
      return;
    }
    for (int i = 0; i < 3; ++i) {  // bound: 3 axes
      lin[i] = clamp(kLinGain * dp[i], kLinCap);
      ang[i] = clamp(kAngGain * ew[i], kAngCap);
    }
  }
};

// One output line in a fixed buffer (no printf: newlib's would bring malloc into the firmware).
class Line {
 public:
  explicit Line(const Hooks& h) : h_(h) {}
  Line& s(const char* t) {
    while (*t != '\0' && n_ < kCap) buf_[n_++] = *t++;  // bound: kCap
    return *this;
  }
  Line& i(std::int64_t v) {
    if (v < 0) {
      s("-");
      return u(static_cast<std::uint64_t>(-(v + 1)) + 1u);
    }
    return u(static_cast<std::uint64_t>(v));
  }
  Line& u(std::uint64_t v) {
    char t[21];
    int k = 0;
    do {  // bound: 20 decimal digits
      t[k++] = static_cast<char>('0' + static_cast<int>(v % 10u));
      v /= 10u;
    } while (v != 0u);
    while (k > 0 && n_ < kCap) buf_[n_++] = t[--k];  // bound: 20
    return *this;
  }
  Line& hex(std::uint64_t v, int digits) {
    static const char kHex[] = "0123456789abcdef";
    for (int d = digits - 1; d >= 0 && n_ < kCap; --d)  // bound: 16 digits
      buf_[n_++] = kHex[(v >> (4 * d)) & 0xfu];
    return *this;
  }
  // The bits of x: equal text <=> equal doubles (and -0.0 differs from 0.0).
  Line& x(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return hex(b, 16);
  }
  Line& xs(const double* v, int n) {
    for (int j = 0; j < n; ++j) s(j == 0 ? "" : ",").x(v[j]);  // bound: n <= 7
    return *this;
  }
  void end() {
    if (n_ < kCap + 1) buf_[n_++] = '\n';
    h_.emit(h_.ctx, buf_, n_);
    n_ = 0;
  }

 private:
  static constexpr std::size_t kCap = 1020;
  const Hooks& h_;
  char buf_[kCap + 2];
  std::size_t n_ = 0;
};

struct Bracket {
  Bracket(const Hooks& h, Call c) : h_(h), c_(c) {
    if (h_.begin != nullptr) h_.begin(h_.ctx, c_);
  }
  ~Bracket() {
    if (h_.end != nullptr) h_.end(h_.ctx, c_);
  }
  Bracket(const Bracket&) = delete;
  Bracket& operator=(const Bracket&) = delete;
  const Hooks& h_;
  Call c_;
};

int check(const Hooks& h, bool ok, const char* what, std::int64_t value) {
  if (ok) return 0;
  Line(h).s("FAIL ").s(what).s(" (").i(value).s(")").end();
  return 1;
}

// One run; `tag` is "B" (budget) or "S" (split), "b" or "s" with the recommended preset
// (sns: the executor on).
int run_once(const Settings& s, const Hooks& h, void* mem, std::size_t mem_size, bool split,
             bool sns) {
  const char* tag = sns ? (split ? "s" : "b") : (split ? "S" : "B");
  const Call step_call = sns ? Call::kStepSns : Call::kStep;
  const Call fast_call = sns ? Call::kFastSns : Call::kFast;
  const Call unit_call = sns ? Call::kUnitSns : Call::kUnit;
  int fails = 0;
  pks_config_t cfg;
  pks_status_t st;
  {
    Bracket b(h, Call::kConfig);
    st = pks_config_default(&cfg, sns ? PKS_PRESET_PREDIKCS : PKS_PRESET_PREDIKCS_LONG,
                            "fetch_gripper");
  }
  fails += check(h, st == PKS_OK, "pks_config_default", st);
  cfg.profile = PKS_PROFILE_MCU;
  cfg.seed = kSeed;
  pks_controller_t* ctl = nullptr;
  {
    Bracket b(h, Call::kInit);
    st = pks_init(mem, mem_size, &cfg, &ctl);
  }
  fails += check(h, st == PKS_OK,
                 sns ? "pks_init (mcu profile, recommended preset)"
                     : "pks_init (mcu profile, long-horizon preset)",
                 st);
  if (st != PKS_OK) return fails;
  {
    Bracket b(h, Call::kGoals);
    st = pks_set_goals(ctl, kGoalPoses, kGoals);
  }
  fails += check(h, st == PKS_OK, "pks_set_goals", st);

  pks_robot_info_t info;
  fails += check(h, pks_get_robot_info(ctl, &info) == PKS_OK, "pks_get_robot_info", 0);
  double lower[N], upper[N], vmax[N];
  pks::JointType types[N];
  for (int j = 0; j < N; ++j) {  // bound: N joints
    lower[j] = info.limits[j].lower;
    upper[j] = info.limits[j].upper;
    vmax[j] = info.limits[j].velocity_max;
    types[j] = static_cast<pks::JointType>(info.joint_type[j]);
  }
  // The simulated arm: the acceleration limit the controller assumes, 10 ms substeps.
  const pks::PlantLimits arm = {lower, upper, vmax, types, cfg.accel_limit_rad_s2, 0.01};

  Line(h).s(tag).s(" run ").s(split ? "split" : "budget").s(" cycles ").i(s.cycles)
      .s(" units ").i(s.units).s(" period ").x(cfg.period_s).s(" sns ").i(cfg.sns)
      .s(" rollout_executor ").i(cfg.predikcs.rollout_executor).end();

  pks::VecN<N> q, v;
  for (int j = 0; j < N; ++j) {  // bound: N joints
    q(j) = kStart[j];
    v(j) = 0.0;
  }
  Operator op;
  const pks_budget_t budget = {s.units, 0};
  const pks_budget_t none = {0, 0};
  const pks_budget_t one = {1, 0};
  pks_diagnostics_t d0, d1;
  std::memset(&d0, 0, sizeof d0);
  std::memset(&d1, 0, sizeof d1);
  for (int k = 0; k < s.cycles; ++k) {  // bound: s.cycles
    const double t = static_cast<double>(k) * cfg.period_s;
    pks_pose_t pose;
    double rot[9];
    {
      Bracket b(h, Call::kFk);
      st = pks_fk(ctl, q.data(), &pose, rot);
    }
    fails += check(h, st == PKS_OK, "pks_fk", st);
    pks_input_t in;
    std::memset(&in, 0, sizeof in);
    in.dof = N;
    in.has_qdot = 1;
    for (int j = 0; j < N; ++j) {  // bound: N joints
      in.q_rad[j] = q(j);
      in.qdot_rad_s[j] = v(j);
    }
    op.command(pose.pos_m, rot, in.twist_lin_m_s, in.twist_ang_rad_s, &in.gripper_events);
    in.twist_time_s = t;
    in.now_s = t;

    pks_output_t out;
    std::int64_t units = 0;
    char kinds[512];
    int nk = 0;
    if (!split) {
      Bracket b(h, step_call);
      st = pks_step(ctl, &in, &budget, &out);
      units = out.search_units;
    } else {
      {
        Bracket b(h, fast_call);
        st = pks_step(ctl, &in, &none, &out);
      }
      units = out.search_units;
      (void)pks_get_diagnostics(ctl, &d0);
      for (std::int64_t u = 0; u < s.units; ++u) {  // bound: s.units
        std::int64_t spent = 0;
        pks_status_t su;
        {
          Bracket b(h, unit_call);
          su = pks_search(ctl, &one, &spent);
        }
        fails += check(h, su == PKS_OK && spent == 1, "pks_search(1 unit)", su);
        units += spent;
        // What the unit did, from the counters it moved (C: a rollout step that completed an
        // arm and scored it, R: a rollout step, E: a re-evaluation, O: a VOO draw or a skip).
        (void)pks_get_diagnostics(ctl, &d1);
        char kind = 'O';
        if (d1.arms_completed != d0.arms_completed) kind = 'C';
        else if (d1.rollout_steps != d0.rollout_steps) kind = 'R';
        else if (d1.reevaluations != d0.reevaluations) kind = 'E';
        if (nk < static_cast<int>(sizeof kinds) - 1) kinds[nk++] = kind;
        d0 = d1;
      }
    }
    kinds[nk] = '\0';
    fails += check(h, st == PKS_OK, "pks_step", st);
    fails += check(h, units == s.units, "search units spent in the cycle", units);

    // The cycle record (the same in both runs).
    Line(h).s(tag).s(" c ").i(k).s(" st ").i(out.status).s(" fl ").hex(out.flags, 4)
        .s(" u ").i(units).s(" g ").i(op.goal).s(" m ").x(out.manipulability)
        .s(" q ").xs(in.q_rad, N).s(" qd ").xs(out.qdot_rad_s, N)
        .s(" tg ").xs(out.q_target_rad, N).s(" tw ").xs(in.twist_lin_m_s, 3).s(",")
        .xs(in.twist_ang_rad_s, 3).end();
    if (split) Line(h).s(tag).s(" k ").i(k).s(" ").s(kinds).end();

    pks::VecN<N> qdot;
    for (int j = 0; j < N; ++j) qdot(j) = out.qdot_rad_s[j];  // bound: N joints
    pks::plant_step_closed<N>(arm, qdot, cfg.period_s, &q, &v);
  }

  pks_diagnostics_t d;
  {
    Bracket b(h, Call::kDiag);
    st = pks_get_diagnostics(ctl, &d);
  }
  fails += check(h, st == PKS_OK, "pks_get_diagnostics", st);
  fails += check(h, d.guard_faults == 0, "guard faults", static_cast<std::int64_t>(d.guard_faults));
  fails += check(h, d.rejected_calls == 0, "rejected calls", static_cast<std::int64_t>(d.rejected_calls));
  Line(h).s(tag).s(" diag steps ").u(d.steps).s(" search_units ").u(d.search_units)
      .s(" rollouts ").u(d.rollouts).s(" rollout_steps ").u(d.rollout_steps)
      .s(" arms_completed ").u(d.arms_completed).s(" arms_dropped ").u(d.arms_dropped)
      .s(" arms_expired ").u(d.arms_expired).s(" reevaluations ").u(d.reevaluations)
      .s(" arms_alive ").i(d.arms_alive).s(" saturations ").u(d.saturations)
      .s(" near_singular ").u(d.near_singular).s(" stale ").u(d.stale_commands).end();
  double prob[PKS_MAX_GOALS];
  std::int32_t n = 0;
  fails += check(h, pks_get_belief(ctl, prob, &n) == PKS_OK, "pks_get_belief", 0);
  Line(h).s(tag).s(" operator reached ").i(op.reached).s(" abandoned ").i(op.abandoned)
      .s(" belief ").xs(prob, n).s(" q ").xs(q.data(), N).end();
  return fails;
}

// The mcu profile holds the long-horizon preset exactly (7 rollouts of 15 steps, 5 stored
// states, 24 arms); one rollout more, or a horizon whose rollouts need more than 16 steps, is
// refused at init rather than truncated.
int check_profile_refusals(const Hooks& h, void* mem, std::size_t mem_size) {
  int fails = 0;
  for (int c = 0; c < 2; ++c) {  // bound: 2 configurations
    pks_config_t cfg;
    (void)pks_config_default(&cfg, PKS_PRESET_PREDIKCS_LONG, "fetch_gripper");
    cfg.profile = PKS_PROFILE_MCU;
    if (c == 0) cfg.predikcs.rollouts_per_arm = 8;
    if (c == 1) cfg.predikcs.horizon_s = 13.0;
    pks_controller_t* ctl = nullptr;
    const pks_status_t st = pks_init(mem, mem_size, &cfg, &ctl);
    Line(h).s("R refused ").s(c == 0 ? "rollouts_per_arm 8" : "horizon_s 13").s(": ").i(st).end();
    fails += check(h, st == PKS_ERR_CONFIG_EXCEEDS_PROFILE && ctl == nullptr,
                   "the mcu profile refuses what it cannot hold", st);
  }
  return fails;
}

}  // namespace

int run(const Settings& s, const Hooks& h, void* mem, std::size_t mem_size) {
  int fails = 0;
  Line(h).s("predikcs ").s(pks_version_string()).s(" scenario: fetch_gripper, mcu profile, "
                                                   "PrediKCS long horizon").end();
  fails += check_profile_refusals(h, mem, mem_size);
  if (s.run_budget) fails += run_once(s, h, mem, mem_size, false, false);
  if (s.run_split) fails += run_once(s, h, mem, mem_size, true, false);
  if (s.run_sns && s.run_budget) fails += run_once(s, h, mem, mem_size, false, true);
  if (s.run_sns && s.run_split) fails += run_once(s, h, mem, mem_size, true, true);
  Line(h).s(fails == 0 ? "PASS" : "FAIL").s(" scenario checks failed: ").i(fails).end();
  return fails;
}

}  // namespace pks_scenario
