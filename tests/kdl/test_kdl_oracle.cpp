// SPDX-License-Identifier: MIT
// The generated kinematics against an independent oracle: KDL, built by kdl_parser from the same
// URDF (read at run time from PKS_SHARED_DIR), on random joint vectors; and the analytic
// Jacobian, Jacobian derivative and manipulability gradient against central finite differences
// of our own functions. KDL is a test-only dependency.
//
// Robots: the three compiled-in ones (pks_robots), and tests/robots/fixtures/mixed.urdf
// generated at build time (5 joints, one of them prismatic on a general axis: the prismatic
// paths of the generated code and of jacobian_derivative, which the real arms do not take).
//
// Random joint vectors: bounded joints uniform within their limits, continuous joints uniform in
// [-3 pi, 3 pi] (beyond +-pi on purpose: nothing may assume wrapped inputs).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include <Eigen/SVD>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "pks/kinematics.hpp"
#include "pks/robot_model.hpp"
#include "pks_robots/fetch_gripper.hpp"
#include "pks_robots/fetch_wrist.hpp"
#include "pks_robots/kinova_gen3.hpp"
#include "pks_robots/mixed_fixture.hpp"

#include "pks_cmocka.h"  // last: see the header

namespace {

static_assert(pks::robots::fetch_gripper::kDof == 7, "fetch_gripper is 7-DOF");
static_assert(pks::robots::fetch_wrist::kDof == 7, "fetch_wrist is 7-DOF");
static_assert(pks::robots::kinova_gen3::kDof == 7, "kinova_gen3 is 7-DOF");
static_assert(pks::robots::mixed_fixture::kDof == 5, "the mixed fixture has 5 joints");

constexpr unsigned long long kSeed = 20261213ULL;
constexpr int kOracleSamples = 10000;  // per robot, against KDL
constexpr int kFdSamples = 1000;       // per robot, against finite differences
constexpr double kOracleTol = 1e-12;   // max abs elementwise, pose and Jacobian vs KDL
constexpr double kFdStep = 1e-6;
constexpr double kJacFdTol = 1e-7;     // Jacobian vs differences of fk (absolute; |J| ~ 1)
constexpr double kDerivFdTol = 1e-6;   // dJ/dq and grad m vs differences (relative, see below)

struct RobotCase {
  const pks::RobotModel* model;
  const char* dir;   // PKS_SHARED_DIR or PKS_SOURCE_DIR
  const char* urdf;  // relative to dir
  pks::FkFn fk;
  pks::JacobianFn jacobian;
  pks::FkJacobianFn fk_jacobian;
  unsigned long long seed;
};

RobotCase g_fetch_gripper = {&pks::robots::fetch_gripper::kModel, PKS_SHARED_DIR, "robots/fetch/fetch.urdf",
                             &pks::robots::fetch_gripper::fk, &pks::robots::fetch_gripper::jacobian,
                             &pks::robots::fetch_gripper::fk_jacobian, kSeed + 1};
RobotCase g_fetch_wrist = {&pks::robots::fetch_wrist::kModel, PKS_SHARED_DIR, "robots/fetch/fetch.urdf",
                           &pks::robots::fetch_wrist::fk, &pks::robots::fetch_wrist::jacobian,
                           &pks::robots::fetch_wrist::fk_jacobian, kSeed + 2};
RobotCase g_kinova_gen3 = {&pks::robots::kinova_gen3::kModel, PKS_SHARED_DIR,
                           "robots/kinova_gen3/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf",
                           &pks::robots::kinova_gen3::fk, &pks::robots::kinova_gen3::jacobian,
                           &pks::robots::kinova_gen3::fk_jacobian, kSeed + 3};
RobotCase g_mixed = {&pks::robots::mixed_fixture::kModel, PKS_SOURCE_DIR,
                     "tests/robots/fixtures/mixed.urdf", &pks::robots::mixed_fixture::fk,
                     &pks::robots::mixed_fixture::jacobian, &pks::robots::mixed_fixture::fk_jacobian,
                     kSeed + 4};

std::string urdf_path(const RobotCase& rc) { return std::string(rc.dir) + "/" + rc.urdf; }

// The URDF as urdfdom reads it and the KDL chain root_link -> tip_link built from that model.
struct Oracle {
  urdf::ModelInterfaceSharedPtr urdf;
  KDL::Chain chain;
};

// Fails the calling test (CMocka longjmps out) when the URDF or the chain cannot be built.
void load_oracle(const RobotCase& rc, Oracle* o) {
  const std::string path = urdf_path(rc);
  o->urdf = urdf::parseURDFFile(path);
  if (!o->urdf) {
    std::printf("cannot parse %s\n", path.c_str());
    fail();
  }
  KDL::Tree tree;
  assert_true(kdl_parser::treeFromUrdfModel(*o->urdf, tree));
  if (!tree.getChain(rc.model->root_link, rc.model->tip_link, o->chain)) {
    std::printf("no KDL chain %s -> %s in %s\n", rc.model->root_link, rc.model->tip_link, path.c_str());
    fail();
  }
}

void sample_q(const pks::RobotModel& m, std::mt19937_64& rng, double* q) {
  for (int j = 0; j < m.dof; ++j) {  // bound: dof
    const bool continuous = m.joint_types[j] == pks::JointType::kContinuous;
    const double lo = continuous ? -3.0 * pks::kPi : m.lower[j];
    const double hi = continuous ? 3.0 * pks::kPi : m.upper[j];
    q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
}

using Mat3 = pks::Mat3;
using Vec3 = pks::Vec3;

struct Pose {
  Vec3 p;
  Mat3 R;
};

Pose our_fk(const RobotCase& rc, const double* q) {
  Pose x;
  rc.fk(q, x.p.data(), x.R.data());  // both column-major, as robot_model.hpp states
  return x;
}

template <int N>
pks::Jacobian<N> our_jacobian(const RobotCase& rc, const double* q) {
  pks::Jacobian<N> J;
  rc.jacobian(q, J.data());
  return J;
}

template <typename Derived>
double max_abs(const Eigen::MatrixBase<Derived>& a) {
  return a.cwiseAbs().maxCoeff();
}

// --- structure ------------------------------------------------------------------------------

void check_structure(const RobotCase& rc, int dof) {
  const pks::RobotModel& m = *rc.model;
  Oracle o;
  load_oracle(rc, &o);
  std::printf("%s: %s -> %s, %d joints, from %s\n", m.name, m.root_link, m.tip_link, m.dof, rc.urdf);
  // The model must say it came from the URDF we compare it with.
  const std::string source = m.source;
  const std::string file = std::string(rc.urdf).substr(std::string(rc.urdf).rfind('/') + 1);
  assert_true(source.size() >= file.size() &&
              source.compare(source.size() - file.size(), file.size(), file) == 0);

  assert_int_equal(m.dof, dof);
  assert_int_equal(static_cast<int>(o.chain.getNrOfJoints()), m.dof);
  int j = 0;
  for (unsigned s = 0; s < o.chain.getNrOfSegments(); ++s) {  // bound: chain segments
    const KDL::Joint& kj = o.chain.getSegment(s).getJoint();
    if (kj.getType() == KDL::Joint::None) continue;
    assert_true(j < m.dof);
    // KDL's chain order is root to tip; ours must be the same joint by joint.
    assert_string_equal(kj.getName().c_str(), m.joint_names[j]);
    const urdf::JointConstSharedPtr uj = o.urdf->getJoint(kj.getName());
    assert_non_null(uj.get());
    switch (uj->type) {
      case urdf::Joint::REVOLUTE:
        assert_true(m.joint_types[j] == pks::JointType::kRevolute);
        break;
      case urdf::Joint::CONTINUOUS:
        assert_true(m.joint_types[j] == pks::JointType::kContinuous);
        break;
      case urdf::Joint::PRISMATIC:
        assert_true(m.joint_types[j] == pks::JointType::kPrismatic);
        break;
      default:
        std::printf("joint %s: unexpected URDF type %d\n", m.joint_names[j], static_cast<int>(uj->type));
        fail();
    }
    assert_non_null(uj->limits.get());
    if (m.joint_types[j] == pks::JointType::kContinuous) {
      // urdfdom reports 0, 0 here; that must not have become a [0, 0] range.
      assert_true(m.lower[j] == -std::numeric_limits<double>::infinity());
      assert_true(m.upper[j] == std::numeric_limits<double>::infinity());
    } else {
      assert_true(m.lower[j] == uj->limits->lower);
      assert_true(m.upper[j] == uj->limits->upper);
      assert_true(m.lower[j] < m.upper[j]);
    }
    assert_true(m.velocity[j] == uj->limits->velocity);
    ++j;
  }
  assert_int_equal(j, m.dof);
}

void test_structure_fetch_gripper(void** state) { (void)state; check_structure(g_fetch_gripper, 7); }
void test_structure_fetch_wrist(void** state) { (void)state; check_structure(g_fetch_wrist, 7); }
void test_structure_kinova_gen3(void** state) { (void)state; check_structure(g_kinova_gen3, 7); }
void test_structure_mixed(void** state) { (void)state; check_structure(g_mixed, 5); }

// --- pose and Jacobian against KDL ----------------------------------------------------------

template <int N>
void check_against_kdl(const RobotCase& rc) {
  using Jac = pks::Jacobian<N>;
  const pks::RobotModel& m = *rc.model;
  Oracle o;
  load_oracle(rc, &o);
  KDL::ChainFkSolverPos_recursive kfk(o.chain);
  KDL::ChainJntToJacSolver kjac(o.chain);
  KDL::JntArray kq(N);
  KDL::Frame kF;
  KDL::Jacobian kJ(N);
  std::mt19937_64 rng(rc.seed);
  std::printf("%s: %d random q, seed %llu\n", m.name, kOracleSamples, rc.seed);

  double err_p = 0.0, err_R = 0.0, err_J = 0.0, err_fkjac = 0.0, err_model = 0.0;
  double q[N];
  for (int s = 0; s < kOracleSamples; ++s) {  // bound: kOracleSamples
    sample_q(m, rng, q);
    for (int j = 0; j < N; ++j) kq(j) = q[j];  // bound: N
    assert_int_equal(kfk.JntToCart(kq, kF), 0);
    assert_int_equal(kjac.JntToJac(kq, kJ), 0);
    Vec3 kp;
    Mat3 kR;
    for (int r = 0; r < 3; ++r) {  // bound: 3
      kp(r) = kF.p(r);
      for (int c = 0; c < 3; ++c) kR(r, c) = kF.M(r, c);  // bound: 3
    }
    Jac kJe = kJ.data;  // 6 x N, rows vx vy vz wx wy wz, base axes, reference point at the tip

    const Pose x = our_fk(rc, q);
    const Jac J = our_jacobian<N>(rc, q);
    err_p = std::max(err_p, max_abs(x.p - kp));
    err_R = std::max(err_R, max_abs(x.R - kR));
    err_J = std::max(err_J, max_abs(J - kJe));

    // The shared-products entry point must give the same answer as the separate ones, and the
    // model's function pointers must be these functions' equals.
    Pose x2;
    Jac J2;
    rc.fk_jacobian(q, x2.p.data(), x2.R.data(), J2.data());
    err_fkjac = std::max({err_fkjac, max_abs(x2.p - kp), max_abs(x2.R - kR), max_abs(J2 - kJe)});
    Pose x3;
    Jac J3, J4;
    Pose x4;
    m.fk(q, x3.p.data(), x3.R.data());
    m.jacobian(q, J3.data());
    m.fk_jacobian(q, x4.p.data(), x4.R.data(), J4.data());
    err_model = std::max({err_model, max_abs(x3.p - x.p), max_abs(x3.R - x.R), max_abs(J3 - J),
                          max_abs(x4.p - x2.p), max_abs(x4.R - x2.R), max_abs(J4 - J2)});
  }
  std::printf("%s vs KDL: max |dp| %.3g m, max |dR| %.3g, max |dJ| %.3g, fk_jacobian %.3g, "
              "kModel pointers %.3g (tolerance %.0e)\n",
              m.name, err_p, err_R, err_J, err_fkjac, err_model, kOracleTol);
  assert_true(err_p <= kOracleTol);
  assert_true(err_R <= kOracleTol);
  assert_true(err_J <= kOracleTol);
  assert_true(err_fkjac <= kOracleTol);
  assert_true(err_model == 0.0);
}

void test_kdl_fetch_gripper(void** state) { (void)state; check_against_kdl<7>(g_fetch_gripper); }
void test_kdl_fetch_wrist(void** state) { (void)state; check_against_kdl<7>(g_fetch_wrist); }
void test_kdl_kinova_gen3(void** state) { (void)state; check_against_kdl<7>(g_kinova_gen3); }
void test_kdl_mixed(void** state) { (void)state; check_against_kdl<5>(g_mixed); }

// The zero pose from ARM.md, through KDL and through ours: gripper_link at (1.214975, 0, 0.40858)
// in torso_lift_link, wrist_roll_link 0.16645 m behind it, both with identity rotation.
void check_zero_pose(const RobotCase& rc, const Vec3& expected) {
  Oracle o;
  load_oracle(rc, &o);
  KDL::ChainFkSolverPos_recursive kfk(o.chain);
  KDL::JntArray kq(7);
  KDL::Frame kF;
  assert_int_equal(kfk.JntToCart(kq, kF), 0);
  const double q[7] = {0, 0, 0, 0, 0, 0, 0};
  const Pose x = our_fk(rc, q);
  double ek = 0.0, eo = 0.0, rk = 0.0, ro = 0.0;
  for (int r = 0; r < 3; ++r) {  // bound: 3
    ek = std::max(ek, std::fabs(kF.p(r) - expected(r)));
    eo = std::max(eo, std::fabs(x.p(r) - expected(r)));
    for (int c = 0; c < 3; ++c) {  // bound: 3
      const double I = r == c ? 1.0 : 0.0;
      rk = std::max(rk, std::fabs(kF.M(r, c) - I));
      ro = std::max(ro, std::fabs(x.R(r, c) - I));
    }
  }
  std::printf("%s at q = 0: ours (%.9g, %.9g, %.9g), KDL (%.9g, %.9g, %.9g); |dp| %.3g / %.3g, "
              "|R - I| %.3g / %.3g\n",
              rc.model->name, x.p(0), x.p(1), x.p(2), kF.p(0), kF.p(1), kF.p(2), eo, ek, ro, rk);
  assert_true(ek <= 1e-12);
  assert_true(eo <= 1e-12);
  assert_true(rk <= 1e-12);
  assert_true(ro <= 1e-12);
}

void test_zero_pose_fetch(void** state) {
  (void)state;
  check_zero_pose(g_fetch_gripper, Vec3(1.214975, 0.0, 0.40858));
  check_zero_pose(g_fetch_wrist, Vec3(1.214975 - 0.16645, 0.0, 0.40858));
}

// --- Jacobian against finite differences of our fk --------------------------------------------

// Column j of the geometric Jacobian from central differences of fk: the tip velocity, and the
// angular velocity omega from R(q+h) R(q-h)^T = exp(2h [omega]x) (root-frame axes), whose
// skew part is sin(2h |omega|) [omega/|omega|]x.
template <int N>
pks::Jacobian<N> jacobian_fd(const RobotCase& rc, const double* q) {
  pks::Jacobian<N> Jfd;
  double qp[N], qm[N];
  for (int j = 0; j < N; ++j) {  // bound: N
    std::memcpy(qp, q, sizeof qp);
    std::memcpy(qm, q, sizeof qm);
    qp[j] += kFdStep;
    qm[j] -= kFdStep;
    const Pose xp = our_fk(rc, qp);
    const Pose xm = our_fk(rc, qm);
    Jfd.template block<3, 1>(0, j) = (xp.p - xm.p) / (2.0 * kFdStep);
    const Mat3 D = xp.R * xm.R.transpose();
    const Vec3 w(D(2, 1) - D(1, 2), D(0, 2) - D(2, 0), D(1, 0) - D(0, 1));
    Jfd.template block<3, 1>(3, j) = w / (4.0 * kFdStep);
  }
  return Jfd;
}

template <int N>
void check_jacobian_fd(const RobotCase& rc) {
  std::mt19937_64 rng(rc.seed + 100);
  std::printf("%s: %d random q, seed %llu, step %.0e\n", rc.model->name, kFdSamples, rc.seed + 100, kFdStep);
  double err = 0.0;
  double q[N];
  for (int s = 0; s < kFdSamples; ++s) {  // bound: kFdSamples
    sample_q(*rc.model, rng, q);
    err = std::max(err, max_abs(our_jacobian<N>(rc, q) - jacobian_fd<N>(rc, q)));
  }
  std::printf("%s: Jacobian vs central differences of fk: max |dJ| %.3g (tolerance %.0e)\n",
              rc.model->name, err, kJacFdTol);
  assert_true(err <= kJacFdTol);
}

void test_jacobian_fd_fetch_gripper(void** state) { (void)state; check_jacobian_fd<7>(g_fetch_gripper); }
void test_jacobian_fd_fetch_wrist(void** state) { (void)state; check_jacobian_fd<7>(g_fetch_wrist); }
void test_jacobian_fd_kinova_gen3(void** state) { (void)state; check_jacobian_fd<7>(g_kinova_gen3); }
void test_jacobian_fd_mixed(void** state) { (void)state; check_jacobian_fd<5>(g_mixed); }

// --- jacobian_derivative and manipulability_gradient against finite differences ---------------
//
// Relative errors, with scales that cannot vanish: dJ/dq_j is compared with max(|dJ/dq_j|, |J|)
// (|J| >= 1/sqrt(3): the angular rows hold unit axes), so a derivative that is exactly zero
// (fetch_gripper's last joint rolls the tip about itself) is still held to the tolerance; the
// gradient is compared with max(|grad m|, m), m times the dimensionless tr(J^+ dJ).

template <int N>
void check_jacobian_derivative_fd(const RobotCase& rc) {
  using Jac = pks::Jacobian<N>;
  const pks::RobotModel& m = *rc.model;
  std::mt19937_64 rng(rc.seed + 200);
  std::printf("%s: %d random q, seed %llu, step %.0e\n", m.name, kFdSamples, rc.seed + 200, kFdStep);
  double err = 0.0;
  int worst_joint = -1, worst_col = -1;
  double q[N], qp[N], qm[N];
  for (int s = 0; s < kFdSamples; ++s) {  // bound: kFdSamples
    sample_q(m, rng, q);
    const Jac J = our_jacobian<N>(rc, q);
    for (int j = 0; j < N; ++j) {  // bound: N
      std::memcpy(qp, q, sizeof qp);
      std::memcpy(qm, q, sizeof qm);
      qp[j] += kFdStep;
      qm[j] -= kFdStep;
      const Jac dJfd = (our_jacobian<N>(rc, qp) - our_jacobian<N>(rc, qm)) / (2.0 * kFdStep);
      const Jac dJ = pks::jacobian_derivative<N>(J, m.joint_types, j);
      const double scale = std::max(max_abs(dJfd), max_abs(J));
      for (int c = 0; c < N; ++c) {  // bound: N columns
        const double e = max_abs(dJ.col(c) - dJfd.col(c)) / scale;
        if (e > err) {
          err = e;
          worst_joint = j;
          worst_col = c;
        }
      }
    }
  }
  std::printf("%s: jacobian_derivative vs differences of jacobian: max rel err %.3g (worst: "
              "d/dq_%d, column %d; tolerance %.0e)\n",
              m.name, err, worst_joint, worst_col, kDerivFdTol);
  assert_true(err <= kDerivFdTol);
}

void test_jacobian_derivative_fetch_gripper(void** state) { (void)state; check_jacobian_derivative_fd<7>(g_fetch_gripper); }
void test_jacobian_derivative_fetch_wrist(void** state) { (void)state; check_jacobian_derivative_fd<7>(g_fetch_wrist); }
void test_jacobian_derivative_kinova_gen3(void** state) { (void)state; check_jacobian_derivative_fd<7>(g_kinova_gen3); }
void test_jacobian_derivative_mixed(void** state) { (void)state; check_jacobian_derivative_fd<5>(g_mixed); }

// pks::manipulability takes m from the Cholesky factor of J J^T, so its relative rounding error
// is ~ eps kappa(J)^2; random q come within kappa ~ 1e4 of a singularity, where that noise over
// 2h is ~ 1e-6 of the gradient. So the gradient is checked twice: against central differences
// of m as the product of J's singular values (JacobiSVD, error ~ eps kappa), to the plain
// tolerance; and against central differences of pks::manipulability itself, to the tolerance
// plus the rounding bound 4 eps kappa^2 m / h. pks::manipulability is held to 4 eps kappa^2
// against the SVD product. (The 5-joint fixture has m = 0 everywhere: 7-joint robots only.)

using Jac7 = pks::Jacobian<7>;

double manipulability_svd(const Jac7& J, double* kappa) {
  const Eigen::Matrix<double, 6, 1> sv = Eigen::JacobiSVD<Jac7>(J).singularValues();
  if (kappa) *kappa = sv(0) / sv(5);
  return sv.prod();
}

void check_manipulability_gradient_fd(const RobotCase& rc) {
  constexpr int N = 7;
  const pks::RobotModel& m = *rc.model;
  const double eps = std::numeric_limits<double>::epsilon();
  std::mt19937_64 rng(rc.seed + 300);
  std::printf("%s: %d random q, seed %llu, step %.0e\n", m.name, kFdSamples, rc.seed + 300, kFdStep);
  double err_g = 0.0, err_gc = 0.0, err_m = 0.0, max_kappa = 0.0;
  double min_m = std::numeric_limits<double>::infinity();
  int worst_g_joint = -1, worst_gc_joint = -1;
  bool m_within_bound = true, gc_within_bound = true;
  double q[N], qp[N], qm[N];
  for (int s = 0; s < kFdSamples; ++s) {  // bound: kFdSamples
    sample_q(m, rng, q);
    const Jac7 J = our_jacobian<N>(rc, q);
    double mm = -1.0;
    const pks::VecN<N> g = pks::manipulability_gradient<N>(J, m.joint_types, &mm);
    const double m0 = pks::manipulability<N>(J);
    assert_true(mm == m0);  // the gradient's m is the same computation
    double kappa = 0.0;
    const double m_svd = manipulability_svd(J, &kappa);
    const double round_rel = 4.0 * eps * kappa * kappa;
    err_m = std::max(err_m, std::fabs(m0 - m_svd) / m_svd);
    m_within_bound = m_within_bound && std::fabs(m0 - m_svd) <= (round_rel + 1e-15) * m_svd;
    min_m = std::min(min_m, m_svd);
    max_kappa = std::max(max_kappa, kappa);
    pks::VecN<N> gfd, gfd_chol;
    for (int j = 0; j < N; ++j) {  // bound: N
      std::memcpy(qp, q, sizeof qp);
      std::memcpy(qm, q, sizeof qm);
      qp[j] += kFdStep;
      qm[j] -= kFdStep;
      const Jac7 Jp = our_jacobian<N>(rc, qp);
      const Jac7 Jm = our_jacobian<N>(rc, qm);
      gfd(j) = (manipulability_svd(Jp, nullptr) - manipulability_svd(Jm, nullptr)) / (2.0 * kFdStep);
      gfd_chol(j) = (pks::manipulability<N>(Jp) - pks::manipulability<N>(Jm)) / (2.0 * kFdStep);
    }
    const double gscale = std::max(gfd.cwiseAbs().maxCoeff(), m_svd);
    for (int j = 0; j < N; ++j) {  // bound: N
      const double e = std::fabs(g(j) - gfd(j)) / gscale;
      if (e > err_g) {
        err_g = e;
        worst_g_joint = j;
      }
      const double ec = std::fabs(g(j) - gfd_chol(j));
      if (ec / gscale > err_gc) {
        err_gc = ec / gscale;
        worst_gc_joint = j;
      }
      gc_within_bound = gc_within_bound && ec <= kDerivFdTol * gscale + round_rel * m_svd / kFdStep;
    }
  }
  std::printf("%s: manipulability_gradient vs differences of the SVD manipulability: max rel err "
              "%.3g (worst: joint %d); vs differences of pks::manipulability: %.3g (worst: joint "
              "%d; within tolerance + rounding bound: %s)\n",
              m.name, err_g, worst_g_joint, err_gc, worst_gc_joint, gc_within_bound ? "yes" : "NO");
  std::printf("%s: pks::manipulability vs SVD: max rel err %.3g (within 4 eps kappa^2: %s); "
              "min m %.3g, max kappa %.3g (tolerance %.0e)\n",
              m.name, err_m, m_within_bound ? "yes" : "NO", min_m, max_kappa, kDerivFdTol);
  assert_true(min_m > 0.0);
  assert_true(m_within_bound);
  assert_true(err_g <= kDerivFdTol);
  assert_true(gc_within_bound);
}

void test_manip_gradient_fetch_gripper(void** state) { (void)state; check_manipulability_gradient_fd(g_fetch_gripper); }
void test_manip_gradient_fetch_wrist(void** state) { (void)state; check_manipulability_gradient_fd(g_fetch_wrist); }
void test_manip_gradient_kinova_gen3(void** state) { (void)state; check_manipulability_gradient_fd(g_kinova_gen3); }

}  // namespace

int main(void) {
  std::printf("test_kdl_oracle: seed %llu, shared dir %s\n", kSeed, PKS_SHARED_DIR);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_structure_fetch_gripper),
      cmocka_unit_test(test_structure_fetch_wrist),
      cmocka_unit_test(test_structure_kinova_gen3),
      cmocka_unit_test(test_structure_mixed),
      cmocka_unit_test(test_zero_pose_fetch),
      cmocka_unit_test(test_kdl_fetch_gripper),
      cmocka_unit_test(test_kdl_fetch_wrist),
      cmocka_unit_test(test_kdl_kinova_gen3),
      cmocka_unit_test(test_kdl_mixed),
      cmocka_unit_test(test_jacobian_fd_fetch_gripper),
      cmocka_unit_test(test_jacobian_fd_fetch_wrist),
      cmocka_unit_test(test_jacobian_fd_kinova_gen3),
      cmocka_unit_test(test_jacobian_fd_mixed),
      cmocka_unit_test(test_jacobian_derivative_fetch_gripper),
      cmocka_unit_test(test_jacobian_derivative_fetch_wrist),
      cmocka_unit_test(test_jacobian_derivative_kinova_gen3),
      cmocka_unit_test(test_jacobian_derivative_mixed),
      cmocka_unit_test(test_manip_gradient_fetch_gripper),
      cmocka_unit_test(test_manip_gradient_fetch_wrist),
      cmocka_unit_test(test_manip_gradient_kinova_gen3),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
