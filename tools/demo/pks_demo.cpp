// SPDX-License-Identifier: MIT
// pks-demo: the Fetch arm follows a scripted operator twist from the authors' start pose, once
// per controller, and prints how well each follows it. The script reaches down and back toward
// the base, where the elbow limit stops min-norm (../shared/notes/fetch-task-geometry.md).
//
// Usage: pks-demo [--seconds S] [--budget-steps N]
// Control at 10 Hz as in the paper's study; PrediKCS searches N rollout steps per cycle.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "pks/controller.hpp"
#include "pks_robots/fetch_gripper.hpp"

using namespace pks;
using Profile = ProfileDesktop;
constexpr int N = Profile::kDof;
using Vec = VecN<N>;

namespace {

// A simple gamepad operator: one mode at a time (angular until the gripper points down, then
// linear), per-axis caps 0.075 m/s and 0.2 rad/s, proportional toward each waypoint in turn.
// Waypoints (torso_lift_link): above a cube on the floor 0.45 m in front of base_link, then
// 0.20 m above the floor (../shared/notes/fetch-task-geometry.md), then back up.
struct Operator {
  int wp = 0;
  Vec6 command(const Pose& ee, const Pose* wps, int n) {
    Vec6 u = Vec6::Zero();
    if (wp >= n) return u;
    const Vec6 d = twist_toward(ee, wps[wp]);
    const double lin = d.head<3>().norm(), ang = d.tail<3>().norm();
    if (lin < 0.01 && ang < 0.05) {
      ++wp;
      return u;
    }
    if (ang >= 0.05) {
      for (int i = 0; i < 3; ++i) u(3 + i) = std::fmax(-0.2, std::fmin(0.2, 1.5 * d(3 + i)));
    } else {
      for (int i = 0; i < 3; ++i) u(i) = std::fmax(-0.075, std::fmin(0.075, 1.5 * d(i)));
    }
    return u;
  }
};

constexpr double kBaseToTorsoX = 0.086875, kBaseToTorsoZ = 0.37743;  // fetch.urdf, torso at 0

void waypoints(Pose* w) {
  Mat3 down;
  down << 0, 0, 1, 0, 1, 0, -1, 0, 0;  // gripper x axis pointing down
  const double x = 0.45 + kBaseToTorsoX;
  w[0].p = Vec3(x, 0.0, 0.45 - kBaseToTorsoZ);
  w[1].p = Vec3(x, 0.0, 0.20 - kBaseToTorsoZ);
  w[2].p = Vec3(x, 0.0, 0.45 - kBaseToTorsoZ);
  for (int i = 0; i < 3; ++i) w[i].R = down;
}

struct Result {
  double local_error = 0.0;  // sum of squared eq. 22 distances, ideal vs actual
  double path = 0.0;         // sum of eq. 22 distances between consecutive poses
  int high_error = 0;        // steps with a distance above 0.02
  double worst = 0.0;
  double final_err = 0.0;  // waypoints reached
  Vec q;
};

Result run(Preset preset, double seconds, long budget_steps, bool print_rows) {
  Params p = preset_params(preset);
  p.seed = 1;
  std::unique_ptr<Controller<Profile>> c(new Controller<Profile>());
  if (c->init(p, &robots::fetch_gripper::kModel) != CoreStatus::kOk) {
    std::fprintf(stderr, "pks-demo: init failed for preset %d\n", static_cast<int>(preset));
    std::exit(1);
  }
  Vec q;
  q << 0, -1.0, 0, 0.95, 0, 1.06, 0;  // the authors' start pose (torso 0)
  Vec v = Vec::Zero();
  const Chain<N>& ch = c->chain();
  const PlantLimits L = ch.plant_limits(p.accel_limit, 0.01);
  Pose wps[3];
  waypoints(wps);
  c->operator_model().set_goals(&wps[1], 1);
  Operator op;
  Result r;
  const int cycles = static_cast<int>(std::lround(seconds / p.period_s));
  for (int i = 0; i < cycles; ++i) {
    const double t = i * p.period_s;
    StepInput<N> in;
    in.q = q;
    in.v = v;
    {
      Pose ee;
      Jacobian<N> J0;
      ch.kinematics(q, &ee, &J0);
      in.twist = op.command(ee, wps, 3);
    }
    in.twist_time_s = t;
    in.now_s = t;
    in.gripper_event = false;
    Budget b;
    b.steps = budget_steps;
    StepOutput<N> out;
    c->step(in, b, &out);
    Pose before, after;
    Jacobian<N> J;
    ch.kinematics(q, &before, &J);
    plant_step_closed<N>(L, out.qdot, p.period_s, &q, &v);  // the "real" arm
    ch.kinematics(q, &after, &J);
    const Pose ideal = apply_twist(before, in.twist, p.period_s);
    const double e = pose_distance(after, ideal);
    r.local_error += e * e;
    r.path += pose_distance(before, after);
    r.high_error += e > 0.02 ? 1 : 0;
    r.worst = std::fmax(r.worst, e);
    if (op.wp >= 3) break;
    if (print_rows && i % 50 == 49)
      std::printf("    t=%5.1fs  ee=(%6.3f %6.3f %6.3f)  err=%.4f  elbow=%6.3f  flags=0x%02x\n", t + p.period_s,
                  after.p(0), after.p(1), after.p(2), e, q(3), out.flags);
  }
  r.q = q;
  r.final_err = op.wp;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 120.0;
  long budget = 3000;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--budget-steps") && i + 1 < argc) {
      budget = std::atol(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: pks-demo [--seconds S] [--budget-steps N]\n");
      return 2;
    }
  }
  std::printf("predikcs demo: Fetch arm (torso_lift_link -> gripper_link), start pose "
              "[0 -1.0 0 0.95 0 1.06 0], 10 Hz control, at most %.0f s.\n"
              "A gamepad operator turns the gripper down, reaches 0.20 m above a cube on the floor "
              "0.45 m in front of the base\n(where the elbow limit stops min-norm), and lifts again. "
              "PrediKCS: %ld rollout steps per cycle, the cube as its goal.\n\n", seconds, budget);
  struct Row { const char* name; Preset p; };
  const Row rows[] = {{"min-norm", Preset::kMinNorm},
                      {"damped least squares", Preset::kDamped},
                      {"gradient projection", Preset::kGradientProjection},
                      {"PrediKCT", Preset::kPrediKCT},
                      {"PrediKCS short horizon", Preset::kPrediKCSShort},
                      {"PrediKCS long horizon", Preset::kPrediKCSLong}};
  Result res[6];
  for (int i = 0; i < 6; ++i) {
    std::printf("  %s\n", rows[i].name);
    res[i] = run(rows[i].p, seconds, budget, true);
  }
  std::printf("\n  %-24s %12s %12s %12s %10s %10s\n", "controller", "local error", "path dist",
              "worst step", "err>0.02", "waypoints");
  for (int i = 0; i < 6; ++i)
    std::printf("  %-24s %12.4f %12.3f %12.4f %10d %8.0f/3\n", rows[i].name, res[i].local_error,
                res[i].path, res[i].worst, res[i].high_error, res[i].final_err);
  std::printf("\n  local error: sum over cycles of the squared eq. 22 distance between the pose the "
              "twist asked for and the pose reached.\n");
  return 0;
}
