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

// Rotation matrix E of the rotation vector w (axis * angle), Rodrigues' formula, column-major:
// I + a K + (b K) K with K = [w]x, a = sin(th)/th and b = (1 - cos(th))/th^2 (by series near 0).
// The one definition for a double (rotation_exp(Vec3) below, Eigen's bits: b * (K * K) as Eigen
// evaluates it, (b K) K, the sums of its fixed-size products by halves) and for lanes (the
// rollout lanes' reward). Both sides of the series test are computed (a double's select is a
// branch after them): the series side is rare and its discarded quotients harmless.
// Cost: one sqrt, one sin/cos pair, ~50 flops.
template <class T>
inline void rotation_exp(const T* w, T* E) {
  const T th2 = lanes::sum3(w[0] * w[0], w[1] * w[1], w[2] * w[2]);
  const auto tiny = th2 < 1e-12;
  const T th = lanes::vsqrt(th2);
  T sn, cs;
  lanes::vsincos(th, &sn, &cs);
  const T a = lanes::select(tiny, 1.0 - th2 / 6.0, sn / th);
  const T b = lanes::select(tiny, 0.5 - th2 / 24.0, (1.0 - cs) / th2);
  const T K[9] = {T{}, w[2], -w[1], -w[2], T{}, w[0], w[1], -w[0], T{}};
#pragma GCC unroll 3
  for (int c = 0; c < 3; ++c) {  // bound: 3 columns
#pragma GCC unroll 3
    for (int r = 0; r < 3; ++r) {  // bound: 3 rows
      const T kk = lanes::sum3((b * K[r]) * K[3 * c], (b * K[3 + r]) * K[3 * c + 1],
                               (b * K[6 + r]) * K[3 * c + 2]);
      E[3 * c + r] = ((r == c ? 1.0 : 0.0) + a * K[3 * c + r]) + kk;
    }
  }
}
inline Mat3 rotation_exp(const Vec3& w) {
  Mat3 E;
  rotation_exp<double>(w.data(), E.data());
  return E;
}

// Rotation vector of R (the inverse of rotation_exp), angle in [0, pi]. Accurate near 0 and
// near pi (where the skew part vanishes and the axis comes from the symmetric part).
// The near-pi case, R = 2 a a^T - I + O(pi - th): the axis from the largest diagonal entry,
// times th (the angle rotation_log computed). Scalar only: it is rare, and the lanes run it for
// the lanes that need it.
inline Vec3 rotation_log_near_pi(const Mat3& R, double th) {
  int i = 0;
  if (R(1, 1) > R(i, i)) i = 1;
  if (R(2, 2) > R(i, i)) i = 2;
  Vec3 a = 0.5 * (R.col(i) + Mat3::Identity().col(i));
  a /= std::sqrt(0.5 * (1.0 + R(i, i)));
  a.normalize();
  return th * a;
}
// The one definition for a double (rotation_log(Mat3) below, Eigen's bits: s.norm() and
// trace() summed by halves) and for lanes (the rollout lanes' goal model); R column-major.
// Both sides of the series test are computed (a double's select is a branch after them; the
// quotient of the discarded side is harmless), then the near-pi lanes are overwritten.
// Cost: one sqrt, one atan2, one division, ~15 flops.
template <class T>
inline void rotation_log(const T* R, T* w) {
  const T s[3] = {R[5] - R[7], R[6] - R[2], R[1] - R[3]};  // 2 sin(th) axis
  const T sn = 0.5 * lanes::vsqrt(lanes::sum3(s[0] * s[0], s[1] * s[1], s[2] * s[2]));
  const T cs = 0.5 * (lanes::sum3(R[0], R[4], R[8]) - 1.0);
  const T th = lanes::vatan2(sn, cs);
  const auto small = sn < 1e-12;  // th ~ sn: the first-order series
  const T f = th / (2.0 * sn);
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) w[i] = lanes::select(small, 0.5 * s[i], f * s[i]);  // bound: 3
  const auto near_pi = decltype(small)((sn < 1e-9) & (cs < 0.0));
  if (lanes::any(near_pi)) {
    for (int l = 0; l < lanes::width<T>(); ++l) {  // bound: kLanes
      if (!lanes::lane_set(near_pi, l)) continue;
      Mat3 Rl;
      for (int i = 0; i < 9; ++i) Rl.data()[i] = lanes::lane(R[i], l);  // bound: 9
      const Vec3 wl = rotation_log_near_pi(Rl, lanes::lane(th, l));
      for (int i = 0; i < 3; ++i) lanes::set_lane(&w[i], l, wl(i));  // bound: 3
    }
  }
}
inline Vec3 rotation_log(const Mat3& R) {
  Vec3 w;
  rotation_log<double>(R.data(), w.data());
  return w;
}

// Geodesic angle between two rotations, in [0, pi], from the relative rotation's trace and
// skew part (atan2 keeps its digits near 0 and near pi): M = A^T B. A and B column-major; T a
// double (Eigen's bits: the sums of A.transpose() * B, s.norm() and trace() by halves) or a
// lanes::V (the rollout and PrediKCT lanes' reward), one definition. Cost: 27 multiplies, one
// sqrt, one atan2.
template <class T>
inline T rotation_angle(const T* A, const T* B) {
  T M[9];
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r) {  // bound: 3
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c) {  // bound: 3
      M[3 * c + r] = lanes::sum3(A[3 * r] * B[3 * c], A[3 * r + 1] * B[3 * c + 1],
                                 A[3 * r + 2] * B[3 * c + 2]);
    }
  }
  const T s0 = M[5] - M[7], s1 = M[6] - M[2], s2 = M[1] - M[3];
  return lanes::vatan2(0.5 * lanes::vsqrt(lanes::sum3(s0 * s0, s1 * s1, s2 * s2)),
                       0.5 * (lanes::sum3(M[0], M[4], M[8]) - 1.0));
}
inline double rotation_angle(const Mat3& A, const Mat3& B) {
  return rotation_angle<double>(A.data(), B.data());
}

// The pose reached by applying the twist u (root-frame vx vy vz wx wy wz) for dt seconds to
// the pose (p, R): p + dt v, exp(dt w) R, into (ip, iR). This is the "ideal pose" of eq. 14 and
// of the Local Error. T a double or a lanes::V; R and iR column-major.
template <class T>
inline void apply_twist(const T* p, const T* R, const T* u, double dt, T* ip, T* iR) {
  T w[3], E[9];
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {  // bound: 3
    ip[i] = p[i] + dt * u[i];
    w[i] = dt * u[3 + i];
  }
  rotation_exp<T>(w, E);
#pragma GCC unroll 3
  for (int c = 0; c < 3; ++c) {  // bound: 3 columns
#pragma GCC unroll 3
    for (int r = 0; r < 3; ++r) {  // bound: 3 rows (E R as mat3_times: Eigen's bits)
      iR[3 * c + r] = lanes::sum3(E[r] * R[3 * c], E[3 + r] * R[3 * c + 1], E[6 + r] * R[3 * c + 2]);
    }
  }
}
inline Pose apply_twist(const Pose& from, const Vec6& u, double dt) {
  Pose out;
  apply_twist<double>(from.p.data(), from.R.data(), u.data(), dt, out.p.data(), out.R.data());
  return out;
}

// The distance of eq. 14 and of the goal model (eq. 18): |dp|^2 + theta^2, the squared form the
// authors' code uses in both places. T a double or a lanes::V, one definition (the scalar
// reward and goal model, the rollout and PrediKCT lanes); R column-major.
template <class T>
inline T pose_sq_distance(const T* pa, const T* Ra, const T* pb, const T* Rb) {
  const T th = rotation_angle<T>(Ra, Rb);
  const T dp0 = pa[0] - pb[0], dp1 = pa[1] - pb[1], dp2 = pa[2] - pb[2];
  return lanes::sum3(dp0 * dp0, dp1 * dp1, dp2 * dp2) + th * th;
}
inline double pose_sq_distance(const Pose& a, const Vec3& b_p, const Mat3& b_R) {
  return pose_sq_distance<double>(a.p.data(), a.R.data(), b_p.data(), b_R.data());
}
inline double pose_sq_distance(const Pose& a, const Pose& b) { return pose_sq_distance(a, b.p, b.R); }

// Eq. 22, for the study's metrics: 2.67 * metres + radians.
inline double pose_distance(const Pose& a, const Pose& b) {
  return kPoseDistanceLinearWeight * (a.p - b.p).norm() +
         kPoseDistanceAngularWeight * rotation_angle(a.R, b.R);
}

// A twist pointing from `from` to `to`: [to.p - from.p; log(to.R from.R^T)]. Poses read as
// stored state through lanes::at<T> (a double's Pose, or lanes kept [entry][lane]): the one
// definition for a double (twist_toward(Pose, Pose) below, Eigen's bits for the product) and for
// the rollout lanes' goal model. Cost: 27 multiplies and one rotation_log.
template <class T>
inline void twist_toward(const double* from_p, const double* from_R, const double* to_p,
                         const double* to_R, T* u) {
  T M[9];
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r) {  // bound: 3
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c) {  // bound: 3 (M(r, c) = sum_k to_R(r, k) from_R(c, k))
      M[3 * c + r] = lanes::sum3(lanes::at<T>(to_R, r) * lanes::at<T>(from_R, c),
                                 lanes::at<T>(to_R, 3 + r) * lanes::at<T>(from_R, 3 + c),
                                 lanes::at<T>(to_R, 6 + r) * lanes::at<T>(from_R, 6 + c));
    }
  }
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) u[i] = lanes::at<T>(to_p, i) - lanes::at<T>(from_p, i);  // bound: 3
  rotation_log<T>(M, u + 3);
}
inline Vec6 twist_toward(const Pose& from, const Pose& to) {
  Vec6 u;
  twist_toward<double>(from.p.data(), from.R.data(), to.p.data(), to.R.data(), u.data());
  return u;
}

}  // namespace pks
