// SPDX-License-Identifier: MIT
// The closed-form plant equals the substep reference model within 1e-12 rad (positions) and
// 1e-12 rad/s (velocities) over random states, commands, limits and durations.
#include <cmath>
#include <cstdio>
#include <random>

#include "pks/plant.hpp"

#include "pks_cmocka.h"

using namespace pks;

static void test_closed_matches_substeps(void** state) {
  (void)state;
  const std::uint64_t seed = 20261213;
  std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double lower[7], upper[7], vel[7];
  JointType types[7];
  double worst_q = 0.0, worst_v = 0.0;
  for (int trial = 0; trial < 100000; ++trial) {
    for (int j = 0; j < 7; ++j) {
      types[j] = (j % 3 == 2) ? JointType::kContinuous : JointType::kRevolute;
      const double c = 0.5 * U(rng), r = 0.2 + 2.0 * std::fabs(U(rng));
      lower[j] = types[j] == JointType::kContinuous ? -HUGE_VAL : c - r;
      upper[j] = types[j] == JointType::kContinuous ? HUGE_VAL : c + r;
      vel[j] = 0.3 + std::fabs(U(rng));
    }
    const double accel = trial % 2 ? 4.0 : 0.5 + 30.0 * std::fabs(U(rng));
    const double duration = trial % 3 == 0 ? 1.0 : (trial % 3 == 1 ? 0.1 : 0.05 + std::fabs(U(rng)));
    const PlantLimits L{lower, upper, vel, types, accel, 0.01};
    VecN<7> q, v, cmd;
    for (int j = 0; j < 7; ++j) {
      const bool b = types[j] != JointType::kContinuous;
      q(j) = b ? lower[j] + (upper[j] - lower[j]) * 0.5 * (1.0 + U(rng)) : 3.0 * U(rng);
      if (trial % 7 == 0 && b) q(j) = (j % 2) ? upper[j] : lower[j];  // start on a limit
      v(j) = 2.0 * U(rng);
      cmd(j) = 2.0 * U(rng);
      if (trial % 11 == 0) cmd(j) = -v(j);  // full reversal through zero
    }
    VecN<7> q1 = q, v1 = v, q2 = q, v2 = v;
    plant_step_substeps<7>(L, cmd, duration, &q1, &v1);
    plant_step_closed<7>(L, cmd, duration, &q2, &v2);
    for (int j = 0; j < 7; ++j) {
      const double dq = std::fabs(joint_difference(q1(j), q2(j), types[j]));
      const double dv = std::fabs(v1(j) - v2(j));
      worst_q = dq > worst_q ? dq : worst_q;
      worst_v = dv > worst_v ? dv : worst_v;
      if (types[j] != JointType::kContinuous) {
        assert_true(q2(j) >= lower[j] && q2(j) <= upper[j]);
      } else {
        assert_true(q2(j) >= -kPi && q2(j) <= kPi);
      }
    }
  }
  std::printf("worst |dq| %.3g rad, worst |dv| %.3g rad/s over 100000 random steps\n", worst_q, worst_v);
  assert_true(worst_q < 1e-12);
  assert_true(worst_v < 1e-12);
}

static void test_velocity_and_accel_limits(void** state) {
  (void)state;
  double lower[1] = {-10}, upper[1] = {10}, vel[1] = {0.7};
  JointType types[1] = {JointType::kRevolute};
  const PlantLimits L{lower, upper, vel, types, 4.0, 0.01};
  VecN<1> q, v, cmd;
  q << 0.0;
  v << 0.0;
  cmd << 5.0;  // above the 0.7 limit
  plant_step_closed<1>(L, cmd, 0.1, &q, &v);
  assert_true(std::fabs(v(0) - 0.4) < 1e-12);  // 4 rad/s^2 for 0.1 s
  plant_step_closed<1>(L, cmd, 1.0, &q, &v);
  assert_true(std::fabs(v(0) - 0.7) < 1e-12);  // clamped to the velocity limit
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_closed_matches_substeps),
      cmocka_unit_test(test_velocity_and_accel_limits),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
