// SPDX-License-Identifier: MIT
// The closed loop of the simulated study, tick by tick: the kinematic arm (pks::plant_step_closed
// at the plant rate with the URDF's limits and the scenario's acceleration limit), the simulated
// operator (who sees the pose of `delay` seconds ago and commands at the operator rate), the
// recorder (t, q, u at the record rate) and a controller at the control rate, which holds its
// output until the next control tick. The one definition of that loop: the study
// (sim.cpp, run_attempt) and the tuner's training runs and forks (tools/tune) run it.
//
// Per plant tick k (t = k dt), in this order:
//   1. the pose at q joins the operator's view (the view is the pose of tick max(0, k - delay));
//   2. at an operator tick the operator updates: twist u (issued at t), gripper event, done
//      (done: the sample (t, q, 0) ends the run, Event::kDone);
//   3. a portion older than the scenario's timeout ends the run (the sample (t, q, u),
//      Event::kTimeout), unless the loop was made without the timeout check;
//   4. at a record tick the sample (t, q, u) and the operator's phase are recorded;
//   5. at a control tick the loop pauses (Event::kControl) for control(), which steps the
//      controller and holds its output;
//   6. the plant integrates the held output over dt, and k advances.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "pks/plant.hpp"
#include "pks/pose.hpp"
#include "pks/robot_model.hpp"
#include "pks_study/controllers.hpp"
#include "pks_study/metrics.hpp"
#include "pks_study/operator.hpp"
#include "pks_study/scenario.hpp"

namespace pks_study {

// The end-effector pose at q (the robot's generated FK). Cost: one FK.
pks::Pose fk_pose(const pks::RobotModel& robot, const Vec7& q);

class ClosedLoop {
 public:
  enum class Event {
    kControl,  // paused at step 5 of a control tick: call control() (or fork()), then advance()
    kDone,     // the operator finished (step 2)
    kTimeout,  // a portion timed out (step 3)
    kEnd,      // the tick limit of advance() was passed
  };

  // The loop at tick 0 with the arm at rest at q0, the operator `oper` (copied: its noise
  // stream and progress are the loop's from here on). The scenario and the robot must outlive
  // the loop.
  ClosedLoop(const Scenario& sc, const pks::RobotModel& robot, const OperatorParams& op,
             const SimOperator& oper, const Vec7& q0, bool check_timeout = true);

  // Runs ticks until an event; from a kControl pause it first finishes that tick (step 6,
  // with the output control() held, or the previous one if control() was not called). kEnd
  // when tick last_tick + 1 would begin (nothing of it done); a later call may go on.
  Event advance(long last_tick);
  // Step 5 at a kControl pause: one controller cycle on the current state (q, v, the newest
  // twist and its issue time, the gripper events since the last cycle), its output held.
  // budget_steps < 0: the controller's configured budget.
  void control(TwistController* ctl, CycleStats* stats, std::int64_t budget_steps = -1);

  // At a kControl pause: a copy of the simulation (arm, held output, operator with its noise
  // stream, the operator's view, pending gripper events) whose record holds only this tick's
  // sample, if one was recorded. The copy continues at step 5 of this tick. O(delay ticks).
  ClosedLoop fork(bool check_timeout) const;

  long tick() const { return k_; }
  double time() const { return static_cast<double>(k_) * dt_; }
  const Vec7& q() const { return q_; }
  const Vec7& v() const { return v_; }
  const Vec7& qdot() const { return qdot_; }  // the output held since the last control()
  bool gripper_event() const { return event_; }  // gripper events since the last control()
  const SimOperator& oper() const { return oper_; }
  const std::vector<Sample>& samples() const { return samples_; }
  const std::vector<std::string>& phases() const { return phases_; }  // per sample
  int cycles() const { return cycles_; }

  // The rates as plant ticks.
  double dt() const { return dt_; }
  int op_div() const { return op_div_; }
  int rec_div() const { return rec_div_; }
  int ctl_div() const { return ctl_div_; }
  int delay_ticks() const { return delay_ticks_; }

 private:
  void record(const Vec7& q, const pks::Vec6& u, const std::string& phase);

  const Scenario* sc_;
  const pks::RobotModel* robot_;
  pks::PlantLimits limits_;
  double dt_;
  int op_div_, rec_div_, ctl_div_, delay_ticks_;
  bool check_timeout_;

  SimOperator oper_;
  long k_ = 0;
  bool paused_ = false;  // at step 5 of tick k_
  Vec7 q_, v_ = Vec7::Zero(), qdot_ = Vec7::Zero();
  pks::Vec6 u_ = pks::Vec6::Zero();
  double u_time_ = 0.0;
  bool event_ = false;
  std::deque<pks::Pose> seen_;  // the poses of the last delay_ticks + 1 ticks, newest last
  int cycles_ = 0;

  std::vector<Sample> samples_;
  std::vector<std::string> phases_;
  long last_record_tick_ = -1;
};

}  // namespace pks_study
