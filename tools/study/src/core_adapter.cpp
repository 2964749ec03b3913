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
#include "pks_config_table.h"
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

// The configuration table (capi/config/pks_config_table.h): a key of a controller statement
// is a row's key, its value goes to the row's field of pks_config_t.
const pks_config_field_t kConfigRows[] = PKS_CONFIG_FIELDS_INIT;
// The study sets the control period itself (the scenario's control rate): not a key.
const char* const kStudyOwnedKey = "period_s";

const pks_config_field_t* config_row(const std::string& key) {
  for (const pks_config_field_t& r : kConfigRows)
    if (key == r.key) return &r;
  return nullptr;
}

class CoreController final : public TwistController {
 public:
  explicit CoreController(const ControllerSetup& s) : label_(s.spec.label) {
    pks_config_t cfg;
    check(pks_config_default(&cfg, preset_of(s.spec.kind), s.robot->name), label_,
          "pks_config_default");
    cfg.seed = s.seed;
    cfg.period_s = s.period_s;  // the guards' and accel box's period is the control period
    apply_config(s.spec, &cfg);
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
      stats->task_scale = out.task_scale;
      stats->manipulability = out.manipulability;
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

// Applies a spec's overrides to the configuration. Keys that belong to the study or to the
// IK-target controller are skipped here. The C ABI validates every value at pks_init.
void apply_config(const ControllerSpec& s, pks_config_t* c) {
  for (const auto& kv : s.params) {
    const std::string& k = kv.first;
    const double v = kv.second;
    if (k == "seed_offset") {
      if (!(v >= 0.0 && v <= 1e15) || v != std::floor(v))
        throw std::runtime_error("controller '" + s.label + "': seed_offset must be an integer in [0, 1e15]");
      c->seed += static_cast<std::uint64_t>(v);
      continue;
    }
    if (k == "budget_steps") continue;
    if (k.rfind("ik_", 0) == 0)
      throw std::runtime_error("controller '" + s.label + "': '" + k + "' is an ik-target parameter");
    // reward_* (and `weights`) set the reward of the controller's own algorithm: PrediKCT's
    // are the table's tree_reward_* rows.
    const pks_config_field_t* r =
        config_row(s.kind == "predikct" && k.rfind("reward_", 0) == 0 ? "tree_" + k : k);
    if (r == nullptr || k == kStudyOwnedKey)
      throw std::runtime_error("controller '" + s.label + "': unknown parameter '" + k + "'");
    unsigned char* field = reinterpret_cast<unsigned char*>(c) + r->offset;
    if (r->kind == PKS_CFG_REAL) {
      std::memcpy(field, &v, sizeof(v));
      continue;
    }
    // Integers are checked before the cast (an out-of-range cast is undefined behaviour); the
    // C ABI validates every value's range at pks_init. A 0/1 switch takes any number, non-zero
    // meaning 1.
    std::int32_t i;
    if (r->kind == PKS_CFG_FLAG) {
      i = v != 0.0 ? 1 : 0;
    } else {
      if (!(v >= -1e9 && v <= 1e9) || v != std::floor(v))
        throw std::runtime_error("controller '" + s.label + "': '" + k + "' must be an integer");
      i = static_cast<std::int32_t>(v);
    }
    std::memcpy(field, &i, sizeof(i));
  }
}

std::vector<std::string> config_table_keys() {
  std::vector<std::string> keys;
  for (const pks_config_field_t& r : kConfigRows)
    if (std::string(r.key) != kStudyOwnedKey) keys.emplace_back(r.key);
  return keys;
}

std::unique_ptr<TwistController> make_core_controller(const ControllerSetup& s) {
  return std::unique_ptr<TwistController>(new CoreController(s));
}

}  // namespace pks_study
