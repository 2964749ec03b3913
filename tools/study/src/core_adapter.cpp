// The adapter between the study and the core's controllers: the ONLY file of the study that
// touches pks::Controller. When the C ABI (capi/) is used instead, only this file changes:
// pks_config_default(preset) + field overrides, pks_init in caller memory, pks_set_goals,
// pks_step with a step-count budget.
#include <cmath>
#include <stdexcept>
#include <string>

#include "pks/controller.hpp"
#include "pks_study/controllers.hpp"

namespace pks_study {

namespace {

using Profile = pks::ProfileDesktop;
using Ctl = pks::Controller<Profile>;
constexpr int N = Profile::kDof;

pks::Preset preset_of(const std::string& kind) {
  if (kind == "min-norm") return pks::Preset::kMinNorm;
  if (kind == "damped") return pks::Preset::kDamped;
  if (kind == "gradient-projection") return pks::Preset::kGradientProjection;
  if (kind == "predikct") return pks::Preset::kPrediKCT;
  if (kind == "predikcs-short") return pks::Preset::kPrediKCSShort;
  if (kind == "predikcs-long") return pks::Preset::kPrediKCSLong;
  if (kind == "predikcs-on-robot") return pks::Preset::kPrediKCSOnRobot;
  throw std::runtime_error("not a core controller kind: '" + kind + "'");
}

// Applies a spec's overrides to the core's parameters. Keys that belong to the study or to the
// IK-target controller are skipped here.
void apply(const ControllerSpec& s, pks::Params* p) {
  for (const auto& kv : s.params) {
    const std::string& k = kv.first;
    const double v = kv.second;
    if (k == "alpha") p->alpha = v;
    else if (k == "w") p->w = v;
    else if (k == "k") p->k = static_cast<int>(v);
    else if (k == "h") p->h = v;
    else if (k == "tau") p->tau = v;
    else if (k == "dt") p->dt = v;
    else if (k == "gamma") p->gamma = v;
    else if (k == "voo_tries") p->voo_tries = static_cast<int>(v);
    else if (k == "voo_sigma_frac") p->voo_sigma_frac = v;
    else if (k == "align_threshold") p->align_threshold = v;
    else if (k == "best_hysteresis") p->best_hysteresis = v;
    else if (k == "reward_distance") p->reward.distance = v;
    else if (k == "reward_manipulability") p->reward.manipulability = v;
    else if (k == "reward_joint_limit") p->reward.joint_limit = v;
    else if (k == "reward_limit_zone") p->reward.limit_zone = v;
    else if (k == "op_model") p->op_model = v != 0.0 ? pks::OperatorModelKind::kLine : pks::OperatorModelKind::kGoal;
    else if (k == "op_noise_frac") p->op_noise_frac = v;
    else if (k == "op_min_speed") p->op_min_speed = v;
    else if (k == "goal_dt") p->goal_dt = v;
    else if (k == "line_noise") p->line_noise = v;
    else if (k == "damping") p->damping = v;
    else if (k == "damping_max") p->damping_max = v;
    else if (k == "damping_m0") p->damping_manip_threshold = v;
    else if (k == "gradient_gain") p->gradient_gain = v;
    else if (k == "nullspace_within_limits") p->nullspace_within_limits = v != 0.0;
    else if (k == "accel_limit") p->accel_limit = v;
    else if (k == "limit_output_accel") p->limit_output_accel = v != 0.0;
    else if (k == "seed_offset") p->seed += static_cast<std::uint64_t>(v);
    else if (k == "budget_steps") continue;
    else if (k.rfind("ik_", 0) == 0)
      throw std::runtime_error("controller '" + s.label + "': '" + k + "' is an ik-target parameter");
    else
      throw std::runtime_error("controller '" + s.label + "': unknown parameter '" + k + "'");
  }
}

class CoreController final : public TwistController {
 public:
  explicit CoreController(const ControllerSetup& s) : ctl_(new Ctl()) {
    pks::Params p = pks::preset_params(preset_of(s.spec.kind));
    p.seed = s.seed;
    p.period_s = s.period_s;  // the guards' and accel box's period is the control period
    apply(s.spec, &p);
    budget_ = static_cast<std::int64_t>(spec_param(s.spec, "budget_steps", static_cast<double>(s.budget_steps)));
    const pks::CoreStatus st = ctl_->init(p, s.robot);
    if (st != pks::CoreStatus::kOk)
      throw std::runtime_error("controller '" + s.spec.label + "': core init failed (status " +
                               std::to_string(static_cast<int>(st)) + ")");
  }

  void set_goals(const std::vector<pks::Pose>& goals) override {
    if (!ctl_->operator_model().set_goals(goals.data(), static_cast<int>(goals.size())))
      throw std::runtime_error("too many goals for the controller profile");
  }

  void step(const CycleIn& in, double* qdot, CycleStats* stats) override {
    pks::StepInput<N> si;
    for (int j = 0; j < N; ++j) {
      si.q(j) = in.q[j];
      si.v(j) = in.v[j];
    }
    for (int i = 0; i < 6; ++i) si.twist(i) = in.twist[i];
    si.twist_time_s = in.twist_time_s;
    si.now_s = in.now_s;
    si.gripper_event = in.gripper_event;
    pks::Budget b;
    b.steps = in.budget_steps >= 0 ? in.budget_steps : budget_;
    pks::StepOutput<N> out;
    ctl_->step(si, b, &out);
    for (int j = 0; j < N; ++j) qdot[j] = out.qdot(j);
    if (stats) {
      stats->search_units = out.search_units;
      stats->flags = out.flags;
      stats->nullspace_scaled = (out.flags & pks::kFlagNullspaceScaled) != 0;
      stats->has_target = ctl_->params().algorithm == pks::Algorithm::kPrediKCS &&
                          (out.flags & (pks::kFlagNoTarget | pks::kFlagZeroTwist | pks::kFlagStale)) == 0;
      for (int j = 0; j < N; ++j) stats->target[j] = out.target(j);
    }
  }

 private:
  std::unique_ptr<Ctl> ctl_;  // megabytes: on the heap
  std::int64_t budget_ = 0;
};

}  // namespace

std::unique_ptr<TwistController> make_core_controller(const ControllerSetup& s) {
  return std::unique_ptr<TwistController>(new CoreController(s));
}

}  // namespace pks_study
