#include "pks/kinematics.hpp"

#include <cmath>

namespace pks {

double wrap_angle(double x) {
  // Joint values are almost always within one turn: skip the division then. Otherwise
  // subtract the nearest multiple of 2 pi. For |x| below ~1e6 rad the result is within a few
  // ulp of the exact remainder (tests/core/test_core_math.cpp checks it against std::remainder).
  if (x >= -kPi && x <= kPi) return x;
  const double k = std::floor(x * (1.0 / kTwoPi) + 0.5);
  double r = x - k * kTwoPi;
  if (r > kPi) r -= kTwoPi;
  if (r < -kPi) r += kTwoPi;
  return r;
}

double joint_difference(double a, double b, JointType type) {
  const double d = a - b;
  return type == JointType::kContinuous ? wrap_angle(d) : d;
}

double quaternion_angle(const Quat& a, const Quat& b) {
  const Quat d = a.conjugate() * b;
  const double v = d.vec().norm();
  const double w = std::fabs(d.w());
  return 2.0 * std::atan2(v, w);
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
