// Kinematic math the controllers need: fixed-size, allocation-free, every cost stated.
//
// N is the number of joints (a compile-time constant); everything works on Eigen fixed-size
// types. Layouts follow robot_model.hpp (column-major Jacobian, rows linear then angular).
#pragma once

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "pks/robot_model.hpp"

namespace pks {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Quat = Eigen::Quaternion<double>;
template <int N> using VecN = Eigen::Matrix<double, N, 1>;
template <int N> using Jacobian = Eigen::Matrix<double, 6, N>;
template <int N> using JacobianPinv = Eigen::Matrix<double, N, 6>;

// Pi and 2 pi as the core uses them (no M_PI: that is POSIX, not C++).
constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 6.28318530717958647692;

// The minimum-norm right inverse of a 6xN Jacobian through a 6x6 Cholesky factorization of
// A = J J^T + lambda^2 I, without ever forming J^+ unless asked for:
//   solve(u)           = J^T A^-1 u                      (eq. 1, or damped least squares)
//   project_nullspace  = z - J^T A^-1 J z                (the (I - J^+ J) z of eq. 2)
//   manipulability     = sqrt(det(J J^T))                (Yoshikawa; the undamped A)
// Cost: factor() 6*6*N (the J J^T product) + 6^3/3 (Cholesky) flops; solve() 6*N + 6^2;
// project_nullspace() 2*6*N + 6^2, far cheaper than forming the NxN projector (N*N*6).
// Lifetime: holds a copy of J; valid until the next factor().
template <int N>
class PseudoInverse {
 public:
  // Factors J J^T + damping2 * I. Returns false when that matrix is not numerically positive
  // definite (a singular J with damping2 = 0); the other calls then must not be used.
  bool factor(const Jacobian<N>& J, double damping2 = 0.0) {
    J_ = J;
    Mat6 A = J * J.transpose();
    A.diagonal().array() += damping2;
    llt_.compute(A);
    damping2_ = damping2;
    ok_ = llt_.info() == Eigen::Success && llt_.matrixLLT().diagonal().minCoeff() > 0.0;
    return ok_;
  }
  bool ok() const { return ok_; }
  double damping2() const { return damping2_; }
  const Jacobian<N>& jacobian() const { return J_; }

  // J^T (J J^T + lambda^2 I)^-1 u.
  VecN<N> solve(const Vec6& u) const {
    Vec6 y = llt_.solve(u);
    return J_.transpose() * y;
  }

  // z - J^T (J J^T + lambda^2 I)^-1 J z. With damping2 = 0 this is the exact projection onto the
  // nullspace of J: J * result == 0 up to rounding.
  VecN<N> project_nullspace(const VecN<N>& z) const {
    Vec6 Jz = J_ * z;
    return z - J_.transpose() * llt_.solve(Jz);
  }

  // z + J^T A^-1 (u - J z): eq. 10's J^+ u + (I - J^+ J) z with one solve instead of two (the
  // same algebra, damped or not). Cost 2*6*N + 6^2.
  VecN<N> solve_with_nullspace(const Vec6& u, const VecN<N>& z) const {
    const Vec6 r = u - J_ * z;
    return z + J_.transpose() * llt_.solve(r);
  }

  // The explicit N x 6 right inverse (six single right-hand-side solves: Eigen's matrix-RHS
  // solve path references malloc). Cost 6 * (6^2 + 6*N).
  JacobianPinv<N> matrix() const {
    JacobianPinv<N> P;
    for (int c = 0; c < 6; ++c) {  // bound: 6 columns
      Vec6 e = Vec6::Unit(c);
      P.col(c) = J_.transpose() * llt_.solve(e);
    }
    return P;
  }

  // sqrt(det(J J^T + damping2 I)) = product of the Cholesky factor's diagonal. Cost 6.
  double manipulability() const {
    if (!ok_) return 0.0;
    return llt_.matrixLLT().diagonal().prod();
  }

 private:
  Jacobian<N> J_ = Jacobian<N>::Zero();
  Eigen::LLT<Mat6> llt_;
  double damping2_ = 0.0;
  bool ok_ = false;
};

// Yoshikawa manipulability sqrt(det(J J^T)); 0 when J J^T is not positive definite. Cost as
// PseudoInverse::factor.
template <int N>
double manipulability(const Jacobian<N>& J) {
  PseudoInverse<N> P;
  P.factor(J, 0.0);
  return P.manipulability();
}

// Partial derivative of the geometric Jacobian with respect to joint j, from J alone.
// For a revolute joint i the column is [z_i x (p - o_i); z_i]; for a prismatic one [z_i; 0].
// Differentiating (z_j is joint j's axis in the root frame, the angular part of column j):
//   revolute j, i >= j:  dJv_i = z_j x Jv_i,  dJw_i = z_j x Jw_i
//   revolute j, i <  j:  dJv_i = Jw_i x Jv_j  (the tip moves, o_i and z_i do not), dJw_i = 0
//   prismatic j: only columns i < j of revolute joints change: dJv_i = Jw_i x Jv_j
// (for a prismatic joint Jw = 0, so the formulas reduce correctly with these cases).
// Cost: N cross products (~ 18 N flops).
template <int N>
Jacobian<N> jacobian_derivative(const Jacobian<N>& J, const JointType* types, int j) {
  Jacobian<N> dJ = Jacobian<N>::Zero();
  const Vec3 zj = J.template block<3, 1>(3, j);
  const Vec3 vj = J.template block<3, 1>(0, j);
  const bool j_prismatic = types[j] == JointType::kPrismatic;
  for (int i = 0; i < N; ++i) {  // bound: N columns
    const Vec3 vi = J.template block<3, 1>(0, i);
    const Vec3 wi = J.template block<3, 1>(3, i);
    if (i >= j && !j_prismatic) {
      dJ.template block<3, 1>(0, i) = zj.cross(vi);
      dJ.template block<3, 1>(3, i) = zj.cross(wi);
    } else if (i < j) {
      dJ.template block<3, 1>(0, i) = wi.cross(vj);
    }
  }
  return dJ;
}

// Analytic gradient of Yoshikawa's manipulability m = sqrt(det(J J^T)):
//   dm/dq_j = m * trace(J^+ dJ/dq_j),  J^+ = J^T (J J^T)^-1
// (from d det(A) = det(A) tr(A^-1 dA) with A = J J^T). Returns the zero vector where m = 0.
// Cost: one factor(), one matrix(), N jacobian_derivative()s and N traces: ~ 36 N^2 + 40 N flops.
template <int N>
VecN<N> manipulability_gradient(const Jacobian<N>& J, const JointType* types,
                                double* m_out = nullptr) {
  PseudoInverse<N> P;
  VecN<N> g = VecN<N>::Zero();
  const bool ok = P.factor(J, 0.0);
  const double m = ok ? P.manipulability() : 0.0;
  if (m_out) *m_out = m;
  if (!ok || !(m > 0.0)) return g;
  const JacobianPinv<N> Jp = P.matrix();
  for (int j = 0; j < N; ++j) {  // bound: N joints
    const Jacobian<N> dJ = jacobian_derivative<N>(J, types, j);
    g(j) = m * (Jp.transpose().cwiseProduct(dJ)).sum();  // tr(Jp dJ) = sum(Jp^T .* dJ)
  }
  return g;
}

// Wraps an angle to [-pi, pi]. Identity inside one turn; within a few ulp of std::remainder
// for |x| < 1e6 rad (cheaper: no libm call on the common path).
double wrap_angle(double x);

// a - b for two joint values; for continuous joints the shortest signed difference in
// [-pi, pi] (correct for negative differences too: -6.0 rad gives +0.283, not 12.28).
double joint_difference(double a, double b, JointType type);

// Geodesic angle between two unit quaternions, in [0, pi]: 2 atan2(|v|, |w|) of q1^-1 q2,
// accurate near 0 where 2 acos(|<q1,q2>|) loses half its digits.
double quaternion_angle(const Quat& a, const Quat& b);

// Pose distance of the paper's eq. 22: 2.67 * (linear metres) + 1.0 * (geodesic radians).
constexpr double kPoseDistanceLinearWeight = 2.67;
constexpr double kPoseDistanceAngularWeight = 1.0;
double pose_distance(const Vec3& p1, const Quat& r1, const Vec3& p2, const Quat& r2);

// Quaternion of a rotation matrix with w >= 0 (the sign convention pks-robot-check prints).
Quat quaternion_from_rotation(const Mat3& R);

}  // namespace pks
