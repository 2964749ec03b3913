// SPDX-License-Identifier: MIT
#include "pks_study/sim.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "pks_robots/registry.hpp"
#include "pks_study/closed_loop.hpp"
#include "pks_study/controllers.hpp"

namespace pks_study {

namespace {

const pks::RobotModel& robot_of(const Scenario& sc) {
  const pks::RobotModel* m = pks::robots::find(sc.robot.c_str());
  if (m == nullptr) throw ScenarioError(sc.file + ": unknown robot '" + sc.robot + "'");
  return *m;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void open_trace(const std::string& name, const std::string& lead, std::ofstream* out) {
  const char* dir = std::getenv("PKS_STUDY_TRACE_DIR");
  if (dir == nullptr) return;
  const std::string f = std::string(dir) + "/" + name + ".csv";
  out->open(f);
  if (!*out) throw std::runtime_error("PKS_STUDY_TRACE_DIR: cannot write " + f);
  *out << lead;
  for (int j = 0; j < 7; ++j) *out << ",q" << j;
  for (int j = 0; j < 7; ++j) *out << ",qdot" << j;
  for (int j = 0; j < 7; ++j) *out << ",target" << j;
  *out << ",task_scale,manipulability,flags\n";
  out->precision(6);
}

void trace_row(std::ostream& out, const double* q, const double* qdot, const CycleStats& st) {
  for (int j = 0; j < 7; ++j) out << ',' << q[j];
  for (int j = 0; j < 7; ++j) out << ',' << qdot[j];
  for (int j = 0; j < 7; ++j) out << ',' << st.target[j];
  out << ',' << st.task_scale << ',' << st.manipulability << ',' << st.flags << '\n';
}

AttemptResult run_attempt(const Scenario& sc, const OperatorParams& op, int task,
                          const ControllerSpec& spec, std::uint64_t seed, int participant,
                          int attempt) {
  const pks::RobotModel& robot = robot_of(sc);
  const std::uint64_t p = static_cast<std::uint64_t>(participant);
  const std::uint64_t tk = static_cast<std::uint64_t>(task);
  const std::uint64_t at = static_cast<std::uint64_t>(attempt);
  ControllerSetup cs;
  cs.spec = spec;
  cs.robot = &robot;
  cs.period_s = 1.0 / sc.control_hz;
  cs.budget_steps = sc.budget_steps;
  cs.seed = mix_seed(seed, 0xc0171ULL, p, tk * 16 + at);
  auto ctl = make_controller(cs);
  std::vector<pks::Pose> goals;
  for (const std::string& g : sc.goals) goals.push_back(sc.root_pose(g));
  ctl->set_goals(goals);

  const double dt = 1.0 / sc.plant_hz;
  const int op_div = sc.plant_ticks_per(sc.operator_hz);
  Vec7 q0;
  for (int j = 0; j < 7; ++j) q0(j) = sc.start_q[j];
  ClosedLoop loop(sc, robot, op,
                  SimOperator(op, sc, sc.tasks[task], op_div * dt,
                              mix_seed(seed, 0x09e7ULL, p, tk * 16 + at)),
                  q0);
  double last_target[7] = {0, 0, 0, 0, 0, 0, 0};
  bool have_target = false;
  // PKS_STUDY_TRACE_DIR (docs/study.md, "Tracing a trial"): one CSV per attempt, a row per
  // control cycle, for looking at what a controller did; it changes no result.
  std::ofstream trace;
  open_trace("p" + std::to_string(participant) + "_" + sc.tasks[task].name + "_" + spec.label +
                 "_a" + std::to_string(attempt),
             "t,phase", &trace);
  AttemptResult res;
  const long max_ticks = static_cast<long>(std::ceil(
      (sc.portion_timeout_s * static_cast<double>(sc.tasks[task].portions.size()) + 1.0) * sc.plant_hz));
  for (;;) {
    const ClosedLoop::Event ev = loop.advance(max_ticks);
    if (ev == ClosedLoop::Event::kDone || ev == ClosedLoop::Event::kTimeout) {
      res.success = ev == ClosedLoop::Event::kDone;
      if (!res.success) res.failed_portion = loop.oper().portion_name();
      res.duration_s = loop.time();
    }
    if (ev != ClosedLoop::Event::kControl) break;
    CycleStats st;
    loop.control(ctl.get(), &st);
    if (trace) {
      trace << loop.time() << ',' << loop.oper().phase_name();
      trace_row(trace, loop.q().data(), loop.qdot().data(), st);
    }
    res.search_units += st.search_units;
    ++res.cycles;
    res.scaled_cycles += st.nullspace_scaled ? 1 : 0;
    if (st.has_target) {
      bool same = have_target;
      for (int j = 0; j < 7; ++j) same = same && st.target[j] == last_target[j];
      res.target_switches += same ? 0 : 1;
      for (int j = 0; j < 7; ++j) last_target[j] = st.target[j];
      have_target = true;
    }
  }
  res.samples = loop.samples();
  res.phase = loop.phases();
  const SimOperator& oper = loop.oper();
  res.detours = oper.detours();
  res.mode_switches = oper.mode_switches();
  return res;
}

namespace {
// Folds the bits of every sample into an FNV-1a hash (TrialResult::trajectory).
void hash_samples(const std::vector<Sample>& samples, std::uint64_t* h) {
  auto word = [h](double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    for (int i = 0; i < 8; ++i) {
      *h ^= (b >> (8 * i)) & 0xffu;
      *h *= 0x100000001b3ULL;
    }
  };
  for (const Sample& s : samples) {
    word(s.t);
    for (int j = 0; j < 7; ++j) word(s.q(j));
    for (int j = 0; j < 6; ++j) word(s.u(j));
  }
}

// The simulated operator's stream of one attempt for the prediction measure: every recorded
// sample (the record rate is the operator's in the shipped scenarios), observed at the control
// instants as the controller observes, a gripper event where a gripper phase begins.
std::vector<OperatorStep> operator_stream(const Scenario& sc, int task, const AttemptResult& ar,
                                          const pks::RobotModel& robot) {
  std::vector<std::string> gripper;
  for (const Portion& po : sc.tasks[static_cast<size_t>(task)].portions)
    for (const Phase& ph : po.phases)
      if (ph.kind == Phase::Kind::kGripper) gripper.push_back(po.name + "/" + ph.name);
  std::vector<OperatorStep> s;
  const double ctl_dt = 1.0 / sc.control_hz;
  double next_ctl = 0.0;
  for (size_t i = 0; i < ar.samples.size(); ++i) {
    OperatorStep st;
    st.t = ar.samples[i].t;
    st.pose = fk_pose(robot, ar.samples[i].q);
    st.u = ar.samples[i].u;
    const bool in_gripper =
        std::find(gripper.begin(), gripper.end(), ar.phase[i]) != gripper.end();
    st.gripper_event = in_gripper && (i == 0 || ar.phase[i - 1] != ar.phase[i]);
    st.observe = st.t >= next_ctl - 1e-9;
    while (next_ctl <= st.t + 1e-9) next_ctl += ctl_dt;  // bound: one control period per sample
    s.push_back(st);
  }
  return s;
}

}  // namespace

TrialResult run_trial(const Scenario& sc, const OperatorParams& op, int task, int controller,
                      std::uint64_t seed, int participant, const PredictionOptions* prediction) {
  const auto t0 = std::chrono::steady_clock::now();
  const pks::RobotModel& robot = robot_of(sc);
  TrialResult tr;
  tr.participant = participant;
  tr.task = task;
  tr.controller = controller;
  std::vector<AttemptResult> failed;
  for (int a = 0; a < sc.attempts; ++a) {
    AttemptResult ar = run_attempt(sc, op, task, sc.controllers[controller], seed, participant, a);
    hash_samples(ar.samples, &tr.trajectory);
    tr.detours += ar.detours;
    tr.mode_switches += ar.mode_switches;
    tr.search_units += ar.search_units;
    tr.cycles += ar.cycles;
    tr.scaled_cycles += ar.scaled_cycles;
    tr.target_switches += ar.target_switches;
    if (prediction != nullptr) {
      std::vector<pks::Pose> goals;
      for (const std::string& g : sc.goals) goals.push_back(sc.root_pose(g));
      PredictionOptions po = *prediction;
      po.seed = mix_seed(seed, 0x9ed1c7ULL, static_cast<std::uint64_t>(participant),
                         static_cast<std::uint64_t>(task * 16 + a));
      const PredictionSums ps = evaluate_prediction(operator_stream(sc, task, ar, robot), goals, po);
      if (tr.prediction.sum.empty()) tr.prediction = ps;
      else tr.prediction.add(ps);
    }
    if (ar.success) {
      tr.success = true;
      tr.time_s = ar.duration_s;
      tr.metrics = measure(ar.samples, robot);
      break;
    }
    ++tr.failures;
    failed.push_back(std::move(ar));
  }
  if (!tr.success) {
    // Every attempt failed: the failed trajectories, concatenated (no step joins them).
    for (const AttemptResult& ar : failed) {
      const TrajectoryMetrics m = measure(ar.samples, robot);
      tr.time_s += ar.duration_s;
      tr.metrics.path += m.path;
      tr.metrics.joint += m.joint;
      tr.metrics.local_error += m.local_error;
      tr.metrics.idle += m.idle;
      tr.metrics.errors.insert(tr.metrics.errors.end(), m.errors.begin(), m.errors.end());
    }
  }
  tr.wall_s = seconds_since(t0);
  return tr;
}

std::vector<Reachability> check_scenario_reachable(const Scenario& sc, bool throw_if_unreachable) {
  const pks::RobotModel& robot = robot_of(sc);
  std::vector<std::string> names;
  auto add = [&](const std::string& n) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  };
  for (const Task& t : sc.tasks)
    for (const Portion& p : t.portions)
      for (const Phase& ph : p.phases)
        if (ph.kind == Phase::Kind::kMove) add(ph.pose);
  for (const std::string& g : sc.goals) add(g);
  Vec7 q0;
  for (int j = 0; j < 7; ++j) q0(j) = sc.start_q[j];
  std::vector<Reachability> out;
  for (size_t i = 0; i < names.size(); ++i) {
    Reachability r = check_reachable(robot, names[i], sc.root_pose(names[i]), q0, 16,
                                     mix_seed(0x1c0ULL, i));
    if (throw_if_unreachable && !(r.error < 1e-6))
      throw ScenarioError(sc.file + ": pose '" + names[i] + "' is not reachable (best IK error " +
                          std::to_string(r.error) + " after " + std::to_string(r.starts) +
                          " starts)");
    out.push_back(r);
  }
  return out;
}

StudyResult run_study(const Scenario& sc, const StudyOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  StudyResult r;
  const int np = opt.participants > 0 ? opt.participants : sc.population.participants;
  for (int i = 0; i < np; ++i) r.operators.push_back(draw_operator(sc.population, opt.seed, i));
  r.reach = check_scenario_reachable(sc, true);
  const int nt = static_cast<int>(sc.tasks.size());
  const int nc = static_cast<int>(sc.controllers.size());
  struct Item {
    int p, t, c;
  };
  std::vector<Item> items;
  // The costliest controllers (search) first, so that the two workers finish together.
  std::vector<int> order(static_cast<size_t>(nc));
  for (int c = 0; c < nc; ++c) order[static_cast<size_t>(c)] = c;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    auto cost = [&](int c) {
      const std::string& k = sc.controllers[static_cast<size_t>(c)].kind;
      return k.rfind("predikcs", 0) == 0 ? 0 : (k == "predikct" || k == "ik-target" ? 1 : 2);
    };
    return cost(a) < cost(b);
  });
  for (int c : order)
    for (int p = 0; p < np; ++p)
      for (int t = 0; t < nt; ++t) items.push_back({p, t, c});
  r.trials.assign(items.size(), TrialResult());
  std::vector<TrialResult> by_item(items.size());
  std::atomic<size_t> next(0);
  std::atomic<size_t> done(0);
  std::mutex mu;
  std::string error;
  auto progress = [&](size_t d) {
    if (!opt.progress) return;
    const double el = seconds_since(t0);
    const double frac = static_cast<double>(d) / static_cast<double>(items.size());
    const int width = 40;
    const int fill = static_cast<int>(frac * width);
    std::string bar(static_cast<size_t>(fill), '#');
    bar.resize(static_cast<size_t>(width), '.');
    const double eta = d > 0 ? el / frac - el : 0.0;
    std::fprintf(stderr, "\r  [%s] %zu/%zu trials  %.0f s elapsed, ~%.0f s left   ", bar.c_str(), d,
                 items.size(), el, eta);
    if (d == items.size()) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
  progress(0);
  auto worker = [&]() {
    for (;;) {
      const size_t i = next.fetch_add(1);
      if (i >= items.size()) return;
      try {
        const Item& it = items[i];
        by_item[i] = run_trial(sc, r.operators[static_cast<size_t>(it.p)], it.t, it.c, opt.seed, it.p,
                               opt.prediction ? &opt.prediction_options : nullptr);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lk(mu);
        if (error.empty()) error = e.what();
        next.store(items.size());
        return;
      }
      const size_t d = done.fetch_add(1) + 1;
      std::lock_guard<std::mutex> lk(mu);
      progress(d);
    }
  };
  const int jobs = std::max(1, opt.jobs);
  std::vector<std::thread> th;
  for (int j = 1; j < jobs; ++j) th.emplace_back(worker);
  worker();
  for (auto& x : th) x.join();
  if (!error.empty()) throw std::runtime_error(error);
  // Participant, task, controller order, whatever the schedule.
  for (size_t i = 0; i < items.size(); ++i) {
    const Item& it = items[i];
    r.trials[static_cast<size_t>((it.p * nt + it.t) * nc + it.c)] = std::move(by_item[i]);
  }
  std::vector<const std::vector<double>*> all;
  for (const TrialResult& t : r.trials) all.push_back(&t.metrics.errors);
  size_t n_err = 0;
  for (const auto* e : all) n_err += e->size();
  r.hea_threshold = n_err > 0 ? hea_threshold(all) : 0.0;
  for (const TrialResult& t : r.trials) r.hea.push_back(count_above(t.metrics.errors, r.hea_threshold));
  r.wall_s = seconds_since(t0);
  return r;
}

namespace {

std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o + "\"";
}

std::string hex16(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

void open_or_throw(std::ofstream& f, const std::string& path) {
  f.open(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f.precision(10);
}

}  // namespace

void write_study(const Scenario& sc, const StudyOptions& opt, const StudyResult& r,
                 const std::string& dir) {
  constexpr int kBins = 20;
  std::ofstream f;
  if (opt.prediction) {
    // Per controller (each meets the same operators, whose commands depend on the arm's motion)
    // and over all trials.
    std::vector<std::string> labels;
    std::vector<PredictionSums> rows;
    PredictionSums all = empty_prediction_sums(opt.prediction_options);
    for (size_t c = 0; c < sc.controllers.size(); ++c) {
      PredictionSums s = empty_prediction_sums(opt.prediction_options);
      for (const TrialResult& t : r.trials)
        if (static_cast<size_t>(t.controller) == c && !t.prediction.sum.empty()) s.add(t.prediction);
      labels.push_back(sc.controllers[c].label);
      rows.push_back(s);
      all.add(s);
    }
    labels.push_back("all");
    rows.push_back(all);
    const pks::Params& pp = opt.prediction_options.params;
    open_or_throw(f, dir + "/prediction.md");
    f << "# Operator models: prediction error in the simulated study\n\nGenerated by pks-study "
         "--prediction (docs/operator-models.md): every attempt's simulated operator stream, the "
         "scenario's goals, gamepad approach " << pp.gamepad_approach_m << " m, switch ratio "
      << pp.gamepad_switch_ratio << ".\n\n" << prediction_table_md(labels, rows);
    f.close();
    open_or_throw(f, dir + "/prediction.csv");
    f << prediction_csv(labels, rows);
    f.close();
  }
  open_or_throw(f, dir + "/trials.csv");
  f << "participant,task,controller,success,failures,time_s,path,joint,local_error,actions,hea,"
       "idle,detours,mode_switches,search_units,cycles,scaled_cycles,target_switches,trajectory,wall_s\n";
  for (size_t i = 0; i < r.trials.size(); ++i) {
    const TrialResult& t = r.trials[i];
    f << t.participant << ',' << sc.tasks[static_cast<size_t>(t.task)].name << ','
      << sc.controllers[static_cast<size_t>(t.controller)].label << ',' << (t.success ? 1 : 0)
      << ',' << t.failures << ',' << t.time_s << ',' << t.metrics.path << ',' << t.metrics.joint
      << ',' << t.metrics.local_error << ',' << t.metrics.errors.size() << ',' << r.hea[i] << ','
      << t.metrics.idle << ',' << t.detours << ',' << t.mode_switches << ',' << t.search_units
      << ',' << t.cycles << ',' << t.scaled_cycles << ',' << t.target_switches << ',' << hex16(t.trajectory)
      << ',' << t.wall_s << '\n';
  }
  f.close();
  open_or_throw(f, dir + "/bins.csv");
  f << "participant,task,controller,success,bin,mean_sq_error\n";
  for (const TrialResult& t : r.trials) {
    const std::vector<double> b = binned_squared_error(t.metrics.errors, kBins);
    for (int k = 0; k < kBins; ++k)
      f << t.participant << ',' << sc.tasks[static_cast<size_t>(t.task)].name << ','
        << sc.controllers[static_cast<size_t>(t.controller)].label << ',' << (t.success ? 1 : 0)
        << ',' << k << ',' << b[static_cast<size_t>(k)] << '\n';
  }
  f.close();
  open_or_throw(f, dir + "/operators.csv");
  f << "participant,crossover,noise,noise_tau,delay,dwell,dead_zone,overshoot,tol_pos,"
       "tol_ang,patience,detour,rotate_first\n";
  for (size_t i = 0; i < r.operators.size(); ++i) {
    const OperatorParams& o = r.operators[i];
    f << i << ',' << o.crossover << ',' << o.noise << ',' << o.noise_tau << ','
      << o.delay << ',' << o.dwell << ',' << o.dead_zone << ',' << o.overshoot << ',' << o.tol_pos
      << ',' << o.tol_ang << ',' << o.patience << ',' << o.detour << ',' << (o.rotate_first ? 1 : 0)
      << '\n';
  }
  f.close();
  open_or_throw(f, dir + "/reachability.csv");
  f << "pose,ik_error,starts,q0,q1,q2,q3,q4,q5,q6\n";
  for (const Reachability& x : r.reach) {
    f << x.name << ',' << x.error << ',' << x.starts;
    for (int j = 0; j < 7; ++j) f << ',' << x.q(j);
    f << '\n';
  }
  f.close();
  open_or_throw(f, dir + "/run.json");
  f << "{\n  \"scenario\": " << json_str(sc.file) << ",\n  \"name\": " << json_str(sc.name)
    << ",\n  \"description\": " << json_str(sc.description) << ",\n  \"seed\": " << opt.seed
    << ",\n  \"participants\": " << r.operators.size() << ",\n  \"control_hz\": " << sc.control_hz
    << ",\n  \"record_hz\": " << sc.record_hz << ",\n  \"plant_hz\": " << sc.plant_hz
    << ",\n  \"accel_limit\": " << sc.accel_limit << ",\n  \"budget_steps\": " << sc.budget_steps
    << ",\n  \"hea_threshold\": " << r.hea_threshold << ",\n  \"wall_s\": " << r.wall_s
    << ",\n  \"jobs\": " << opt.jobs << ",\n  \"tasks\": [";
  for (size_t i = 0; i < sc.tasks.size(); ++i) f << (i ? ", " : "") << json_str(sc.tasks[i].name);
  f << "],\n  \"controllers\": [";
  for (size_t i = 0; i < sc.controllers.size(); ++i) {
    const ControllerSpec& c = sc.controllers[i];
    f << (i ? ",\n    " : "\n    ") << "{\"label\": " << json_str(c.label)
      << ", \"kind\": " << json_str(c.kind) << ", \"params\": {";
    for (size_t k = 0; k < c.params.size(); ++k)
      f << (k ? ", " : "") << json_str(c.params[k].first) << ": " << c.params[k].second;
    f << "}}";
  }
  f << "\n  ],\n  \"reachability\": {";
  for (size_t i = 0; i < r.reach.size(); ++i)
    f << (i ? ", " : "") << json_str(r.reach[i].name) << ": " << r.reach[i].error;
  f << "}\n}\n";
}

}  // namespace pks_study
