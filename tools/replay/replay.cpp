// SPDX-License-Identifier: MIT
#include "replay.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "pks/kinematics.hpp"
#include "pks/plant.hpp"
#include "pks_robots/registry.hpp"
#include "pks_tools/rosbag.hpp"

namespace pks_replay {

namespace {

const pks::RobotModel& fetch() {
  // The recordings' twists are in torso_lift_link; gripper_link is the study's tip.
  const pks::RobotModel* m = pks::robots::find("fetch_gripper");
  if (m == nullptr) throw std::runtime_error("robot fetch_gripper not compiled in");
  return *m;
}

// The operator's command in effect at time t: the last message's twist while it is fresh, else
// none (the recordings hold no zero-twist messages: a gap is a pause).
pks::Vec6 command_at(const Recording& rec, double t, double fresh_s, double* issued) {
  const auto it = std::upper_bound(rec.t.begin(), rec.t.end(), t + 1e-12);
  if (it == rec.t.begin()) return pks::Vec6::Zero();
  const size_t i = static_cast<size_t>(it - rec.t.begin()) - 1;
  if (issued) *issued = rec.t[i];
  if (t - rec.t[i] > fresh_s) return pks::Vec6::Zero();
  return rec.twist[i];
}

bool is_predikcs(const std::string& kind) { return kind.rfind("predikcs", 0) == 0; }

}  // namespace

Recording load_recording(const std::string& path) {
  const std::vector<pks_tools::rosbag::TeleopSample> s = pks_tools::rosbag::read_fetch_teleop(path);
  if (s.size() < 2) throw std::runtime_error(path + ": fewer than two messages");
  Recording r;
  r.name = path.substr(path.rfind('/') == std::string::npos ? 0 : path.rfind('/') + 1);
  const double t0 = s[0].t;
  std::vector<double> gaps;
  for (size_t i = 0; i < s.size(); ++i) {
    const double t = s[i].t - t0;
    if (i > 0 && t < r.t.back()) throw std::runtime_error(path + ": message times go backwards");
    r.t.push_back(t);
    pks_study::Vec7 q;
    pks::Vec6 u;
    for (int j = 0; j < 7; ++j) q(j) = s[i].q[static_cast<size_t>(j)];
    for (int j = 0; j < 6; ++j) u(j) = s[i].twist[static_cast<size_t>(j)];
    r.q.push_back(q);
    r.twist.push_back(u);
    if (i > 0) gaps.push_back(t - r.t[r.t.size() - 2]);
  }
  std::sort(gaps.begin(), gaps.end());
  r.median_interval_s = gaps[gaps.size() / 2];
  return r;
}

ReplayResult replay(const Recording& rec, const pks_study::ControllerSpec& spec_in,
                    const ReplayOptions& opt) {
  const pks::RobotModel& robot = fetch();
  pks_study::ControllerSpec spec = spec_in;
  bool has_model = false;
  for (const auto& kv : spec.params) has_model = has_model || kv.first == "op_model";
  if (is_predikcs(spec.kind) && !has_model) spec.params.emplace_back("op_model", 1.0);  // line
  const double period = std::min(0.2, std::max(0.005, rec.median_interval_s));
  pks_study::ControllerSetup cs;
  cs.spec = spec;
  cs.robot = &robot;
  cs.period_s = period;
  cs.budget_steps = static_cast<std::int64_t>(std::llround(opt.budget_steps_per_s * period));
  cs.seed = opt.seed;
  auto ctl = pks_study::make_controller(cs);
  ctl->set_goals({});

  // Control instants: every message, and zero-twist steps during pauses.
  std::vector<double> ctl_t;
  const double t_end = rec.t.back() + opt.fresh_s;
  for (size_t i = 0; i < rec.t.size(); ++i) {
    ctl_t.push_back(rec.t[i]);
    const double next = i + 1 < rec.t.size() ? rec.t[i + 1] : t_end + 1e-9;
    for (double f = rec.t[i] + opt.fresh_s; f < next; f += opt.idle_control_s) ctl_t.push_back(f);
  }
  pks::PlantLimits L{robot.lower, robot.upper, robot.velocity, robot.joint_types, opt.accel_limit,
                     opt.plant_substep_s};
  pks_study::Vec7 q = rec.q[0], v = pks_study::Vec7::Zero(), qdot = pks_study::Vec7::Zero();
  for (int j = 0; j < 7; ++j)
    if (robot.joint_types[j] == pks::JointType::kContinuous) q(j) = pks::wrap_angle(q(j));
  std::vector<pks_study::Sample> samples;
  ReplayResult res;
  res.recording = rec.name;
  res.controller = spec_in.label;
  // PKS_STUDY_TRACE_DIR (docs/study.md, "Tracing a trial"): one CSV per recording and
  // controller, a row per control cycle, the study's columns with the twist; no result changes.
  std::ofstream trace;
  pks_study::open_trace(rec.name + "_" + spec_in.label, "t,u0,u1,u2,u3,u4,u5", &trace);
  const double rec_dt = 1.0 / opt.record_hz;
  size_t ci = 0;
  long rk = 0;
  double t = 0.0, last_ctl = -period;
  for (;;) {  // bound: the control and record instants, each visited once
    const double tc = ci < ctl_t.size() ? ctl_t[ci] : HUGE_VAL;
    const double tr = static_cast<double>(rk) * rec_dt;
    const double tn = std::min(tc, tr <= t_end ? tr : HUGE_VAL);
    if (!std::isfinite(tn)) break;
    if (tn > t) {
      pks::plant_step_closed<7>(L, qdot, tn - t, &q, &v);
      t = tn;
    }
    if (tr == tn) {
      double issued = 0.0;
      samples.push_back(pks_study::Sample{t, q, command_at(rec, t, opt.fresh_s, &issued)});
      // The recorded joint state at this tick, for the gap to the real arm.
      const auto it = std::upper_bound(rec.t.begin(), rec.t.end(), t + 1e-12);
      const size_t i = it == rec.t.begin() ? 0 : static_cast<size_t>(it - rec.t.begin()) - 1;
      double g = 0.0;
      for (int j = 0; j < 7; ++j)
        g = std::max(g, std::fabs(pks::joint_difference(q(j), rec.q[i](j), robot.joint_types[j])));
      res.max_joint_gap = std::max(res.max_joint_gap, g);
      ++rk;
      continue;
    }
    double issued = t;
    const pks::Vec6 u = command_at(rec, t, opt.fresh_s, &issued);
    const std::int64_t budget = static_cast<std::int64_t>(
        std::llround(opt.budget_steps_per_s * std::min(0.25, t - last_ctl)));
    pks_study::CycleIn in{q.data(), v.data(), u.data(), u.squaredNorm() > 0.0 ? issued : t, t,
                          false, budget};
    pks_study::CycleStats st;
    ctl->step(in, qdot.data(), &st);
    if (trace) {
      trace << t;
      for (int j = 0; j < 6; ++j) trace << ',' << u(j);
      pks_study::trace_row(trace, q.data(), qdot.data(), st);
    }
    last_ctl = t;
    ++res.control_steps;
    ++ci;
  }
  res.metrics = pks_study::measure(samples, robot);
  res.duration_s = t;
  return res;
}

namespace {

pks::Pose fk_pose(const pks_study::Vec7& q) {
  pks::Pose p;
  double rot[9];
  fetch().fk(q.data(), p.p.data(), rot);
  p.R = Eigen::Map<const pks::Mat3>(rot);
  return p;
}

}  // namespace

std::vector<pks_study::OperatorStep> operator_stream(const Recording& rec, const ReplayOptions& opt) {
  std::vector<pks_study::OperatorStep> s;
  for (size_t i = 0; i < rec.t.size(); ++i) {
    pks_study::OperatorStep st;
    st.t = rec.t[i];
    st.pose = fk_pose(rec.q[i]);
    st.u = rec.twist[i];
    s.push_back(st);
    const double next = i + 1 < rec.t.size() ? rec.t[i + 1] : rec.t[i] + opt.fresh_s;
    if (next - rec.t[i] >= opt.fresh_s) {
      st.t = rec.t[i] + opt.fresh_s;
      st.u.setZero();
      s.push_back(st);
    }
  }
  return s;
}

std::vector<pks::Pose> hindsight_goals(const Recording& rec, double pause_s, int max_goals) {
  struct Stop {
    double pause;
    size_t i;
  };
  std::vector<Stop> stops;
  for (size_t i = 0; i + 1 < rec.t.size(); ++i)
    if (rec.t[i + 1] - rec.t[i] >= pause_s) stops.push_back({rec.t[i + 1] - rec.t[i], i});
  stops.push_back({HUGE_VAL, rec.t.size() - 1});
  std::stable_sort(stops.begin(), stops.end(),
                   [](const Stop& a, const Stop& b) { return a.pause > b.pause; });
  std::vector<pks::Pose> goals;
  for (const Stop& st : stops) {
    if (static_cast<int>(goals.size()) >= max_goals) break;
    const pks::Pose p = fk_pose(rec.q[st.i]);
    bool near = false;
    for (const pks::Pose& g : goals)
      near = near || ((g.p - p.p).norm() < 0.05 && pks::rotation_angle(g.R, p.R) < 0.1);
    if (!near) goals.push_back(p);
  }
  return goals;
}

ReplayResult measure_recorded(const Recording& rec, const ReplayOptions& opt) {
  const pks::RobotModel& robot = fetch();
  std::vector<pks_study::Sample> samples;
  const double t_end = rec.t.back() + opt.fresh_s;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) / opt.record_hz;
    if (t > t_end) break;
    const auto it = std::upper_bound(rec.t.begin(), rec.t.end(), t + 1e-12);
    const size_t i = it == rec.t.begin() ? 0 : static_cast<size_t>(it - rec.t.begin()) - 1;
    samples.push_back(pks_study::Sample{t, rec.q[i], command_at(rec, t, opt.fresh_s, nullptr)});
  }
  ReplayResult res;
  res.recording = rec.name;
  res.controller = "recorded (real arm)";
  res.metrics = pks_study::measure(samples, robot);
  res.duration_s = t_end;
  return res;
}

}  // namespace pks_replay
