// SPDX-License-Identifier: MIT
// Simulated gamepad operators (docs/study.md, "Simulated operators"). They are NOT the
// controllers' operator model: each has its own gain, stick noise, reaction delay, mode-switch
// dwell, dead zone, release lag (overshoot), tolerances, patience and detour habit, and works
// closed-loop on the arm's actual end-effector pose as seen `delay` seconds ago.
//
// Commands are what a gamepad gives: linear OR angular mode (one at a time; switching costs a
// dwell with no command), one stick for x/y and one for z, per-axis caps. The task is a list of
// portions of phases: move to a named pose (orientation first or position first, by habit), or
// operate the gripper (a gripper event, then a wait with no command).
#pragma once

#include <cstdint>
#include <string>

#include "pks/pose.hpp"
#include "pks/rng.hpp"
#include "pks_study/scenario.hpp"

namespace pks_study {

// A seed from a list of integers (splitmix64 over them): independent streams per participant,
// task, attempt and purpose, the same whatever the thread schedule.
inline std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0,
                              std::uint64_t d = 0) {
  std::uint64_t x = 0x9e3779b97f4a7c15ULL;
  const std::uint64_t v[4] = {a, b, c, d};
  for (std::uint64_t w : v) {
    x ^= w + 0x9e3779b97f4a7c15ULL + (x << 6) + (x >> 2);
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    x ^= x >> 31;
  }
  return x;
}

struct OperatorParams {
  double crossover = 0.8, noise = 0.1, noise_tau = 0.4, delay = 0.25, dwell = 0.6,
         dead_zone = 0.1, overshoot = 0.1, tol_pos = 0.015, tol_ang = 0.07, patience = 3.0,
         detour = 0.1;
  bool rotate_first = false;
};

// Participant i's parameters: every population distribution drawn once, from a generator seeded
// by (seed, i) alone, so a participant is the same person with every controller.
OperatorParams draw_operator(const Population& pop, std::uint64_t seed, int participant);

struct OperatorCommand {
  pks::Vec6 u = pks::Vec6::Zero();
  bool gripper_event = false;
  bool done = false;
};

class SimOperator {
 public:
  // task: one of sc.tasks; period_s: the operator's update period; seed: its noise.
  SimOperator(const OperatorParams& p, const Scenario& sc, const Task& task, double period_s,
              std::uint64_t seed);

  // One update at time t, given the end-effector pose the operator sees (root frame).
  OperatorCommand update(double t, const pks::Pose& seen);

  int portion() const { return portion_; }
  double portion_start() const { return portion_t0_; }
  const std::string& portion_name() const;
  std::string phase_name() const;
  int detours() const { return detours_; }
  int mode_switches() const { return switches_; }
  double gain() const { return gain_; }

 private:
  enum class Mode { kNone, kLinear, kAngular };
  const Phase& phase() const;
  void next_phase(double t);
  pks::Vec6 stick(Mode m, const pks::Vec3& e, double tol);
  void reset_progress(double t, double err);

  OperatorParams p_;
  const Scenario* sc_;
  const Task* task_;
  double period_;
  pks::Rng rng_;
  double ar_ = 0.0;  // AR(1) coefficient of the stick noise
  double gain_ = 1.0;  // 1/s, from the crossover parameter
  pks::Vec6 noise_ = pks::Vec6::Zero();

  int portion_ = 0, phase_ = 0;
  double portion_t0_ = 0.0;
  bool done_ = false;
  bool phase_started_ = false;
  double phase_t0_ = 0.0;
  pks::Pose target_;

  Mode stick_mode_ = Mode::kNone;  // the mode the gamepad is in
  bool mode_active_ = false;       // pushing the sticks in that mode toward the current goal
  double busy_until_ = -1.0;       // switching mode
  double other_at_start_ = 0.0;    // the other mode's error when this one began
  bool releasing_ = false;
  double release_until_ = 0.0;
  pks::Vec6 last_u_ = pks::Vec6::Zero();

  bool detour_ = false;
  pks::Pose detour_target_;
  double ref_t_ = 0.0, ref_err_ = 0.0, expected_ = 0.0;  // progress check
  int detours_ = 0, switches_ = 0;
};

}  // namespace pks_study
