// SPDX-License-Identifier: MIT
#include "pks_study/closed_loop.hpp"

#include <cmath>

#include "pks/plant.hpp"

namespace pks_study {

pks::Pose fk_pose(const pks::RobotModel& robot, const Vec7& q) {
  pks::Pose p;
  double rot[9];
  robot.fk(q.data(), p.p.data(), rot);
  p.R = Eigen::Map<const pks::Mat3>(rot);
  return p;
}

ClosedLoop::ClosedLoop(const Scenario& sc, const pks::RobotModel& robot, const OperatorParams& op,
                       const SimOperator& oper, const Vec7& q0, bool check_timeout)
    : sc_(&sc),
      robot_(&robot),
      dt_(1.0 / sc.plant_hz),
      op_div_(sc.plant_ticks_per(sc.operator_hz)),
      rec_div_(sc.plant_ticks_per(sc.record_hz)),
      ctl_div_(sc.plant_ticks_per(sc.control_hz)),
      delay_ticks_(static_cast<int>(std::lround(op.delay * sc.plant_hz))),
      check_timeout_(check_timeout),
      oper_(oper),
      q_(q0) {
  limits_ = pks::PlantLimits{robot.lower, robot.upper, robot.velocity, robot.joint_types,
                             sc.accel_limit, dt_};
}

void ClosedLoop::record(const Vec7& q, const pks::Vec6& u, const std::string& phase) {
  samples_.push_back(Sample{time(), q, u});
  phases_.push_back(phase);
  last_record_tick_ = k_;
}

ClosedLoop::Event ClosedLoop::advance(long last_tick) {
  for (;;) {
    if (paused_) {  // step 6 of the paused tick
      paused_ = false;
      pks::plant_step_closed<7>(limits_, qdot_, dt_, &q_, &v_);
      ++k_;
    }
    if (k_ > last_tick) return Event::kEnd;
    const double t = time();
    seen_.push_back(fk_pose(*robot_, q_));
    if (static_cast<int>(seen_.size()) > delay_ticks_ + 1) seen_.pop_front();
    if (k_ % op_div_ == 0) {
      const OperatorCommand cmd = oper_.update(t, seen_.front());
      u_ = cmd.u;
      u_time_ = t;
      event_ = event_ || cmd.gripper_event;
      if (cmd.done) {
        record(q_, pks::Vec6::Zero(), "done");
        return Event::kDone;
      }
    }
    if (check_timeout_ && t - oper_.portion_start() > sc_->portion_timeout_s) {
      record(q_, u_, oper_.phase_name());
      return Event::kTimeout;
    }
    if (k_ % rec_div_ == 0) record(q_, u_, oper_.phase_name());
    paused_ = true;
    if (k_ % ctl_div_ == 0) return Event::kControl;
  }
}

void ClosedLoop::control(TwistController* ctl, CycleStats* stats, std::int64_t budget_steps) {
  CycleIn in{q_.data(), v_.data(), u_.data(), u_time_, time(), event_, budget_steps};
  ctl->step(in, qdot_.data(), stats);
  event_ = false;
  ++cycles_;
}

ClosedLoop ClosedLoop::fork(bool check_timeout) const {
  ClosedLoop f(*sc_, *robot_, OperatorParams(), oper_, q_, check_timeout);
  f.delay_ticks_ = delay_ticks_;
  f.k_ = k_;
  f.paused_ = paused_;
  f.v_ = v_;
  f.qdot_ = qdot_;
  f.u_ = u_;
  f.u_time_ = u_time_;
  f.event_ = event_;
  f.seen_ = seen_;
  if (last_record_tick_ == k_ && !samples_.empty()) {
    f.samples_.push_back(samples_.back());
    f.phases_.push_back(phases_.back());
    f.last_record_tick_ = k_;
  }
  return f;
}

}  // namespace pks_study
