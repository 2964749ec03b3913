// SPDX-License-Identifier: MIT
// The IK-target baseline, in the spirit of the paper's "RIK Target" controller (section 4.3):
// each cycle, the pose reached by following the operator's twist for a short look-ahead time is
// solved for by an optimisation-based IK (Ceres: pose terms weighted as eq. 22, a manipulability
// term and a smoothness term toward the current q, joint bounds, warm-started at the current q),
// and the joints are driven toward that solution proportionally, within the velocity limits.
// It is not RelaxedIK itself (no collision or higher-order smoothness terms); docs/study.md
// lists the differences.
#include <cmath>

#include "pks/kinematics.hpp"
#include "pks_study/controllers.hpp"
#include "pks_study/ik.hpp"

namespace pks_study {

namespace {

class IkTarget final : public TwistController {
 public:
  explicit IkTarget(const ControllerSetup& s) : robot_(s.robot), period_(s.period_s) {
    lookahead_ = spec_param(s.spec, "ik_lookahead", 0.5);
    gain_ = spec_param(s.spec, "ik_gain", 1.0 / lookahead_);
    opt_.w_smooth = spec_param(s.spec, "ik_w_smooth", 0.1);
    opt_.w_manip = spec_param(s.spec, "ik_w_manip", 0.5);
    opt_.manip_ref = spec_param(s.spec, "ik_manip_ref", 0.12);
    opt_.max_iterations = static_cast<int>(spec_param(s.spec, "ik_iterations", 20));
    for (const auto& kv : s.spec.params)
      if (kv.first.rfind("ik_", 0) != 0 && kv.first != "seed_offset")
        throw std::runtime_error("controller '" + s.spec.label + "': '" + kv.first +
                                 "' does not apply to ik-target");
    if (!(lookahead_ > 0.0) || !(gain_ > 0.0) || opt_.max_iterations < 1)
      throw std::runtime_error("controller '" + s.spec.label + "': bad ik-target parameters");
  }

  void set_goals(const std::vector<pks::Pose>&) override {}

  void step(const CycleIn& in, double* qdot, CycleStats* stats) override {
    for (int j = 0; j < 7; ++j) qdot[j] = 0.0;
    if (stats) *stats = CycleStats();
    Vec7 q;
    pks::Vec6 u;
    for (int j = 0; j < 7; ++j) q(j) = in.q[j];
    for (int i = 0; i < 6; ++i) u(i) = in.twist[i];
    // No command (or a stale one): no motion, as the core's controllers do.
    if (!(u.squaredNorm() > 0.0) || in.now_s - in.twist_time_s > 0.25) return;
    double pos[3], rot[9];
    robot_->fk(q.data(), pos, rot);
    pks::Pose now;
    now.p = Eigen::Map<const pks::Vec3>(pos);
    now.R = Eigen::Map<const pks::Mat3>(rot);
    const pks::Pose target = pks::apply_twist(now, u, lookahead_);
    const IkResult ik = solve_ik(*robot_, target, q, q, opt_);
    double scale = 1.0;
    Vec7 v;
    for (int j = 0; j < 7; ++j) {
      v(j) = gain_ * pks::joint_difference(ik.q(j), q(j), robot_->joint_types[j]);
      scale = std::fmax(scale, std::fabs(v(j)) / robot_->velocity[j]);
    }
    v /= scale;  // keeps the direction toward the solution
    for (int j = 0; j < 7; ++j) {
      if (robot_->joint_types[j] != pks::JointType::kContinuous) {
        // Never past a limit within one period (the core's position guard).
        const double hi = (robot_->upper[j] - q(j)) / period_, lo = (robot_->lower[j] - q(j)) / period_;
        v(j) = std::fmin(std::fmax(v(j), std::fmin(lo, 0.0)), std::fmax(hi, 0.0));
      }
      qdot[j] = v(j);
    }
    if (stats) stats->search_units = ik.iterations;
  }

 private:
  const pks::RobotModel* robot_;
  double period_;
  double lookahead_ = 0.5, gain_ = 2.0;
  IkOptions opt_;
};

}  // namespace

std::unique_ptr<TwistController> make_ik_target_controller(const ControllerSetup& s) {
  return std::unique_ptr<TwistController>(new IkTarget(s));
}

double spec_param(const ControllerSpec& s, const std::string& key, double def) {
  for (const auto& kv : s.params)
    if (kv.first == key) return kv.second;
  return def;
}

std::unique_ptr<TwistController> make_controller(const ControllerSetup& s) {
  if (s.spec.kind == "ik-target") return make_ik_target_controller(s);
  return make_core_controller(s);
}

}  // namespace pks_study
