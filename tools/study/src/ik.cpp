// SPDX-License-Identifier: MIT
#include "pks_study/ik.hpp"

#include <ceres/ceres.h>

#include <cmath>

#include "pks/kinematics.hpp"
#include "pks/rng.hpp"

namespace pks_study {

namespace {

void forward(const pks::RobotModel& robot, const double* q, pks::Pose* pose, pks::Jacobian<7>* J) {
  double rot[9];
  robot.fk_jacobian(q, pose->p.data(), rot, J->data());
  pose->R = Eigen::Map<const pks::Mat3>(rot);
}

// Pose and manipulability residuals (7), differentiated numerically (central differences: 14
// forward-kinematics calls, ~1.5 us with the generated code).
struct PoseResidual {
  const pks::RobotModel* robot;
  pks::Pose target;
  IkOptions opt;
  bool operator()(const double* q, double* r) const {
    pks::Pose pose;
    pks::Jacobian<7> J;
    forward(*robot, q, &pose, &J);
    const pks::Vec3 dp = pose.p - target.p;
    const pks::Vec3 dr = pks::rotation_log(pose.R * target.R.transpose());
    for (int i = 0; i < 3; ++i) {
      r[i] = opt.w_pos * dp(i);
      r[3 + i] = opt.w_rot * dr(i);
    }
    r[6] = opt.w_manip > 0.0 ? opt.w_manip * (opt.manip_ref - pks::manipulability<7>(J)) : 0.0;
    return std::isfinite(r[0] + r[1] + r[2] + r[3] + r[4] + r[5] + r[6]);
  }
};

// w_smooth (q - q_ref), continuous joints wrapped: linear, so its Jacobian is w_smooth I.
class SmoothResidual final : public ceres::SizedCostFunction<7, 7> {
 public:
  SmoothResidual(const Vec7& ref, double w, const pks::JointType* types)
      : ref_(ref), w_(w), types_(types) {}
  bool Evaluate(double const* const* x, double* r, double** jac) const override {
    for (int j = 0; j < 7; ++j) r[j] = w_ * pks::joint_difference(x[0][j], ref_(j), types_[j]);
    if (jac != nullptr && jac[0] != nullptr)
      for (int i = 0; i < 49; ++i) jac[0][i] = (i / 7 == i % 7) ? w_ : 0.0;
    return true;
  }

 private:
  Vec7 ref_;
  double w_;
  const pks::JointType* types_;
};

}  // namespace

IkResult solve_ik(const pks::RobotModel& robot, const pks::Pose& target, const Vec7& q_seed,
                  const Vec7& q_ref, const IkOptions& opt) {
  double x[7];
  for (int j = 0; j < 7; ++j) {
    x[j] = q_seed(j);
    if (robot.joint_types[j] != pks::JointType::kContinuous)
      x[j] = std::fmin(robot.upper[j], std::fmax(robot.lower[j], x[j]));
  }
  ceres::Problem::Options po;
  ceres::Problem problem(po);
  problem.AddResidualBlock(
      new ceres::NumericDiffCostFunction<PoseResidual, ceres::CENTRAL, 7, 7>(
          new PoseResidual{&robot, target, opt}),
      nullptr, x);
  if (opt.w_smooth > 0.0)
    problem.AddResidualBlock(new SmoothResidual(q_ref, opt.w_smooth, robot.joint_types), nullptr, x);
  for (int j = 0; j < 7; ++j) {
    if (robot.joint_types[j] == pks::JointType::kContinuous) continue;
    problem.SetParameterLowerBound(x, j, robot.lower[j]);
    problem.SetParameterUpperBound(x, j, robot.upper[j]);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = opt.max_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  IkResult res;
  for (int j = 0; j < 7; ++j)
    res.q(j) = robot.joint_types[j] == pks::JointType::kContinuous ? pks::wrap_angle(x[j]) : x[j];
  pks::Pose pose;
  pks::Jacobian<7> J;
  forward(robot, res.q.data(), &pose, &J);
  res.error = pks::pose_distance(pose, target);
  res.iterations = static_cast<int>(summary.iterations.size());
  return res;
}

Reachability check_reachable(const pks::RobotModel& robot, const std::string& name,
                             const pks::Pose& target, const Vec7& q_first, int starts,
                             std::uint64_t seed) {
  pks::Rng rng(seed);
  Reachability r;
  r.name = name;
  r.error = HUGE_VAL;
  IkOptions opt;
  for (int s = 0; s < starts; ++s) {
    Vec7 q0 = q_first;
    if (s > 0)
      for (int j = 0; j < 7; ++j)
        q0(j) = robot.joint_types[j] == pks::JointType::kContinuous
                    ? rng.uniform(-pks::kPi, pks::kPi)
                    : rng.uniform(robot.lower[j], robot.upper[j]);
    const IkResult ik = solve_ik(robot, target, q0, q0, opt);
    ++r.starts;
    if (ik.error < r.error) {
      r.error = ik.error;
      r.q = ik.q;
    }
    if (r.error < 1e-10) break;
  }
  return r;
}

}  // namespace pks_study
