// SPDX-License-Identifier: MIT
// The adapter between the study and the library: the ONLY file of the study that touches the
// controllers of core/, and it does so through the C ABI (capi/include/predikcs.h) exactly as a
// user's control loop would: pks_config_default(preset) + field overrides, pks_init in memory
// the study owns, pks_set_goals, one pks_step per cycle with a step-count budget. Any refused
// call is an error of the study, reported with the library's own status text.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "pks/pose.hpp"
#include "pks_study/controllers.hpp"
#include "predikcs.h"

namespace pks_study {

namespace {

pks_preset_t preset_of(const std::string& kind) {
  if (kind == "min-norm") return PKS_PRESET_MIN_NORM;
  if (kind == "damped") return PKS_PRESET_DAMPED;
  if (kind == "gradient-projection") return PKS_PRESET_GRADIENT_PROJECTION;
  if (kind == "predikct") return PKS_PRESET_PREDIKCT;
  if (kind == "predikcs-short") return PKS_PRESET_PREDIKCS_SHORT;
  if (kind == "predikcs-long") return PKS_PRESET_PREDIKCS_LONG;
  if (kind == "predikcs-on-robot") return PKS_PRESET_PREDIKCS_ON_ROBOT;
  if (kind == "min-norm-sns") return PKS_PRESET_MIN_NORM_SNS;
  if (kind == "damped-sns") return PKS_PRESET_DAMPED_SNS;
  if (kind == "servo-like") return PKS_PRESET_SERVO_LIKE;
  if (kind == "predikcs") return PKS_PRESET_PREDIKCS;
  throw std::runtime_error("not a core controller kind: '" + kind + "'");
}

void check(pks_status_t st, const std::string& label, const char* what) {
  if (st != PKS_OK)
    throw std::runtime_error("controller '" + label + "': " + what + " failed: " +
                             pks_status_str(st));
}

// Applies a spec's overrides to the configuration. Keys that belong to the study or to the
// IK-target controller are skipped here. The C ABI validates every value at pks_init.
void apply(const ControllerSpec& s, pks_config_t* c) {
  // reward_* (and `weights`) set the reward of the controller's own algorithm.
  pks_reward_t& reward = s.kind == "predikct" ? c->predikct.reward : c->predikcs.reward;
  for (const auto& kv : s.params) {
    const std::string& k = kv.first;
    const double v = kv.second;
    // Integers are checked before the cast (an out-of-range cast is undefined behaviour); the
    // C ABI validates every value's range at pks_init.
    const auto i32 = [&] {
      if (!(v >= -1e9 && v <= 1e9) || v != std::floor(v))
        throw std::runtime_error("controller '" + s.label + "': '" + k + "' must be an integer");
      return static_cast<std::int32_t>(v);
    };
    if (k == "alpha") c->predikcs.alpha = v;
    else if (k == "w") c->predikcs.voo_uniform_prob = v;
    else if (k == "k") c->predikcs.rollouts_per_arm = i32();
    else if (k == "h") c->predikcs.horizon_s = v;
    else if (k == "tau") c->predikcs.window_s = v;
    else if (k == "dt") c->predikcs.dt_s = v;
    else if (k == "gamma") c->predikcs.gamma = v;
    else if (k == "voo_tries") c->predikcs.voo_tries = i32();
    else if (k == "voo_sigma_frac") c->predikcs.voo_sigma_frac = v;
    else if (k == "align_threshold") c->predikcs.align_threshold_rad = v;
    else if (k == "best_hysteresis") c->predikcs.best_hysteresis = v;
    else if (k == "best_confidence") c->predikcs.best_confidence = v;
    else if (k == "law_damping") c->predikcs.law_damping = v;
    else if (k == "pull_speed_max") c->predikcs.pull_speed_max_rad_s = v;
    else if (k == "pull_accel_share") c->predikcs.pull_accel_share = v;
    else if (k == "rollout_executor") c->predikcs.rollout_executor = v != 0.0 ? 1 : 0;
    else if (k == "reward_distance") reward.distance = v;
    else if (k == "reward_manipulability") reward.manipulability = v;
    else if (k == "reward_joint_limit") reward.joint_limit = v;
    else if (k == "reward_limit_zone") reward.limit_zone_rad = v;
    else if (k == "op_model") {
      if (v != 0.0 && v != 1.0 && v != 2.0)
        throw std::runtime_error("controller '" + s.label + "': op_model must be 0 (goal), 1 (line) or 2 (gamepad)");
      c->op.model = v == 0.0 ? PKS_OP_MODEL_GOAL : v == 1.0 ? PKS_OP_MODEL_LINE : PKS_OP_MODEL_GAMEPAD;
    }
    else if (k == "op_noise_frac") c->op.noise_frac = v;
    else if (k == "op_min_speed") c->op.min_speed = v;
    else if (k == "goal_dt") c->op.goal_dt_s = v;
    else if (k == "line_noise") c->op.line_noise = v;
    else if (k == "gamepad_approach") c->op.gamepad_approach_m = v;
    else if (k == "gamepad_switch_ratio") c->op.gamepad_switch_ratio = v;
    else if (k == "damping") c->damping = v;
    else if (k == "damping_max") c->damping_max = v;
    else if (k == "damping_m0") c->damping_manip_threshold = v;
    else if (k == "gradient_gain") c->gradient_gain = v;
    else if (k == "nullspace_within_limits") c->nullspace_within_limits = v != 0.0 ? 1 : 0;
    else if (k == "accel_limit") c->accel_limit_rad_s2 = v;
    else if (k == "limit_output_accel") c->limit_output_accel = v != 0.0 ? 1 : 0;
    else if (k == "sns") c->sns = v != 0.0 ? 1 : 0;
    else if (k == "sns_max_iterations") c->sns_max_iterations = i32();
    else if (k == "servo_cond_slowdown") c->servo_cond_slowdown = v;
    else if (k == "servo_cond_halt") c->servo_cond_halt = v;
    else if (k == "servo_limit_margin") c->servo_limit_margin_rad = v;
    else if (k == "seed_offset") {
      if (!(v >= 0.0 && v <= 1e15) || v != std::floor(v))
        throw std::runtime_error("controller '" + s.label + "': seed_offset must be an integer in [0, 1e15]");
      c->seed += static_cast<std::uint64_t>(v);
    }
    else if (k == "budget_steps") continue;
    else if (k.rfind("ik_", 0) == 0)
      throw std::runtime_error("controller '" + s.label + "': '" + k + "' is an ik-target parameter");
    else
      throw std::runtime_error("controller '" + s.label + "': unknown parameter '" + k + "'");
  }
}

class CoreController final : public TwistController {
 public:
  explicit CoreController(const ControllerSetup& s) : label_(s.spec.label) {
    pks_config_t cfg;
    check(pks_config_default(&cfg, preset_of(s.spec.kind), s.robot->name), label_,
          "pks_config_default");
    cfg.seed = s.seed;
    cfg.period_s = s.period_s;  // the guards' and accel box's period is the control period
    apply(s.spec, &cfg);
    budget_ = static_cast<std::int64_t>(
        spec_param(s.spec, "budget_steps", static_cast<double>(s.budget_steps)));
    dof_ = s.robot->dof;
    // The caller owns the memory (megabytes for the desktop profile): here, the heap.
    const std::size_t align = pks_controller_align();
    size_ = (pks_controller_size(cfg.profile) + align - 1) / align * align;
    mem_ = std::aligned_alloc(align, size_);
    if (mem_ == nullptr) throw std::runtime_error("controller '" + label_ + "': out of memory");
    const pks_status_t st = pks_init(mem_, size_, &cfg, &ctl_);
    if (st != PKS_OK) {
      std::free(mem_);
      check(st, label_, "pks_init");
    }
    algorithm_ = cfg.algorithm;
  }
  ~CoreController() override { std::free(mem_); }
  CoreController(const CoreController&) = delete;
  CoreController& operator=(const CoreController&) = delete;

  void set_goals(const std::vector<pks::Pose>& goals) override {
    std::vector<pks_pose_t> g(goals.size());
    for (std::size_t i = 0; i < goals.size(); ++i) {
      const pks::Quat quat(goals[i].R);
      for (int a = 0; a < 3; ++a) g[i].pos_m[a] = goals[i].p(a);
      g[i].quat_wxyz[0] = quat.w();
      g[i].quat_wxyz[1] = quat.x();
      g[i].quat_wxyz[2] = quat.y();
      g[i].quat_wxyz[3] = quat.z();
    }
    check(pks_set_goals(ctl_, g.data(), static_cast<std::int32_t>(g.size())), label_,
          "pks_set_goals");
  }

  void step(const CycleIn& in, double* qdot, CycleStats* stats) override {
    pks_input_t x;
    std::memset(&x, 0, sizeof(x));
    x.dof = dof_;
    x.has_qdot = 1;
    for (int j = 0; j < dof_; ++j) {
      x.q_rad[j] = in.q[j];
      x.qdot_rad_s[j] = in.v[j];
    }
    for (int i = 0; i < 3; ++i) {
      x.twist_lin_m_s[i] = in.twist[i];
      x.twist_ang_rad_s[i] = in.twist[3 + i];
    }
    x.twist_time_s = in.twist_time_s;
    x.now_s = in.now_s;
    x.gripper_events = in.gripper_event ? 1u : 0u;
    pks_budget_t b = {in.budget_steps >= 0 ? in.budget_steps : budget_, 0};
    pks_output_t out;
    check(pks_step(ctl_, &x, &b, &out), label_, "pks_step");
    for (int j = 0; j < dof_; ++j) qdot[j] = out.qdot_rad_s[j];
    if (stats) {
      stats->search_units = out.search_units;
      stats->flags = out.flags;
      stats->nullspace_scaled = (out.flags & PKS_FLAG_NULLSPACE_SCALED) != 0;
      stats->has_target = algorithm_ == PKS_ALGORITHM_PREDIKCS &&
                          (out.flags & (PKS_FLAG_NO_TARGET | PKS_FLAG_ZERO_TWIST | PKS_FLAG_STALE)) == 0;
      for (int j = 0; j < dof_; ++j) stats->target[j] = out.q_target_rad[j];
    }
  }

 private:
  std::string label_;
  void* mem_ = nullptr;
  std::size_t size_ = 0;
  pks_controller_t* ctl_ = nullptr;
  pks_algorithm_t algorithm_ = PKS_ALGORITHM_MIN_NORM;
  std::int32_t dof_ = 0;
  std::int64_t budget_ = 0;
};

}  // namespace

std::unique_ptr<TwistController> make_core_controller(const ControllerSetup& s) {
  return std::unique_ptr<TwistController>(new CoreController(s));
}

}  // namespace pks_study
