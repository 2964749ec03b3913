// SPDX-License-Identifier: MIT
// The golden fixture: sample_bags_baseline.bag was recorded with the minimum-norm controller
// qdot = J^+ u (tip wrist_roll_link, undamped; ../shared/notes/original-implementation.md), so the
// recorded joint_velocity_command must equal J^+ u computed from our generated Fetch kinematics
// and our pseudoinverse, up to the recording's 3-decimal rounding. This ties the real robot's
// controller to robots/generated and core/ with no reference code in between.
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "pks/kinematics.hpp"
#include "pks_robots/fetch_gripper.hpp"
#include "pks_robots/fetch_wrist.hpp"
#include "pks_tools/rosbag.hpp"

#include "pks_cmocka.h"  // last: see the header

namespace rb = pks_tools::rosbag;

namespace {

const std::string kDir = std::string(PKS_SHARED_DIR) + "/data/fetch-teleop/";

struct Fit {
  std::size_t messages = 0;
  double max_err = 0.0;       // max over messages and joints of |J^+ u - recorded|, rad/s
  std::size_t worst = 0;      // message index of max_err
  double worst_sigma = 0.0;   // smallest singular value of J there
  double min_sigma = 1e300;   // over the recording
  std::size_t min_sigma_at = 0;
  double err_at_min_sigma = 0.0;
  double sum_err = 0.0;       // of the per-message max, for the mean
  std::size_t over_1mm = 0;   // messages whose error exceeds 0.001 rad/s
  std::size_t factor_failures = 0;
  std::size_t zero_twist = 0, zero_cmd = 0, nonzero_null = 0;
  std::array<double, 7> max_abs_cmd{};
  double peak_cmd = 0.0;      // largest |recorded command| of any joint
  std::size_t peak_at = 0;
  int peak_joint = 0;
  double peak_sigma = 0.0;
  std::size_t above_urdf_limit = 0;  // messages with some |command| above the URDF velocity
};

using JacobianFn = void (*)(const double*, double*);

double sigma_min(const pks::Jacobian<7>& J) {
  Eigen::JacobiSVD<pks::Jacobian<7>> svd(J);
  return svd.singularValues()(5);
}

Fit fit(const std::vector<rb::TeleopSample>& s, JacobianFn jacobian) {
  Fit f;
  f.messages = s.size();
  for (std::size_t i = 0; i < s.size(); ++i) {
    double Jraw[6 * 7];
    jacobian(s[i].q.data(), Jraw);
    const pks::Jacobian<7> J = Eigen::Map<const pks::Jacobian<7>>(Jraw);
    pks::PseudoInverse<7> P;
    if (!P.factor(J, 0.0)) {
      ++f.factor_failures;
      continue;
    }
    const pks::Vec6 u = Eigen::Map<const pks::Vec6>(s[i].twist.data());
    const pks::VecN<7> qd = P.solve(u);
    double e = 0.0;
    bool zero_cmd = true, zero_null = true;
    for (int j = 0; j < 7; ++j) {
      e = std::max(e, std::fabs(qd(j) - s[i].qdot_cmd[j]));
      f.max_abs_cmd[j] = std::max(f.max_abs_cmd[j], std::fabs(s[i].qdot_cmd[j]));
      zero_cmd = zero_cmd && s[i].qdot_cmd[j] == 0.0;
      zero_null = zero_null && s[i].null_vector[j] == 0.0;
    }
    const double sig = sigma_min(J);
    bool above = false;
    for (int j = 0; j < 7; ++j) {
      const double c = std::fabs(s[i].qdot_cmd[j]);
      above = above || c > pks::robots::fetch_wrist::kModel.velocity[j];
      if (c > f.peak_cmd) {
        f.peak_cmd = c;
        f.peak_at = i;
        f.peak_joint = j;
        f.peak_sigma = sig;
      }
    }
    f.above_urdf_limit += above;
    f.zero_cmd += zero_cmd;
    f.nonzero_null += !zero_null;
    f.zero_twist += u.isZero(0.0);
    if (sig < f.min_sigma) {
      f.min_sigma = sig;
      f.min_sigma_at = i;
      f.err_at_min_sigma = e;
    }
    if (e > f.max_err) {
      f.max_err = e;
      f.worst = i;
      f.worst_sigma = sig;
    }
    f.sum_err += e;
    f.over_1mm += e > 0.001;
  }
  return f;
}

pks::VecN<7> min_norm(const double* q, const pks::Vec6& u) {
  double Jraw[6 * 7];
  pks::robots::fetch_wrist::jacobian(q, Jraw);
  pks::PseudoInverse<7> P;
  P.factor(Eigen::Map<const pks::Jacobian<7>>(Jraw), 0.0);
  return P.solve(u);
}

// Largest ratio, over messages and joints, of |J^+ u - recorded| to a first-order bound of what
// the recording's 3-decimal rounding (+-0.0005 on each of q, u and the command) can cause:
//   0.0005 * (1 + sum_k |dq'_i/du_k| + sum_m |dq'_i/dq_m|),
// dq'/du = J^+ exactly, dq'/dq by central differences. Below 1 means rounding explains it all.
double rounding_ratio(const std::vector<rb::TeleopSample>& s) {
  constexpr double kHalfUlp = 0.0005;
  constexpr double kStep = 1e-6;
  double worst = 0.0;
  for (const rb::TeleopSample& m : s) {
    const pks::Vec6 u = Eigen::Map<const pks::Vec6>(m.twist.data());
    const pks::VecN<7> qd = min_norm(m.q.data(), u);
    pks::VecN<7> bound = pks::VecN<7>::Constant(1.0);
    for (int k = 0; k < 6; ++k) bound += min_norm(m.q.data(), pks::Vec6::Unit(k)).cwiseAbs();
    for (int j = 0; j < 7; ++j) {
      std::array<double, 7> qp = m.q, qm = m.q;
      qp[j] += kStep;
      qm[j] -= kStep;
      bound += ((min_norm(qp.data(), u) - min_norm(qm.data(), u)) / (2.0 * kStep)).cwiseAbs();
    }
    for (int i = 0; i < 7; ++i) {
      worst = std::max(worst, std::fabs(qd(i) - m.qdot_cmd[i]) / (kHalfUlp * bound(i)));
    }
  }
  return worst;
}

void print_fit(const char* label, const Fit& f) {
  std::printf("%s: %zu messages, max |J^+ u - recorded| = %.5f rad/s (message %zu, sigma_min %.4f),"
              " mean per-message max %.5f, %zu above 0.001\n",
              label, f.messages, f.max_err, f.worst, f.worst_sigma,
              f.messages ? f.sum_err / static_cast<double>(f.messages) : 0.0, f.over_1mm);
  std::printf("%s: smallest sigma_min %.5f at message %zu (error there %.5f); zero twists %zu, "
              "zero commands %zu, non-zero null vectors %zu, factor failures %zu\n",
              label, f.min_sigma, f.min_sigma_at, f.err_at_min_sigma, f.zero_twist, f.zero_cmd,
              f.nonzero_null, f.factor_failures);
  std::printf("%s: max |recorded command| per joint:", label);
  for (double x : f.max_abs_cmd) std::printf(" %.3f", x);
  std::printf(" rad/s; peak %.3f rad/s (joint %s, message %zu, sigma_min %.4f); %zu messages "
              "above a URDF velocity limit\n",
              f.peak_cmd, pks::robots::fetch_wrist::kModel.joint_names[f.peak_joint], f.peak_at,
              f.peak_sigma, f.above_urdf_limit);
}

}  // namespace

static void test_sample_baseline_is_min_norm(void** state) {
  (void)state;
  const std::vector<rb::TeleopSample> s = rb::read_fetch_teleop(kDir + "sample_bags_baseline.bag");
  assert_int_equal(s.size(), 320);
  const Fit f = fit(s, &pks::robots::fetch_wrist::jacobian);
  print_fit("sample_bags_baseline (fetch_wrist)", f);
  assert_int_equal(f.factor_failures, 0);
  assert_true(f.max_err <= 0.003);
  // The baseline has no nullspace term, every message carries a non-zero twist, and no recorded
  // command sits at or beyond a URDF velocity limit: nothing was zeroed or clamped.
  assert_int_equal(f.nonzero_null, 0);
  assert_int_equal(f.zero_twist, 0);
  assert_int_equal(f.zero_cmd, 0);
  const pks::RobotModel& m = pks::robots::fetch_wrist::kModel;
  assert_int_equal(m.dof, 7);
  for (int j = 0; j < 7; ++j) assert_true(f.max_abs_cmd[j] < m.velocity[j]);
  assert_int_equal(f.above_urdf_limit, 0);
  // Sharper than the one bound: each message's error is within what its own rounding allows.
  const double ratio = rounding_ratio(s);
  std::printf("sample_bags_baseline: worst error / first-order rounding bound = %.3f\n", ratio);
  assert_true(ratio < 1.0);
}

static void test_wrong_tip_is_detected(void** state) {
  (void)state;
  // The fixture discriminates: the gripper tip (0.166 m further out) does not fit. Only the 160
  // messages with an angular twist can tell: for a purely linear twist both tips' constraint
  // sets J q' = u coincide (J_gripper = [I -[r]x; 0 I] J_wrist), and so do the minimum-norm
  // solutions.
  const std::vector<rb::TeleopSample> s = rb::read_fetch_teleop(kDir + "sample_bags_baseline.bag");
  const Fit f = fit(s, &pks::robots::fetch_gripper::jacobian);
  print_fit("sample_bags_baseline (fetch_gripper, control)", f);
  assert_true(f.max_err > 0.03);
}

// The long recording does NOT meet the 0.003 rad/s bound, so it is measured and its known
// features are asserted instead (docs/recordings.md has the numbers):
//  - near the elbow singularity (sigma_min down to 1e-4 in its last seconds) J^+ u is so
//    sensitive that the 3-decimal rounding of q and u alone moves it by rad/s;
//  - even at well-conditioned poses (sigma_min 0.15, messages 704-965) a stretch of pure-rotation
//    commands misses by up to 0.0068 rad/s, about 3 times a first-order bound of the rounding,
//    with the best fit at the logged q (not a neighbour's), so it is not a timing skew; the
//    residual J q'_rec - u is angular, which suggests a small difference between our URDF and the
//    robot's (calibrated) model there;
//  - the recorded controller did not clamp: commands reach 7.8 rad/s (URDF limit 1.521 rad/s at
//    the elbow), the undamped-pseudoinverse defect listed in notes/original-implementation.md.
static void test_connor_baseline(void** state) {
  (void)state;
  const std::vector<rb::TeleopSample> s =
      rb::read_fetch_teleop(kDir + "demo_bags_connor_baseline_1.bag");
  assert_int_equal(s.size(), 3410);
  const Fit f = fit(s, &pks::robots::fetch_wrist::jacobian);
  print_fit("demo_bags_connor_baseline_1 (fetch_wrist)", f);
  std::printf("demo_bags_connor_baseline_1: worst error / first-order rounding bound = %.3f\n",
              rounding_ratio(s));
  assert_int_equal(f.factor_failures, 0);
  assert_int_equal(f.nonzero_null, 0);
  assert_int_equal(f.zero_twist, 0);
  assert_true(f.max_err > 0.003);  // if this ever fits, the comment above is wrong: look again
  assert_true(f.min_sigma < 0.005);
  assert_true(f.peak_cmd > 7.0);
  assert_string_equal(pks::robots::fetch_wrist::kModel.joint_names[f.peak_joint], "elbow_flex_joint");
  assert_true(f.peak_sigma < 0.005);
  assert_true(f.above_urdf_limit > 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sample_baseline_is_min_norm),
      cmocka_unit_test(test_wrong_tip_is_detected),
      cmocka_unit_test(test_connor_baseline),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
