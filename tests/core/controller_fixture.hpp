// SPDX-License-Identifier: MIT
// Shared set-up for the controller tests: the Fetch arm (tip gripper_link), random states
// within limits and random gamepad-like twists, all from a seeded generator.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>

#include "pks/controller.hpp"
#include "pks_robots/fetch_gripper.hpp"

namespace pks_test {

using Profile = pks::ProfileDesktop;
using Ctl = pks::Controller<Profile>;
constexpr int N = Profile::kDof;
using Vec = pks::VecN<N>;

inline const pks::RobotModel* fetch() { return &pks::robots::fetch_gripper::kModel; }

// The controller state is megabytes: tests keep it on the heap (the library never allocates;
// its caller chooses where the state lives).
inline std::unique_ptr<Ctl> make(pks::Preset preset, std::uint64_t seed,
                                 pks::Params* out_params = nullptr) {
  pks::Params p = pks::preset_params(preset);
  p.seed = seed;
  if (out_params) *out_params = p;
  std::unique_ptr<Ctl> c(new Ctl());
  if (c->init(p, fetch()) != pks::CoreStatus::kOk) return nullptr;
  return c;
}

struct Gen {
  explicit Gen(std::uint64_t seed) : rng(seed) {}
  std::mt19937_64 rng;
  double u(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  Vec q_within_limits() {
    const pks::RobotModel* m = fetch();
    Vec q;
    for (int j = 0; j < N; ++j)
      q(j) = m->joint_types[j] == pks::JointType::kContinuous ? u(-3.0 * pks::kPi, 3.0 * pks::kPi)
                                                            : u(m->lower[j], m->upper[j]);
    return q;
  }
  // A gamepad twist: linear or angular mode, capped per axis at 0.075 m/s and 0.2 rad/s.
  pks::Vec6 twist() {
    pks::Vec6 t = pks::Vec6::Zero();
    const bool angular = u(0, 1) < 0.3;
    for (int i = 0; i < 3; ++i) t(angular ? 3 + i : i) = u(-1, 1) * (angular ? 0.2 : 0.075);
    return t;
  }
};

// The Fetch goals the tests use (task endpoints in torso_lift_link, gripper pointing down).
inline void set_test_goals(Ctl* c) {
  pks::Pose g[4];
  const double pts[4][3] = {{0.75, 0.0, -0.55}, {0.3, 0.6, -0.5}, {0.8, -0.4, 0.1}, {0.2, 0.7, 0.1}};
  const pks::Mat3 down = (pks::Mat3() << 0, 0, 1, 0, 1, 0, -1, 0, 0).finished();  // x axis down
  for (int i = 0; i < 4; ++i) {
    g[i].p = pks::Vec3(pts[i][0], pts[i][1], pts[i][2]);
    g[i].R = i < 2 ? down : pks::Mat3::Identity();
  }
  c->operator_model().set_goals(g, 4);
}

// One cycle's input at time `now`: q, measured velocities v (zero when not given), a fresh twist.
inline pks::StepInput<N> input(const Vec& q, const Vec& v, const pks::Vec6& u, double now) {
  pks::StepInput<N> in;
  in.q = q;
  in.v = v;
  in.twist = u;
  in.twist_time_s = now;
  in.now_s = now;
  in.gripper_event = false;
  return in;
}
inline pks::StepInput<N> input(const Vec& q, const pks::Vec6& u, double now) {
  return input(q, Vec::Zero(), u, now);
}

// A budget of n search units.
inline pks::Budget steps(std::int64_t n) {
  pks::Budget b;
  b.steps = n;
  return b;
}

}  // namespace pks_test
