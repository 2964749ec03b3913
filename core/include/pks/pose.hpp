// SPDX-License-Identifier: MIT
// End-effector poses as the controllers use them: position and rotation matrix in the root
// frame, and the few operations on them that the reward and the operator models need.
#pragma once

#include <cmath>

#include "pks/kinematics.hpp"
#include "pks/math.hpp"

namespace pks {

struct Pose {
  Vec3 p = Vec3::Zero();
  Mat3 R = Mat3::Identity();
};

// Rotation matrix of the rotation vector w (axis * angle), Rodrigues' formula. Cost: one
// sqrt, one sin/cos pair, ~30 flops.
inline Mat3 rotation_exp(const Vec3& w) {
  const double th2 = w.squaredNorm();
  Mat3 K;
  K << 0.0, -w(2), w(1), w(2), 0.0, -w(0), -w(1), w(0), 0.0;
  double a, b;  // sin(th)/th and (1 - cos(th))/th^2, by series near 0
  if (th2 < 1e-12) {
    a = 1.0 - th2 / 6.0;
    b = 0.5 - th2 / 24.0;
  } else {
    const double th = std::sqrt(th2);
    double sn, cs;
    math::sincos(th, &sn, &cs);
    a = sn / th;
    b = (1.0 - cs) / th2;
  }
  // b * (K * K) as Eigen evaluates it, (b K) K (ProductEvaluators.h rewrites "scalar * (A * B)"
  // so): the same bits, the product written out.
  const Mat3 bK = b * K;
  const Mat3 bK2 = mat3_times(bK, K);
  return Mat3::Identity() + a * K + bK2;
}

// Rotation vector of R (the inverse of rotation_exp), angle in [0, pi]. Accurate near 0 and
// near pi (where the skew part vanishes and the axis comes from the symmetric part).
inline Vec3 rotation_log(const Mat3& R) {
  const Vec3 s(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));  // 2 sin(th) axis
  const double sn = 0.5 * s.norm();
  const double cs = 0.5 * (R.trace() - 1.0);
  const double th = math::atan2(sn, cs);
  if (sn < 1e-9 && cs < 0.0) {
    // Near pi: R = 2 a a^T - I + O(pi - th). Take the axis from the largest diagonal entry.
    int i = 0;
    if (R(1, 1) > R(i, i)) i = 1;
    if (R(2, 2) > R(i, i)) i = 2;
    Vec3 a = 0.5 * (R.col(i) + Mat3::Identity().col(i));
    a /= std::sqrt(0.5 * (1.0 + R(i, i)));
    a.normalize();
    return th * a;
  }
  if (sn < 1e-12) return 0.5 * s;  // th ~ sn: the first-order series
  return (th / (2.0 * sn)) * s;
}

// Geodesic angle between two rotations, in [0, pi], from the relative rotation's trace and
// skew part (atan2 keeps its digits near 0 and near pi).
inline double rotation_angle(const Mat3& A, const Mat3& B) {
  const Mat3 M = A.transpose() * B;
  const Vec3 s(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
  return math::atan2(0.5 * s.norm(), 0.5 * (M.trace() - 1.0));
}

// The pose reached by applying the twist u (root-frame vx vy vz wx wy wz) for dt seconds to
// `from`: p + dt v, exp(dt w) R. This is the "ideal pose" of eq. 14 and of the Local Error.
inline Pose apply_twist(const Pose& from, const Vec6& u, double dt) {
  Pose out;
  out.p = from.p + dt * u.template head<3>();
  out.R = mat3_times(rotation_exp(dt * u.template tail<3>()), from.R);  // (Eigen's bits)
  return out;
}

// The distance of eq. 14 and of the goal model (eq. 18): |dp|^2 + theta^2, the squared form the
// authors' code uses in both places.
inline double pose_sq_distance(const Pose& a, const Vec3& b_p, const Mat3& b_R) {
  const double th = rotation_angle(a.R, b_R);
  return (a.p - b_p).squaredNorm() + th * th;
}
inline double pose_sq_distance(const Pose& a, const Pose& b) { return pose_sq_distance(a, b.p, b.R); }

// Eq. 22, for the study's metrics: 2.67 * metres + radians.
inline double pose_distance(const Pose& a, const Pose& b) {
  return kPoseDistanceLinearWeight * (a.p - b.p).norm() +
         kPoseDistanceAngularWeight * rotation_angle(a.R, b.R);
}

// A twist pointing from `from` to `to`: [to.p - from.p; log(to.R from.R^T)].
inline Vec6 twist_toward(const Pose& from, const Pose& to) {
  Vec6 u;
  u.template head<3>() = to.p - from.p;
  u.template tail<3>() = rotation_log(to.R * from.R.transpose());
  return u;
}

}  // namespace pks
