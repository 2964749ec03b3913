// SPDX-License-Identifier: MIT
// PrediKCT (core/include/pks/predikct.hpp) against a reference: the straightforward build of
// the same tree (one Chain::evaluate and manipulability_gradient() per MC node, one
// Chain::evaluate and transition_reward() per candidate, the whole state in every node), which is
// what predikct.hpp computed before it shared work between nodes. The shared-work tree must give
// the same joint velocity, the same nullspace vector, the same pool use and leave the generator in
// the same state, bit for bit, over random states, commands, operator models, tree shapes and
// damping settings, singular configurations included. Also: the pool's bounds.
//
// Usage: test_predikct [decisions]   (default 2000)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "pks/predikct.hpp"
#include "pks_robots/fetch_gripper.hpp"

#include "pks_cmocka.h"

using namespace pks;

namespace {

long g_decisions = 2000;

// The reference: predikct.hpp's decide() as it was before the shared-work version (heap pool).
template <class Profile>
class ReferenceTree {
 public:
  static constexpr int N = Profile::kDof;
  using Vec = VecN<N>;
  using OpModel = OperatorModel<Profile::kMaxGoals>;

  void init(const Params& p, const Chain<N>* chain) {
    p_ = p;
    chain_ = chain;
    layer_dt_ = p.tree_window_s / p.tree_depth;
    plant_ = chain->plant_limits(p.tree_accel_limit, p.plant_substep_s);
    z_prev_.setZero();
    const int mc = predikct_mc_nodes(p.tree_depth, p.branch_q, p.branch_u);
    mc_.resize(static_cast<size_t>(mc));
    cand_.resize(static_cast<size_t>(mc * p.branch_q));
  }

  Vec decide(const Vec& q, const Vec& v, const Vec6& u, const OpModel& op, Rng* rng) {
    int n_mc = 1;
    mc_[0] = McNode{q, v, u, z_prev_, -1, 0, 0.0};
    int n_cand = 0;
    ChainEval<N> ev;
    ChainEval<N> ev_next;
    Vec grad = Vec::Zero();
    int grad_state = -2;
    for (int i = 0; i < n_mc; ++i) {
      McNode& node = mc_[i];
      if (node.parent_cand != grad_state) {
        chain_->evaluate(node.q, p_.damping_max, p_.damping_manip_threshold, &ev);
        grad = manipulability_gradient<N>(ev.J(), chain_->types());
        grad_state = node.parent_cand;
      }
      node.first_cand = n_cand;
      const bool leaf = node.layer == p_.tree_depth - 1;
      for (int c = 0; c < p_.branch_q; ++c) {
        Cand& cd = cand_[n_cand];
        if (c == 0) {
          cd.z = node.z_prev;
        } else {
          for (int j = 0; j < N; ++j) {
            const double mean = 0.5 * (node.z_prev(j) + grad(j));
            const double d = node.z_prev(j) - grad(j);
            cd.z(j) = mean + std::sqrt(0.5 * d * d) * rng->normal();
          }
        }
        cd.qdot = ev.P.solve_with_nullspace(node.u, cd.z);
        cd.q_next = node.q;
        cd.v_next = node.v;
        plant_step_closed<N>(plant_, cd.qdot, layer_dt_, &cd.q_next, &cd.v_next);
        chain_->evaluate(cd.q_next, p_.damping_max, p_.damping_manip_threshold, &ev_next);
        const Vec dv = cd.qdot - node.v;
        cd.reward = transition_reward<N>(*chain_, p_.tree_reward, ev.pose, node.u, layer_dt_,
                                         ev_next, cd.q_next) +
                    p_.tree_reward.acceleration * dv.squaredNorm();
        cd.value_up = 0.0;
        cd.first_child = -1;
        if (!leaf) {
          cd.first_child = n_mc;
          for (int b = 0; b < p_.branch_u; ++b) {
            const int goal = op.sample_goal(rng);
            const Vec6 un = op.sample_command(ev_next.pose, goal, rng);
            mc_[n_mc] = McNode{cd.q_next, cd.v_next, un, cd.z, n_cand, node.layer + 1, 0.0};
            ++n_mc;
          }
        }
        ++n_cand;
      }
    }
    for (int i = n_mc - 1; i >= 0; --i) {
      McNode& node = mc_[i];
      double best = -HUGE_VAL;
      for (int c = 0; c < p_.branch_q; ++c) {
        Cand& cd = cand_[node.first_cand + c];
        if (cd.first_child >= 0) {
          double s = 0.0;
          for (int b = 0; b < p_.branch_u; ++b) s += mc_[cd.first_child + b].value;
          cd.value_up = p_.tree_gamma * s / p_.branch_u;
        }
        const double val = cd.reward + cd.value_up;
        if (val > best) best = val;
      }
      node.value = best;
    }
    int best_c = 0;
    double best_val = -HUGE_VAL;
    for (int c = 0; c < p_.branch_q; ++c) {
      const Cand& cd = cand_[c];
      const double val = cd.reward + cd.value_up;
      if (val > best_val) {
        best_val = val;
        best_c = c;
      }
    }
    z_prev_ = cand_[best_c].z;
    nodes_used_ = n_mc;
    cands_used_ = n_cand;
    return cand_[best_c].qdot;
  }

  const Vec& nullspace_vector() const { return z_prev_; }
  int nodes_used() const { return nodes_used_; }
  int candidates_used() const { return cands_used_; }

 private:
  struct McNode {
    Vec q = Vec::Zero(), v = Vec::Zero();
    Vec6 u = Vec6::Zero();
    Vec z_prev = Vec::Zero();
    int parent_cand = -1;
    int layer = 0;
    double value = 0.0;
    int first_cand = 0;
  };
  struct Cand {
    Vec z = Vec::Zero(), qdot = Vec::Zero(), q_next = Vec::Zero(), v_next = Vec::Zero();
    double reward = 0.0, value_up = 0.0;
    int first_child = -1;
  };
  Params p_;
  const Chain<N>* chain_ = nullptr;
  PlantLimits plant_ = {};
  double layer_dt_ = 0.0;
  Vec z_prev_ = Vec::Zero();
  std::vector<McNode> mc_;
  std::vector<Cand> cand_;
  int nodes_used_ = 0, cands_used_ = 0;
};

template <int N>
bool same_bits(const VecN<N>& a, const VecN<N>& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * N) == 0;
}

template <class Profile>
void compare_run(std::uint64_t seed, int decisions, long* compared) {
  constexpr int N = Profile::kDof;
  using Vec = VecN<N>;
  std::mt19937_64 gen(seed);
  auto uni = [&gen](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(gen);
  };
  const RobotModel* model = &robots::fetch_gripper::kModel;
  Chain<N> chain;
  assert_true(chain.init(model));

  Params p = preset_params(Preset::kPrediKCT);
  p.tree_depth = 1 + static_cast<int>(gen() % Profile::kMaxTreeDepth);
  p.branch_q = 1 + static_cast<int>(gen() % Profile::kMaxBranchQ);
  p.branch_u = 1 + static_cast<int>(gen() % Profile::kMaxBranchU);
  p.tree_window_s = uni(0.2, 1.5);
  p.tree_gamma = uni(0.5, 1.0);
  p.tree_reward.acceleration = gen() % 2 ? -1.0 : 0.0;
  p.op_model = gen() % 2 ? OperatorModelKind::kGoal : OperatorModelKind::kLine;
  // Damping: the default, none (a singular J then has no factorization), or strong.
  const int damping = static_cast<int>(gen() % 3);
  if (damping == 1) p.damping_max = 0.0;
  if (damping == 2) p.damping_manip_threshold = 0.08;
  assert_true(PrediKCT<Profile>::fits(p));

  OperatorModel<Profile::kMaxGoals> op;
  op.configure(p);
  op.reset_commands();
  Pose goals[3];
  for (int g = 0; g < 3; ++g) {
    goals[g].p = Vec3(uni(0.2, 0.9), uni(-0.6, 0.6), uni(-0.3, 0.5));
    goals[g].R = rotation_exp(Vec3(uni(-1, 1), uni(-1, 1), uni(-1, 1)));
  }
  assert_true(op.set_goals(goals, 3));

  std::unique_ptr<PrediKCT<Profile>> tree(new PrediKCT<Profile>());
  std::unique_ptr<ReferenceTree<Profile>> ref(new ReferenceTree<Profile>());
  tree->init(p, &chain);
  ref->init(p, &chain);
  Rng rng_a(seed ^ 0x9e37ULL), rng_b(seed ^ 0x9e37ULL);

  for (int d = 0; d < decisions; ++d) {
    Vec q, v;
    const int kind = d % 5;
    for (int j = 0; j < N; ++j) {
      const double lo = std::isfinite(model->lower[j]) ? model->lower[j] : -3.0;
      const double hi = std::isfinite(model->upper[j]) ? model->upper[j] : 3.0;
      q(j) = uni(lo, hi);
      v(j) = d % 3 == 0 ? 0.0 : uni(-1.0, 1.0) * model->velocity[j];
    }
    if (kind == 1) q.setZero();  // the Fetch's stretched-out, singular configuration
    if (kind == 2) {
      for (int j = 0; j < N; ++j) {  // at (or just inside) a limit
        if (std::isfinite(model->upper[j]) && gen() % 2) q(j) = model->upper[j] - uni(0.0, 0.05);
      }
    }
    Vec6 u;
    for (int i = 0; i < 6; ++i) u(i) = uni(-0.2, 0.2);
    if (kind == 3) u.setZero();
    Pose ee;
    Jacobian<N> J;
    chain.kinematics(q, &ee, &J);
    op.observe(ee, u);
    const Vec a = tree->decide(q, v, u, op, &rng_a);
    const Vec b = ref->decide(q, v, u, op, &rng_b);
    if (!same_bits<N>(a, b) || !same_bits<N>(tree->nullspace_vector(), ref->nullspace_vector())) {
      std::printf("seed %llu decision %d (depth %d, |Q| %d, |U| %d, damping %d): differ\n",
                  static_cast<unsigned long long>(seed), d, p.tree_depth, p.branch_q,
                  p.branch_u, damping);
      for (int j = 0; j < N; ++j) std::printf("  %.17g %.17g\n", a(j), b(j));
      fail();
    }
    assert_int_equal(tree->nodes_used(), ref->nodes_used());
    assert_int_equal(tree->candidates_used(), ref->candidates_used());
    ++*compared;
  }
  // The generators drew the same numbers in the same order.
  assert_true(rng_a.next_u64() == rng_b.next_u64());
}

void test_same_as_reference_desktop(void** state) {
  (void)state;
  long compared = 0;
  for (std::uint64_t s = 1; s <= 24; ++s)
    compare_run<ProfileDesktop>(s, static_cast<int>(g_decisions / 8 + 1), &compared);
  std::printf("desktop: %ld decisions, identical\n", compared);
}

void test_same_as_reference_mcu(void** state) {
  (void)state;
  long compared = 0;
  for (std::uint64_t s = 101; s <= 116; ++s)
    compare_run<ProfileMcu>(s, static_cast<int>(g_decisions / 4 + 1), &compared);
  std::printf("mcu: %ld decisions, identical\n", compared);
}

// The pool: a full tree at the profile's maximum uses exactly the static capacity, whose sizes
// are the closed forms of the header.
template <class Profile>
void pool_bounds() {
  using T = PrediKCT<Profile>;
  constexpr int d = Profile::kMaxTreeDepth, bq = Profile::kMaxBranchQ, bu = Profile::kMaxBranchU;
  int mc = 0, layer = 1;
  for (int l = 0; l < d; ++l) {
    mc += layer;
    layer *= bq * bu;
  }
  assert_int_equal(T::kMaxMc, mc);
  assert_int_equal(T::kMaxCand, mc * bq);
  assert_int_equal(T::kMaxStates, 1 + (mc - layer / (bq * bu)) * bq);
  Chain<Profile::kDof> chain;
  assert_true(chain.init(&robots::fetch_gripper::kModel));
  Params p = preset_params(Preset::kPrediKCT);
  p.tree_depth = d;
  p.branch_q = bq;
  p.branch_u = bu;
  std::unique_ptr<T> tree(new T());
  tree->init(p, &chain);
  OperatorModel<Profile::kMaxGoals> op;
  op.configure(p);
  op.reset_commands();
  Rng rng(5);
  VecN<Profile::kDof> q;
  q << 0, -1.0, 0, 0.95, 0, 1.06, 0;
  Vec6 u;
  u << 0.0, 0.0, -0.075, 0, 0, 0;
  tree->decide(q, VecN<Profile::kDof>::Zero(), u, op, &rng);
  assert_int_equal(tree->nodes_used(), T::kMaxMc);
  assert_int_equal(tree->candidates_used(), T::kMaxCand);
  assert_int_equal(tree->states_used(), T::kMaxStates);
}

void test_pool_bounds(void** state) {
  (void)state;
  pool_bounds<ProfileDesktop>();
  pool_bounds<ProfileMcu>();
  // The defaults (depth 4, |Q| 3, |U| 2) on the desktop profile: the sizes the docs quote.
  assert_int_equal(PrediKCT<ProfileDesktop>::kMaxMc, 259);
  assert_int_equal(PrediKCT<ProfileDesktop>::kMaxCand, 777);
  assert_int_equal(PrediKCT<ProfileDesktop>::kMaxStates, 130);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) g_decisions = std::strtol(argv[1], nullptr, 10);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_same_as_reference_desktop),
      cmocka_unit_test(test_same_as_reference_mcu),
      cmocka_unit_test(test_pool_bounds),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
