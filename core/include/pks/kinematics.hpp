// SPDX-License-Identifier: MIT
// Kinematic math the controllers need: fixed-size, allocation-free, every cost stated.
//
// N is the number of joints (a compile-time constant); everything works on Eigen fixed-size
// types. Layouts follow robot_model.hpp (column-major Jacobian, rows linear then angular).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <type_traits>
#include <Eigen/Geometry>

#include "pks/lanes.hpp"
#include "pks/math.hpp"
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

// J x and J^T y for a 6xN Jacobian (and the 3x3 product), in the order of Eigen's own fixed-size products in this
// library's builds (EIGEN_DONT_VECTORIZE everywhere: Eigen sums each coefficient's products by
// halves, redux_novec_unroller: lanes::Halves), so the same bits as `J * x` and `J.transpose() * y`
// (test_core_math checks it for N = 6, 7, 8). Written out so that the compiler inlines them
// with the operand in registers: on a Cortex-M7 Eigen's J^T y called its coefficient out of
// line, 7 calls a product. Cost 6 N multiplies and 6 (N - 1) adds each.

// A B for 3x3 matrices, Eigen's bits as above (`A * B`); Eigen evaluated an assigned 3x3
// product coefficient by coefficient out of line on the target. Cost 27 multiplies, 18 adds.
inline Mat3 mat3_times(const Mat3& A, const Mat3& B) {
  Mat3 C;
#pragma GCC unroll 3
  for (int c = 0; c < 3; ++c) {  // bound: 3 columns
#pragma GCC unroll 3
    for (int r = 0; r < 3; ++r) {  // bound: 3 rows
      const double t[3] = {A(r, 0) * B(0, c), A(r, 1) * B(1, c), A(r, 2) * B(2, c)};
      C(r, c) = lanes::Halves<0, 3>::of(t);
    }
  }
  return C;
}

// The same products for T a double or a lanes::V, J read as doubles through lanes::at (J(i, k)
// is entry 6 k + i: a Jacobian's data, or lanes stored [entry][lane]): the one definition of
// the scalar functions below and of the rollout lanes' eq. 10.
template <int N, class T>
inline void jacobian_times(const double* J, const T* x, T* r) {
#pragma GCC unroll 6
  for (int row = 0; row < 6; ++row) {  // bound: 6 rows
    T t[N];
#pragma GCC unroll 16
    for (int k = 0; k < N; ++k) t[k] = lanes::at<T>(J, 6 * k + row) * x[k];  // bound: N
    r[row] = lanes::Halves<0, N>::of(t);
  }
}
template <int N, class T>
inline void jacobian_transpose_times(const double* J, const T* y, T* r) {
#pragma GCC unroll 16
  for (int i = 0; i < N; ++i) {  // bound: N columns
    T t[6];
#pragma GCC unroll 6
    for (int k = 0; k < 6; ++k) t[k] = lanes::at<T>(J, 6 * i + k) * y[k];  // bound: 6
    r[i] = lanes::Halves<0, 6>::of(t);
  }
}

template <int N>
inline Vec6 jacobian_times(const Jacobian<N>& J, const VecN<N>& x) {
  Vec6 r;
  jacobian_times<N, double>(J.data(), x.data(), r.data());
  return r;
}

template <int N>
inline VecN<N> jacobian_transpose_times(const Jacobian<N>& J, const Vec6& y) {
  VecN<N> r;
  jacobian_transpose_times<N, double>(J.data(), y.data(), r.data());
  return r;
}

// J J^T's lower triangle into A (undamped): A(r, c) = sum over k = 0 .. N-1, in order, of
// J(r, k) J(c, k). J column-major 6 x N, read as stored state through lanes::at<T>: a double's
// Jacobian, or lanes kept [entry][lane]. The one definition for a double (PseudoInverse's
// factor) and for lanes (LaneOps::factor: the rollout lanes, PrediKCT's leaves). Fixed trip
// counts, unrolled completely (g++ leaves the triangular loops rolled, which cost ~20% of the
// factorization in loop control and address arithmetic; the inner sum rolled cost as much
// again on a Cortex-M7); unrolling keeps each sum's order: the same bits. A is the caller's
// local (PseudoInverse copies it into its kept J J^T afterwards), so no store between the
// sums can alias J. Cost: 21 N multiply-adds.
template <int N, class T>
inline void gram6(const double* J, T (&A)[6][6]) {
#pragma GCC unroll 6
  for (int r = 0; r < 6; ++r) {  // bound: 6 rows
#pragma GCC unroll 6
    for (int c = 0; c <= r; ++c) {  // bound: r + 1 columns (lower triangle)
      T acc = lanes::splat<T>(0.0);
#pragma GCC unroll 16
      for (int k = 0; k < N; ++k) acc += lanes::at<T>(J, 6 * k + r) * lanes::at<T>(J, 6 * k + c);  // bound: N
      A[r][c] = acc;
    }
  }
}

// LDL^T of the 6x6 symmetric positive definite A (its lower triangle) into the strictly lower
// part of L (unit diagonal implied), the pivots d and their inverses inv_d: one division per
// column and no square root on the critical path, which is the sequential part of a 6x6
// factorization. The one definition for a double (PseudoInverse) and for lanes (the rollout
// lanes' LaneOps::factor): T a double, or a lanes::V with one factorization per lane. Returns
// whether every pivot is positive (a mask per lane); a double stops at the first pivot that is
// not, leaving the rest unwritten, the lanes go on (each lane's values are its own) and the
// caller zeroes the failed lanes. Cost: 6^3/6 multiply-adds and 6 divisions.
template <class T>
inline auto ldl6(const T (&A)[6][6], T (&L)[6][6], T (&d)[6], T (&inv_d)[6]) {
  auto ok = lanes::all_set(T{});
  // Fixed trip counts, unrolled completely; unrolling keeps each sum's order: the same bits.
#pragma GCC unroll 6
  for (int c = 0; c < 6; ++c) {  // bound: 6 columns
    T dc = A[c][c];
#pragma GCC unroll 6
    for (int k = 0; k < c; ++k) dc -= L[c][k] * L[c][k] * d[k];  // bound: c
    if constexpr (std::is_same<T, double>::value) {
      if (!(dc > 0.0)) return false;
    } else {
      ok &= dc > 0.0;
    }
    d[c] = dc;
    inv_d[c] = 1.0 / dc;
#pragma GCC unroll 6
    for (int r = c + 1; r < 6; ++r) {  // bound: 5 - c rows
      T acc = A[r][c];
#pragma GCC unroll 6
      for (int k = 0; k < c; ++k) acc -= L[r][k] * L[c][k] * d[k];  // bound: c
      L[r][c] = acc * inv_d[c];
    }
  }
  return ok;
}

// sqrt(det(J J^T + damping2 I)) from ldl6's pivots: their product in column order, then the
// square root. The one definition for a double (PseudoInverse::manipulability, PrediKCT's
// states) and for lanes (the rollout lanes, PrediKCT's leaves); the callers give 0 where the
// factorization failed. Cost 6 multiplications and one sqrt.
template <class T>
inline T ldl6_manipulability(const T (&d)[6]) {
  T m = lanes::splat<T>(1.0);
#pragma GCC unroll 6
  for (int c = 0; c < 6; ++c) m *= d[c];  // bound: 6
  return lanes::vsqrt(m);
}

// (L D L^T)^-1 b by forward and back substitution with ldl6's factor (L's strictly lower part,
// entry (r, k) at 6 r + k, and inv_d), read as doubles through lanes::at: a double's arrays
// (PseudoInverse, PrediKCT's states) or lanes stored [entry][lane] (the rollout lanes). The one
// definition for a double and for lanes. Cost 6^2 flops. Forced inline, as is
// PseudoInverse::solve6, so that the scalar code keeps the shape it had when solve6 held these
// loops itself: left to g++, the Cortex-M7 build called it out of line and missed the fast path
// with SNS's goal (12,301 instructions of 12,000) and its stack goal, and one rollout at a time
// on x86-64 searched ~5% slower.
template <class T>
[[gnu::always_inline]] inline void ldl6_solve(const double* L, const double* inv_d, const T* b, T* x) {
  T y[6];
#pragma GCC unroll 6
  for (int r = 0; r < 6; ++r) {  // bound: 6
    T acc = b[r];
#pragma GCC unroll 6
    for (int k = 0; k < r; ++k) acc -= lanes::at<T>(L, 6 * r + k) * y[k];  // bound: r
    y[r] = acc;
  }
#pragma GCC unroll 6
  for (int r = 5; r >= 0; --r) {  // bound: 6
    T acc = y[r] * lanes::at<T>(inv_d, r);
#pragma GCC unroll 6
    for (int k = r + 1; k < 6; ++k) acc -= lanes::at<T>(L, 6 * k + r) * x[k];  // bound: 5 - r
    x[r] = acc;
  }
}

// Eq. 10's J^+ u + (I - J^+ J) z as z + J^T A^-1 (u - J z), one solve instead of two (the same
// algebra, damped or not), with ldl6's factor of A = J J^T + lambda^2 I (as ldl6_solve) and J
// (as jacobian_times): T a double (PseudoInverse::solve_with_nullspace, PrediKCT's move) or a
// lanes::V (the rollout lanes), one definition. Cost 2*6*N + 6^2. Forced inline for the same
// reason as ldl6_solve: the scalar solve_with_nullspace keeps its old body.
template <int N, class T>
[[gnu::always_inline]] inline void ldl6_solve_with_nullspace(const double* J, const double* L, const double* inv_d,
                                      const T* u, const T* z, T* qdot) {
  T r[6], x[6], t[N];
  jacobian_times<N, T>(J, z, r);
#pragma GCC unroll 6
  for (int i = 0; i < 6; ++i) r[i] = u[i] - r[i];  // bound: 6
  ldl6_solve<T>(L, inv_d, r, x);
  jacobian_transpose_times<N, T>(J, x, t);
#pragma GCC unroll 16
  for (int k = 0; k < N; ++k) qdot[k] = z[k] + t[k];  // bound: N
}

// The minimum-norm right inverse of a 6xN Jacobian through a 6x6 Cholesky factorization of
// A = J J^T + lambda^2 I (as L D L^T, lower triangle only), without forming J^+ unless asked:
//   solve(u)           = J^T A^-1 u                      (eq. 1, or damped least squares)
//   project_nullspace  = z - J^T A^-1 J z                (the (I - J^+ J) z of eq. 2)
//   manipulability     = sqrt(det(J J^T)) = sqrt(prod D) (Yoshikawa; the undamped A)
// Cost: factor() 21*N (the lower triangle of J J^T) + 6^3/6 (LDL^T) multiply-adds and 6 divisions; solve() 6*N + 6^2;
// project_nullspace() 2*6*N + 6^2, far cheaper than forming the NxN projector (N*N*6);
// refactor() (the same J, another damping) the LDL^T alone.
// Lifetime: holds a copy of J and J J^T; valid until the next factor().
template <int N>
class PseudoInverse {
 public:
  // Factors J J^T + damping2 * I (a hand-written 6x6 LDL^T: fixed trip counts the compiler
  // unrolls, no pivoting needed for a symmetric positive definite matrix). Returns false when
  // that matrix is not numerically positive definite (a singular J with damping2 = 0); the
  // solves then must not be used.
  bool factor(const Jacobian<N>& J, double damping2 = 0.0) {
    J_ = J;
    return factor_own(damping2);
  }

  // factor() of J with the columns k where keep[k] is false zeroed (the executor's J W): the
  // same bits, without a copy of J W beside the one kept here.
  bool factor_columns(const Jacobian<N>& J, const bool* keep, double damping2) {
    J_ = J;
    for (int k = 0; k < N; ++k)  // bound: N columns
      if (!keep[k]) J_.col(k).setZero();
    return factor_own(damping2);
  }

  // The last factor()'s J and J J^T weighted by W = diag(1, 1, 1, w, w, w) (W J and
  // W J J^T W: the angular rows; PrediKCS's law_angular_weight), then refactor(damping2). The
  // solves are then those of W J (a twist passed to them must be W u). Cost: 3 N + 15
  // multiplications and the LDL^T, no second J J^T.
  // The kept J J^T stays J's (a refactor() after this one would pair it with W J: none does).
  bool refactor_weighted(double w, double damping2) {
    J_.template bottomRows<3>() *= w;
    const double w2 = w * w;
    damping2_ = damping2;
    double A[6][6];
#pragma GCC unroll 6
    for (int r = 0; r < 6; ++r) {    // bound: 6 rows; J J^T (r, c), c <= r, is kept at L_[c][r]
#pragma GCC unroll 6
      for (int c = 0; c <= r; ++c) A[r][c] = r < 3 ? L_[c][r] : L_[c][r] * (c < 3 ? w : w2);  // bound: r + 1
      A[r][r] += damping2;
    }
    return ldl(A);
  }

  // factor(jacobian(), damping2) from the J J^T the last factor() computed (kept, whether or
  // not that factorization succeeded): the same bits, without the 21 N multiply-adds and the
  // copy of J. For another damping of the same J (the law's, after the undamped evaluation).
  // Must follow a factor(). Cost: the LDL^T alone, 6^3/6 multiply-adds and 6 divisions.
  bool refactor(double damping2) {
    damping2_ = damping2;
    double A[6][6];
#pragma GCC unroll 6
    for (int r = 0; r < 6; ++r) {    // bound: 6 rows
#pragma GCC unroll 6
      for (int c = 0; c <= r; ++c) A[r][c] = L_[c][r];  // bound: r + 1 columns
      A[r][r] += damping2;
    }
    return ldl(A);
  }

  bool ok() const { return ok_; }
  double damping2() const { return damping2_; }
  // Smallest over largest pivot of the LDL^T (0 when not factored): a cheap rank test, the
  // square of a lower bound on 1 / cond(J) up to a small factor. Cost 12 comparisons.
  double pivot_ratio() const {
    if (!ok_) return 0.0;
    double lo = d_[0], hi = d_[0];
    for (int c = 1; c < 6; ++c) {  // bound: 6
      lo = d_[c] < lo ? d_[c] : lo;
      hi = d_[c] > hi ? d_[c] : hi;
    }
    return lo / hi;
  }
  const Jacobian<N>& jacobian() const { return J_; }
  // Where a caller may write J in place (Chain::evaluate's FK), then factor_in_place(damping2):
  // factor() of that J without copying it. Cost: factor()'s, less the copy of 6 N doubles.
  Jacobian<N>* jacobian_to_fill() { return &J_; }
  bool factor_in_place(double damping2) { return factor_own(damping2); }

  // (J J^T + lambda^2 I)^-1 b by forward and back substitution (ldl6_solve). Cost 6^2 flops.
  [[gnu::always_inline]] Vec6 solve6(const Vec6& b) const {
    Vec6 x;
    ldl6_solve<double>(&L_[0][0], inv_d_, b.data(), x.data());
    return x;
  }

  // J^T (J J^T + lambda^2 I)^-1 u.
  VecN<N> solve(const Vec6& u) const { return jacobian_transpose_times<N>(J_, solve6(u)); }

  // solve(u) with one step of iterative refinement, x + solve(u - J x): the normal equations
  // square J's condition number, and one step gives back the digits lost (J x = u to ~1e-15
  // relative where plain solve() leaves ~cond(J)^2 eps). Exact algebra as solve() when
  // undamped; damped, a step toward the undamped solution, so used only with damping2 = 0.
  // Cost 2 (6*N + 6^2) + 6*N.
  VecN<N> solve_refined(const Vec6& u) const {
    const VecN<N> x = solve(u);
    return x + solve(u - jacobian_times<N>(J_, x));
  }

  // z - J^T (J J^T + lambda^2 I)^-1 J z. With damping2 = 0 this is the exact projection onto the
  // nullspace of J: J * result == 0 up to rounding.
  VecN<N> project_nullspace(const VecN<N>& z) const {
    const Vec6 Jz = jacobian_times<N>(J_, z);
    return z - jacobian_transpose_times<N>(J_, solve6(Jz));
  }

  // project_nullspace applied `passes` times. Damped, one pass leaves J result =
  // lambda^2 (J J^T + lambda^2 I)^-1 J z: each further pass multiplies that by the same factor,
  // lambda^2 / (sigma^2 + lambda^2) per singular direction, so the leak vanishes where J is
  // well conditioned and stays damped where it is not. passes = 1 is project_nullspace.
  // Cost passes (2*6*N + 6^2).
  VecN<N> project_nullspace(const VecN<N>& z, int passes) const {
    VecN<N> r = project_nullspace(z);
    for (int i = 1; i < passes; ++i) r = project_nullspace(r);  // bound: passes (callers: <= 3)
    return r;
  }

  // z + J^T A^-1 (u - J z): eq. 10's J^+ u + (I - J^+ J) z with one solve instead of two (the
  // same algebra, damped or not). Cost 2*6*N + 6^2.
  VecN<N> solve_with_nullspace(const Vec6& u, const VecN<N>& z) const {
    VecN<N> qdot;
    ldl6_solve_with_nullspace<N, double>(J_.data(), &L_[0][0], inv_d_, u.data(), z.data(),
                                         qdot.data());
    return qdot;
  }

  // The explicit N x 6 right inverse, one column per unit right-hand side. Cost 6 * (6^2 + 6*N).
  JacobianPinv<N> matrix() const {
    JacobianPinv<N> P;
    for (int c = 0; c < 6; ++c) {  // bound: 6 columns
      P.col(c) = J_.transpose() * solve6(Vec6::Unit(c));
    }
    return P;
  }

  // sqrt(det(J J^T + damping2 I)) = sqrt of the product of D's diagonal. Cost 6 + one sqrt.
  double manipulability() const { return ok_ ? ldl6_manipulability<double>(d_) : 0.0; }

  // The factor's strictly lower L and inv_d (zeros where it failed: the solves then return 0)
  // into a caller's arrays, for a factor kept beside its J elsewhere (PrediKCT's tree states),
  // read back by ldl6_solve. L's upper triangle is not written.
  void copy_factor(double (&L)[6][6], double (&inv_d)[6]) const {
    for (int r = 0; r < 6; ++r) {  // bound: 6 rows
      for (int k = 0; k < r; ++k) L[r][k] = L_[r][k];  // bound: r
      inv_d[r] = inv_d_[r];
    }
  }

 private:
  // factor() of the J_ held.
  bool factor_own(double damping2) {
    damping2_ = damping2;
    double A[6][6];
    gram6<N, double>(J_.data(), A);
#pragma GCC unroll 6
    for (int r = 0; r < 6; ++r) {  // bound: 6 rows
#pragma GCC unroll 6
      for (int c = 0; c <= r; ++c) L_[c][r] = A[r][c];  // bound: r + 1 (J J^T kept in L_'s unused upper triangle, for refactor())
      A[r][r] += damping2;
    }
    return ldl(A);
  }

  // LDL^T of A's lower triangle into L_'s strictly lower part, d_ and inv_d_ (L_'s upper
  // triangle, J J^T, untouched). L unit lower triangular: one division per column and no
  // square root on the critical path, which is the sequential part of a 6x6 factorization.
  bool ldl(const double (&A)[6][6]) {
    ok_ = ldl6(A, L_, d_, inv_d_);
    if (!ok_) {
      // Leave no indeterminate value behind (the object may still be copied).
      for (int r = 0; r < 6; ++r) {  // bound: 6 rows
        d_[r] = inv_d_[r] = 0.0;
        for (int k = 0; k < r; ++k) L_[r][k] = 0.0;  // bound: r (the strictly lower part)
      }
    }
    return ok_;
  }

  // Left uninitialised until factor(): a PseudoInverse is a per-cycle temporary, and zeroing
  // ~130 doubles each time it is made showed up as a memset in the fast path's profile.
  Jacobian<N> J_;
  double L_[6][6];  // strictly lower part: L (unit diagonal implied); upper part: J J^T
  double d_[6];
  double inv_d_[6];
  double damping2_ = 0.0;
  bool ok_ = false;
};

// Condition number sigma_max / sigma_min of the J held by P, from P's factorization of J J^T
// (which must be undamped): power iteration on J J^T for sigma_max^2 and inverse iteration
// (P's solves) for sigma_min^2, 32 steps each from the same fixed start, so deterministic.
// +inf when P's factorization failed (a singular J). Accurate to well under 1% where the two
// largest (smallest) singular values are not nearly equal, which is what thresholds need.
// Cost: 32 (2*6*N + 6^2 + 12) flops and two square roots.
template <int N>
double condition_number(const PseudoInverse<N>& P) {
  if (!P.ok()) return HUGE_VAL;
  const Jacobian<N>& J = P.jacobian();
  Vec6 x = Vec6::Constant(1.0 / std::sqrt(6.0)), y = x;
  double top = 0.0, bottom = 0.0;
  for (int i = 0; i < 32; ++i) {  // bound: 32 iterations
    const Vec6 ax = J * (J.transpose() * x);
    top = ax.norm();
    x = top > 0.0 ? Vec6(ax / top) : x;
    const Vec6 ay = P.solve6(y);
    bottom = ay.norm();
    y = bottom > 0.0 ? Vec6(ay / bottom) : y;
  }
  // top -> sigma_max^2; bottom -> 1 / sigma_min^2.
  if (!(top > 0.0) || !(bottom > 0.0) || !std::isfinite(bottom)) return HUGE_VAL;
  return std::sqrt(top * bottom);
}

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
// (from d det(A) = det(A) tr(A^-1 dA) with A = J J^T). With W = A^-1 J (so J^+ = W^T) and the
// columns of dJ/dq_j from jacobian_derivative(), the trace is sum_i W_i . dJ_i, and the triple
// product a.(b x c) = b.(c x a) turns it into
//   revolute j:  z_j . sum_{i>=j} (v_i x Wv_i + w_i x Ww_i)  +  v_j . sum_{i<j} (Wv_i x w_i)
//   prismatic j:                                                 v_j . sum_{i<j} (Wv_i x w_i)
// (v, w: linear and angular parts of J's columns), i.e. suffix and prefix sums: O(N) after the
// N solves for W, instead of N dense dJ matrices. Returns zero where m = 0.
// The solves and what follows are manipulability_gradient_of() (P's undamped factor), which
// PrediKCT calls on each tree state's factorization.
// Cost: one factor(), N solve6(), ~30 N flops.
//
// combine: g from W_i = (J J^T)^-1 J_i (column i of J; W is overwritten) and m > 0.
template <int N>
[[gnu::noinline]] void manipulability_gradient_combine(const Jacobian<N>& J, Vec6 (&W)[N],
                                                       double m, const JointType* types,
                                                       VecN<N>* g) {
  // Column i's slot becomes c_i (head; then the suffix sum) and e_i (tail).
  for (int i = 0; i < N; ++i) {  // bound: N columns
    const Vec3 vi = J.template block<3, 1>(0, i), wi = J.template block<3, 1>(3, i);
    const Vec3 wv = W[i].template head<3>(), ww = W[i].template tail<3>();
    W[i].template head<3>() = vi.cross(wv) + wi.cross(ww);
    W[i].template tail<3>() = wv.cross(wi);
  }
  Vec3 suffix = Vec3::Zero();
  for (int i = N - 1; i >= 0; --i) {  // bound: N
    suffix = suffix + W[i].template head<3>();
    W[i].template head<3>() = suffix;
  }
  Vec3 prefix = Vec3::Zero();
  for (int j = 0; j < N; ++j) {  // bound: N joints
    const Vec3 vj = J.template block<3, 1>(0, j), zj = J.template block<3, 1>(3, j);
    double t = vj.dot(prefix);
    if (types[j] != JointType::kPrismatic) t += zj.dot(W[j].template head<3>());
    (*g)(j) = m * t;
    prefix += W[j].template tail<3>();
  }
}

// The gradient at P's J (P.jacobian()) from P's undamped factorization of it: the N solves for
// W (scratch), then the combine; zero where the factorization failed or m = 0. The one
// definition for manipulability_gradient() and PrediKCT's tree states, which keep the factor.
template <int N>
void manipulability_gradient_of(const PseudoInverse<N>& P, const JointType* types, Vec6 (&W)[N],
                                VecN<N>* g) {
  g->setZero();
  const double m = P.manipulability();  // 0 where the factorization failed
  if (!(m > 0.0)) return;
  const Jacobian<N>& J = P.jacobian();
  for (int i = 0; i < N; ++i) W[i] = P.solve6(J.col(i));  // bound: N columns
  manipulability_gradient_combine<N>(J, W, m, types, g);
}

// Not inlined: its factorization stays out of the caller's frame (stack budget).
template <int N>
[[gnu::noinline]] VecN<N> manipulability_gradient(const Jacobian<N>& J, const JointType* types,
                                                  double* m_out = nullptr) {
  PseudoInverse<N> P;
  VecN<N> g;
  P.factor(J, 0.0);
  if (m_out) *m_out = P.manipulability();
  Vec6 W[N];
  manipulability_gradient_of<N>(P, types, W, &g);
  return g;
}

// Nakamura-Hanafusa damping, the one rule of Chain::evaluate, the rollout lanes and PrediKCT's
// lanes: it applies where m is below the manipulability threshold m0 (and damping is on), and
// there lambda^2 = damping_max^2 (1 - m/m0)^2 (damping_max^2 when m0 is 0). T is a double or a
// lanes::V (then a mask per lane).
template <class T>
inline auto damping_applies(T m, double damping_max, double m0) {
  using M = decltype(lanes::mask_not(m >= m0));
  return damping_max > 0.0 ? lanes::mask_not(m >= m0) : M{};
}
template <class T>
inline T damping_lambda2(T m, double damping_max, double m0) {
  const T r = m0 > 0.0 ? 1.0 - m / m0 : T{} + 1.0;
  return damping_max * damping_max * r * r;
}

// Wraps an angle to [-pi, pi]. Identity inside one turn; within a few ulp of std::remainder
// for |x| < 1e6 rad (cheaper: no libm call on the common path). Inline: it sits in every
// rollout step. The one definition is lanes::wrap_angle (its reduction lanes::wrap_reduce), the
// lanes' too.
inline double wrap_angle(double x) { return lanes::wrap_angle(x); }

// a - b for two joint values; for continuous joints the shortest signed difference in
// [-pi, pi] (correct for negative differences too: -6.0 rad gives +0.283, not 12.28).
inline double joint_difference(double a, double b, JointType type) {
  const double d = a - b;
  return type == JointType::kContinuous ? wrap_angle(d) : d;
}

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
