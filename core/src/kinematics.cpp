// SPDX-License-Identifier: MIT
#include "pks/kinematics.hpp"

#include <cmath>

#include "pks/math.hpp"

namespace pks {

double quaternion_angle(const Quat& a, const Quat& b) {
  const Quat d = a.conjugate() * b;
  const double v = d.vec().norm();
  const double w = std::fabs(d.w());
  return 2.0 * math::atan2(v, w);
}

double pose_distance(const Vec3& p1, const Quat& r1, const Vec3& p2, const Quat& r2) {
  return kPoseDistanceLinearWeight * (p1 - p2).norm() +
         kPoseDistanceAngularWeight * quaternion_angle(r1, r2);
}

Quat quaternion_from_rotation(const Mat3& R) {
  Quat q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

}  // namespace pks
