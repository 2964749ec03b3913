// SPDX-License-Identifier: MIT
// Scenario files for the simulated teleoperation study (docs/study.md, "Scenario files"): the
// robot and its start pose, named poses and the goals the goal-based operator model knows, the
// tasks as portions of phases, the simulated operator population, rates, budgets and the
// controllers to compare.
//
// Tool code: it allocates and reports errors as ScenarioError ("FILE:LINE: what").
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pks/pose.hpp"

namespace pks_study {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A population parameter: uniform in [lo, hi] (lo == hi: fixed).
struct Dist {
  double lo = 0.0;
  double hi = 0.0;
};

// The simulated operators. Each participant draws every parameter once from its distribution
// (docs/study.md explains each and why its range was chosen).
struct Population {
  int participants = 12;
  // Crossover-model gain (McRuer): the operator's proportional gain K (1/s; stick deflection =
  // K * error / cap) times the loop's delay (reaction delay + control period + half the operator
  // period). K tau = pi/2 - phase margin: 0.5..1.0 is a phase margin of 63..33 degrees.
  Dist crossover{0.8, 0.8};
  Dist noise{0.1, 0.1};       // sigma of the stick noise, fraction of full deflection
  Dist noise_tau{0.4, 0.4};   // s, correlation time of that noise (AR(1))
  Dist delay{0.25, 0.25};     // s, the operator acts on the pose seen this long ago
  Dist dwell{0.6, 0.6};       // s without command when switching linear <-> angular
  Dist dead_zone{0.1, 0.1};   // fraction of full deflection read as zero, per stick
  Dist overshoot{0.1, 0.1};   // s the stick stays deflected after the operator sees "there"
  Dist tol_pos{0.015, 0.015}; // m, "close enough" for a position
  Dist tol_ang{0.07, 0.07};   // rad, "close enough" for an orientation
  Dist patience{3.0, 3.0};    // s of too little progress before a detour
  Dist detour{0.1, 0.1};      // m, length of a detour move
  double rotate_first = 0.5;  // probability that an operator fixes orientation first
};

struct NamedPose {
  std::string name;
  pks::Pose world;  // in the scenario's world frame (Fetch: base_link, floor at z = 0)
  int line = 0;
};

struct Phase {
  enum class Kind { kMove, kGripper };
  Kind kind = Kind::kMove;
  std::string name;
  std::string pose;        // kMove: the named pose to reach
  double tol_scale = 1.0;  // kMove: multiplies the operator's tolerances (coarse waypoints)
  bool close = true;       // kGripper: close (grasp) or open (release)
  double seconds = 1.0;    // kGripper: time the operator waits (no motion command)
};

struct Portion {
  std::string name;
  std::vector<Phase> phases;
};

struct Task {
  std::string name;
  std::vector<Portion> portions;
};

// One controller to compare: a kind (a core preset or "ik-target") and parameter overrides.
struct ControllerSpec {
  std::string label;
  std::string kind;
  std::vector<std::pair<std::string, double>> params;  // in file order
};

struct Scenario {
  std::string file;
  std::string name;
  std::string description;
  std::string robot = "fetch_gripper";
  pks::Vec3 root_offset = pks::Vec3::Zero();  // the robot root frame's origin in the world
  std::vector<double> start_q;
  double control_hz = 10.0;
  double record_hz = 20.0;
  double operator_hz = 20.0;
  double plant_hz = 100.0;
  double accel_limit = 4.0;  // rad/s^2, the plant's (the "real" arm's) acceleration limit
  double lin_cap = 0.075;    // m/s per axis
  double ang_cap = 0.2;      // rad/s per axis
  std::int64_t budget_steps = 13000;  // PrediKCS search units per control cycle
  double portion_timeout_s = 300.0;
  int attempts = 2;
  Population population;
  std::vector<NamedPose> poses;  // in definition order
  std::vector<std::string> goals;  // pose names, the goal model's goals in this order
  std::vector<Task> tasks;
  std::vector<ControllerSpec> controllers;

  const NamedPose* find_pose(const std::string& name) const;
  // The pose in the robot's root frame (what controllers and operators use).
  pks::Pose root_pose(const std::string& name) const;
  int plant_ticks_per(double hz) const;  // plant ticks per period of a rate
};

// Reads a scenario file (following `include`s, relative to the including file). Throws
// ScenarioError naming the file and line.
Scenario load_scenario(const std::string& path);
// Parses text; `name` stands for the file in messages, `dir` resolves includes.
Scenario parse_scenario(const std::string& text, const std::string& name, const std::string& dir);

// The controller kinds a ControllerSpec may name, and the parameter keys it may override.
const std::vector<std::string>& controller_kinds();
const std::vector<std::string>& controller_param_keys();
// The default comparison: the seven controllers.
std::vector<ControllerSpec> default_controllers();

}  // namespace pks_study
