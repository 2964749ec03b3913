// SPDX-License-Identifier: MIT
// Kinematics micro-benchmarks (Google Benchmark), run by pks-bench-run: the generated
// fetch_gripper FK + Jacobian against KDL on the same chain and the same joint vectors, and the
// per-cycle pseudoinverse / nullspace work of the controller (eq. 1, eq. 2).
//
// Every benchmark cycles through kSamples precomputed inputs so that nothing is constant-folded
// or served from a branch predictor's memory of one input; outputs go through DoNotOptimize and
// ClobberMemory so the work cannot be dropped.
#include <array>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "pks/kinematics.hpp"
#include "pks_robots/fetch_gripper.hpp"

namespace {

namespace robot = pks::robots::fetch_gripper;
constexpr int kN = robot::kDof;
constexpr unsigned kSamples = 1024;  // a power of two: the index wraps with a mask
constexpr unsigned long long kSeed = 20261213ULL;

using Q = std::array<double, kN>;

struct Inputs {
  std::vector<Q> q;                  // random joint vectors, within limits
  std::vector<pks::Jacobian<kN>> J;  // their Jacobians
  std::vector<pks::Vec6> u;          // random task twists
  std::vector<pks::VecN<kN>> z;      // random joint-space secondary tasks
};

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs r;
    std::mt19937_64 rng(kSeed);
    std::normal_distribution<double> n01;
    const pks::RobotModel& m = robot::kModel;
    for (unsigned s = 0; s < kSamples; ++s) {  // bound: kSamples
      Q q;
      for (int j = 0; j < kN; ++j) {  // bound: kN
        const bool continuous = m.joint_types[j] == pks::JointType::kContinuous;
        const double lo = continuous ? -pks::kPi : m.lower[j];
        const double hi = continuous ? pks::kPi : m.upper[j];
        q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      r.q.push_back(q);
      pks::Jacobian<kN> J;
      robot::jacobian(q.data(), J.data());
      r.J.push_back(J);
      pks::Vec6 u;
      for (int i = 0; i < 6; ++i) u(i) = n01(rng);  // bound: 6
      r.u.push_back(u);
      pks::VecN<kN> z;
      for (int i = 0; i < kN; ++i) z(i) = n01(rng);  // bound: kN
      r.z.push_back(z);
    }
    return r;
  }();
  return in;
}

std::string shared_dir() {
  const char* env = std::getenv("PKS_SHARED_DIR");
  return env && *env ? env : PKS_SHARED_DIR;
}

// The KDL chain for the same root and tip, from the same URDF the robot was generated from;
// read once (Google Benchmark calls each benchmark function many times).
struct KdlChain {
  KDL::Chain chain;
  std::string error;  // empty when the chain is usable
};

const KdlChain& kdl_chain() {
  static const KdlChain k = [] {
    KdlChain r;
    const std::string path = shared_dir() + "/robots/fetch/fetch.urdf";
    KDL::Tree tree;
    if (!kdl_parser::treeFromFile(path, tree)) {
      r.error = "kdl_parser cannot read " + path;
    } else if (!tree.getChain(robot::kModel.root_link, robot::kModel.tip_link, r.chain) ||
               static_cast<int>(r.chain.getNrOfJoints()) != kN) {
      r.error = "no 7-joint KDL chain torso_lift_link -> gripper_link in " + path;
    }
    return r;
  }();
  return k;
}

void BM_fkjac_generated(benchmark::State& state) {
  const Inputs& in = inputs();
  double pos[3], rot[9], J[6 * kN];
  unsigned i = 0;
  for (auto _ : state) {
    robot::fk_jacobian(in.q[i].data(), pos, rot, J);
    benchmark::DoNotOptimize(pos);
    benchmark::DoNotOptimize(rot);
    benchmark::DoNotOptimize(J);
    benchmark::ClobberMemory();
    i = (i + 1) & (kSamples - 1);
  }
}
BENCHMARK(BM_fkjac_generated);

// The usual KDL way to get both: the pose solver, then the Jacobian solver (which walks the
// chain again), on preallocated outputs.
void BM_fkjac_kdl(benchmark::State& state) {
  const KdlChain& k = kdl_chain();
  if (!k.error.empty()) {
    state.SkipWithError(k.error.c_str());
    return;
  }
  KDL::ChainFkSolverPos_recursive fk(k.chain);
  KDL::ChainJntToJacSolver jac(k.chain);
  const Inputs& in = inputs();
  std::vector<KDL::JntArray> kq(kSamples, KDL::JntArray(kN));
  for (unsigned s = 0; s < kSamples; ++s)          // bound: kSamples
    for (int j = 0; j < kN; ++j) kq[s](j) = in.q[s][j];  // bound: kN
  KDL::Frame F;
  KDL::Jacobian J(kN);
  unsigned i = 0;
  for (auto _ : state) {
    fk.JntToCart(kq[i], F);
    jac.JntToJac(kq[i], J);
    benchmark::DoNotOptimize(F);
    benchmark::DoNotOptimize(J.data.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kSamples - 1);
  }
}
BENCHMARK(BM_fkjac_kdl);

void BM_fk_generated(benchmark::State& state) {
  const Inputs& in = inputs();
  double pos[3], rot[9];
  unsigned i = 0;
  for (auto _ : state) {
    robot::fk(in.q[i].data(), pos, rot);
    benchmark::DoNotOptimize(pos);
    benchmark::DoNotOptimize(rot);
    benchmark::ClobberMemory();
    i = (i + 1) & (kSamples - 1);
  }
}
BENCHMARK(BM_fk_generated);

void BM_jac_generated(benchmark::State& state) {
  const Inputs& in = inputs();
  double J[6 * kN];
  unsigned i = 0;
  for (auto _ : state) {
    robot::jacobian(in.q[i].data(), J);
    benchmark::DoNotOptimize(J);
    benchmark::ClobberMemory();
    i = (i + 1) & (kSamples - 1);
  }
}
BENCHMARK(BM_jac_generated);

// The floor under any FK that calls libm: seven glibc sincos calls, which is what GCC turns the
// generated code's sin/cos pairs into (named explicitly: in a loop GCC keeps sin and cos apart).
void BM_sincos7(benchmark::State& state) {
  const Inputs& in = inputs();
  double s[kN], c[kN];
  unsigned i = 0;
  for (auto _ : state) {
    const double* q = in.q[i].data();
    for (int j = 0; j < kN; ++j) ::sincos(q[j], &s[j], &c[j]);  // bound: kN
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(c);
    benchmark::ClobberMemory();
    i = (i + 1) & (kSamples - 1);
  }
}
BENCHMARK(BM_sincos7);

// One control cycle's linear algebra: factor J J^T, the minimum-norm solution J^+ u (eq. 1) and
// the nullspace projection (I - J^+ J) z (eq. 2).
void BM_pinv_nullspace(benchmark::State& state) {
  const Inputs& in = inputs();
  pks::PseudoInverse<kN> P;
  unsigned i = 0;
  for (auto _ : state) {
    bool ok = P.factor(in.J[i]);
    pks::VecN<kN> qd = P.solve(in.u[i]);
    pks::VecN<kN> qn = P.project_nullspace(in.z[i]);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(qd.data());
    benchmark::DoNotOptimize(qn.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kSamples - 1);
  }
}
BENCHMARK(BM_pinv_nullspace);

void BM_manip_gradient(benchmark::State& state) {
  const Inputs& in = inputs();
  unsigned i = 0;
  for (auto _ : state) {
    double m = 0.0;
    pks::VecN<kN> g = pks::manipulability_gradient<kN>(in.J[i], robot::kModel.joint_types, &m);
    benchmark::DoNotOptimize(m);
    benchmark::DoNotOptimize(g.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kSamples - 1);
  }
}
BENCHMARK(BM_manip_gradient);

}  // namespace

BENCHMARK_MAIN();
