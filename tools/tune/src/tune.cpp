// SPDX-License-Identifier: MIT
#include "pks_tune/tune.hpp"

#include <ceres/ceres.h>
#include <sys/stat.h>

#include <cerrno>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "pks/controller.hpp"
#include "pks_robots/registry.hpp"
#include "pks_study/closed_loop.hpp"
#include "pks_study/metrics.hpp"
#include "pks_study/operator.hpp"
#include "pks_study/sim.hpp"
#include "predikcs.h"

namespace pks_tune {

namespace {

using Profile = pks::ProfileDesktop;
using Ctl = pks::Controller<Profile>;
constexpr int N = Profile::kDof;
using Vec = pks::VecN<N>;
using OpModel = pks::OperatorModel<Profile::kMaxGoals>;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const pks::RobotModel& robot_of(const pks_study::Scenario& sc) {
  const pks::RobotModel* m = pks::robots::find(sc.robot.c_str());
  if (m == nullptr) throw std::runtime_error(sc.file + ": unknown robot '" + sc.robot + "'");
  return *m;
}

pks::Params controller_params(const pks_study::Scenario& sc, const Weights& w, std::uint64_t seed) {
  pks::Params p = pks::preset_params(pks::Preset::kPrediKCSLong);
  p.seed = seed;
  p.period_s = 1.0 / sc.control_hz;
  p.reward.distance = w.distance;
  p.reward.manipulability = w.manipulability;
  p.reward.joint_limit = w.joint_limit;
  p.reward.limit_zone = w.limit_zone;
  return p;
}

// The core controller behind the study's controller interface, so that the study's closed
// loop (pks_study::ClosedLoop) runs it. The tuner reaches the core directly, not through the C
// ABI, because its features need the controller's own operator model (with its belief) and
// rollout model; the cycle itself is Controller::step, what pks_step runs.
class CoreTwist final : public pks_study::TwistController {
 public:
  CoreTwist(Ctl* ctl, std::int64_t budget_steps) : ctl_(ctl), budget_(budget_steps) {}
  void set_goals(const std::vector<pks::Pose>& goals) override {
    if (!ctl_->operator_model().set_goals(goals.data(), static_cast<int>(goals.size())))
      throw std::runtime_error("too many goals");
  }
  void step(const pks_study::CycleIn& in, double* qdot, pks_study::CycleStats* stats) override {
    pks::StepInput<N> si;
    for (int j = 0; j < N; ++j) {
      si.q(j) = in.q[j];
      si.v(j) = in.v[j];
    }
    for (int i = 0; i < 6; ++i) si.twist(i) = in.twist[i];
    si.twist_time_s = in.twist_time_s;
    si.now_s = in.now_s;
    si.gripper_event = in.gripper_event;
    pks::Budget b;
    b.steps = in.budget_steps >= 0 ? in.budget_steps : budget_;
    pks::StepOutput<N> o;
    ctl_->step(si, b, &o);
    for (int j = 0; j < N; ++j) qdot[j] = o.qdot(j);
    if (stats == nullptr) return;
    stats->search_units = o.search_units;
    stats->flags = o.flags;
    stats->nullspace_scaled = (o.flags & pks::kFlagNullspaceScaled) != 0;
    stats->has_target = (o.flags & (pks::kFlagNoTarget | pks::kFlagZeroTwist | pks::kFlagStale)) == 0;
    for (int j = 0; j < N; ++j) stats->target[j] = o.target(j);
  }

 private:
  Ctl* ctl_;
  std::int64_t budget_;
};

// One candidate arm at one decision.
struct ArmSample {
  std::vector<double> f;       // [R1, R2, R3(zone 0), R3(zone 1), ...], discounted sums, mean
  std::vector<float> errors;   // eq. 22 error of every action of the followed arm
  double le = 0.0;             // its Local Error (sum of squared errors)
};

struct DecisionSample {
  std::vector<ArmSample> arms;
};

struct RunData {
  std::vector<DecisionSample> decisions;
  std::vector<double> base_errors;  // the closed loop's own actions
  double base_le = 0.0;
  int failures = 0;                 // the run hit the portion timeout
};

// Follows `target` for outcome_s seconds from the loop's control pause (a fork: the same arm
// state and a copy of the simulated operator with its noise stream, so every arm of a decision
// meets the same person) with the library's own cycle (Controller::step) and the target imposed
// (Controller::set_nullspace_target), starting from the output the arm held before this cycle;
// measures the actions. `fork` is the controller to use (re-initialised here).
ArmSample follow_arm(const pks_study::ClosedLoop& loop, const pks::RobotModel& robot,
                     const pks::Params& par, const Vec& last_qdot, const Vec& target,
                     double outcome_s, Ctl* fork) {
  if (fork->init(par, &robot) != pks::CoreStatus::kOk) throw std::runtime_error("core init failed");
  fork->set_last_output(last_qdot);
  fork->set_nullspace_target(target);
  CoreTwist law(fork, 0);
  pks_study::ClosedLoop f = loop.fork(false);
  const long end = f.tick() + static_cast<long>(std::lround(outcome_s / f.dt()));
  while (f.tick() < end) {
    f.control(&law, nullptr, 0);
    if (f.advance(end) != pks_study::ClosedLoop::Event::kControl) break;
  }
  ArmSample a;
  const pks_study::TrajectoryMetrics m = pks_study::measure(f.samples(), robot);
  a.le = m.local_error;
  for (double e : m.errors) a.errors.push_back(static_cast<float>(e));
  return a;
}

// The reward's terms, discounted and summed over the horizon like eq. 12, averaged over
// `rollouts` fresh rollouts of the controller's own model from the current state (its operator
// model with the current goal belief; eq. 21's weight is 1 for fresh rollouts). The same random
// streams for every arm of a decision (common random numbers).
// Each step is the search's own (PrediKCS::model_step: eqs. 9-11).
std::vector<double> arm_features(const Ctl& ctl, const Vec& q0, const Vec& v0, const Vec& target,
                                 int rollouts, const std::vector<double>& zones,
                                 std::uint64_t seed) {
  const pks::Params& p = ctl.params();
  const pks::Chain<N>& chain = ctl.chain();
  const OpModel& op = ctl.operator_model();
  const pks::PrediKCS<Profile>& model = ctl.predikcs();
  const int H = static_cast<int>(std::lround(p.h / p.dt));
  std::vector<double> f(2 + zones.size(), 0.0);
  pks::ChainEval<N> start;
  model.evaluate_state(q0, &start);
  for (int r = 0; r < rollouts; ++r) {
    pks::Rng rng(pks_study::mix_seed(seed, static_cast<std::uint64_t>(r)));
    const int goal = op.sample_goal(&rng);
    Vec q = q0, v = v0;
    pks::ChainEval<N> ev[2];
    ev[0] = start;
    int c = 0;
    double g = 1.0;
    for (int i = 0; i <= H; ++i) {
      const pks::ChainEval<N>& cur = ev[c];
      pks::ChainEval<N>& next = ev[1 - c];
      const pks::Vec6 u = op.sample_command(cur.pose, goal, &rng);
      model.model_step(target, cur, u, &q, &v, &next);
      const pks::Pose ideal = pks::apply_twist(cur.pose, u, p.dt);
      f[0] += g * pks::pose_sq_distance(next.pose, ideal);
      f[1] += g * next.m;
      for (size_t zi = 0; zi < zones.size(); ++zi)
        f[2 + zi] += g * static_cast<double>(chain.near_limit_count(q, zones[zi]));
      g *= p.gamma;
      c = 1 - c;
    }
  }
  for (double& x : f) x /= static_cast<double>(rollouts);
  return f;
}

// One training run: the closed loop with the given weights (attempt 0, cut at max_time_s), and a
// decision every decision_every control cycles while the operator commands and PrediKCS has a
// target.
RunData collect_run(const pks_study::Scenario& sc, const pks_study::OperatorParams& op, int task,
                    const Weights& w, const TuneOptions& opt, std::uint64_t seed, int participant,
                    int round) {
  const pks::RobotModel& robot = robot_of(sc);
  const std::uint64_t pp = static_cast<std::uint64_t>(participant);
  const std::uint64_t tk = static_cast<std::uint64_t>(task);
  const std::uint64_t rd = static_cast<std::uint64_t>(round);
  // The controller's and the operator's streams do not depend on the round: every round meets
  // the same people with the same noise, so the training figures of two rounds compare weights.
  const pks::Params par = controller_params(sc, w, pks_study::mix_seed(seed, 0x7c0171ULL, pp, tk));
  std::unique_ptr<Ctl> ctl(new Ctl());
  if (ctl->init(par, &robot) != pks::CoreStatus::kOk) throw std::runtime_error("core init failed");
  std::vector<pks::Pose> goals;
  for (const std::string& g : sc.goals) goals.push_back(sc.root_pose(g));
  const std::int64_t budget = opt.budget_steps >= 0 ? opt.budget_steps : sc.budget_steps;
  CoreTwist law(ctl.get(), budget);
  law.set_goals(goals);
  std::unique_ptr<Ctl> fork(new Ctl());  // the controller of every arm's outcome
  pks::Rng arm_rng(pks_study::mix_seed(seed, 0xa4a5ULL, pp, tk * 64 + rd));
  double sigma[N];
  for (int j = 0; j < N; ++j) {
    const double range = ctl->chain().bounded(j) ? robot.upper[j] - robot.lower[j] : pks::kTwoPi;
    sigma[j] = std::sqrt(par.voo_sigma_frac * range);
  }

  Vec q0;
  for (int j = 0; j < N; ++j) q0(j) = sc.start_q[static_cast<size_t>(j)];
  const double dt = 1.0 / sc.plant_hz;
  pks_study::ClosedLoop loop(
      sc, robot, op,
      pks_study::SimOperator(op, sc, sc.tasks[static_cast<size_t>(task)],
                             sc.plant_ticks_per(sc.operator_hz) * dt,
                             pks_study::mix_seed(seed, 0x7e09ULL, pp, tk)),
      q0);
  RunData out;
  int cycle = 0;
  const long max_ticks = static_cast<long>(std::lround(opt.max_time_s / dt));
  for (;;) {
    const pks_study::ClosedLoop::Event ev = loop.advance(max_ticks);
    if (ev == pks_study::ClosedLoop::Event::kTimeout) ++out.failures;  // a failed attempt ends the run
    if (ev != pks_study::ClosedLoop::Event::kControl) break;
    const double t = loop.time();
    const Vec last_qdot = loop.qdot();  // the output the arm held before this cycle
    const bool event_now = loop.gripper_event();
    pks_study::CycleStats st;
    loop.control(&law, &st);
    ++cycle;
    if (cycle % opt.decision_every == 0 && st.has_target && !event_now && t > 1.0) {
      const Vec followed = Eigen::Map<const Vec>(st.target);
      // The candidates: the arm the controller follows, "stay where you are", Gaussian
      // neighbours of the followed arm (VOO's sigma) and uniform targets, half and half.
      std::vector<Vec> arms;
      arms.push_back(followed);
      arms.push_back(loop.q());
      while (static_cast<int>(arms.size()) < opt.arms) {
        Vec x;
        const bool gauss = arms.size() % 2 == 0;
        for (int j = 0; j < N; ++j) {
          if (gauss) x(j) = followed(j) + sigma[j] * arm_rng.normal();
          else x(j) = ctl->chain().bounded(j) ? arm_rng.uniform(robot.lower[j], robot.upper[j])
                                              : arm_rng.uniform(-pks::kPi, pks::kPi);
          if (ctl->chain().bounded(j)) x(j) = std::min(std::max(x(j), robot.lower[j]), robot.upper[j]);
        }
        arms.push_back(x);
      }
      DecisionSample d;
      const std::uint64_t dseed = pks_study::mix_seed(seed, 0xdec15ULL, pp * 1000003ULL + tk, rd * 100000ULL + static_cast<std::uint64_t>(cycle));
      for (const Vec& a : arms) {
        ArmSample as = follow_arm(loop, robot, par, last_qdot, a, opt.outcome_s, fork.get());
        as.f = arm_features(*ctl, loop.q(), loop.v(), a, opt.rollouts, opt.zones, dseed);
        d.arms.push_back(std::move(as));
      }
      out.decisions.push_back(std::move(d));
    }
  }
  const std::vector<pks_study::Sample>& samples = loop.samples();
  const pks_study::TrajectoryMetrics m = pks_study::measure(samples, robot);
  out.base_le = m.local_error;
  out.base_errors = m.errors;
  return out;
}

// ---- The fit --------------------------------------------------------------------------------

// outcome(d, a) ~ b_d + g . x(d, a), in scaled units.
struct Residual {
  Residual(double y, const double* x) : y_(y), x0_(x[0]), x1_(x[1]), x2_(x[2]) {}
  template <class T>
  bool operator()(const T* g, const T* b, T* r) const {
    r[0] = T(y_) - b[0] - (g[0] * x0_ + g[1] * x1_ + g[2] * x2_);
    return true;
  }
  double y_, x0_, x1_, x2_;
};

struct FitData {
  std::vector<int> decision;  // per row
  std::vector<double> y;
  std::vector<std::array<double, 3>> x;  // R1, R2, R3(zone)
  int decisions = 0;
};

double outcome_of(const ArmSample& a, double thr, double hea_cost) {
  int n = 0;
  for (float e : a.errors) n += static_cast<double>(e) > thr ? 1 : 0;
  return a.le + hea_cost * thr * thr * static_cast<double>(n);
}

FitData fit_data(const std::vector<const DecisionSample*>& ds, size_t zi, double thr, double hea_cost) {
  FitData fd;
  for (const DecisionSample* d : ds) {
    for (const ArmSample& a : d->arms) {
      fd.decision.push_back(fd.decisions);
      fd.y.push_back(outcome_of(a, thr, hea_cost));
      fd.x.push_back({a.f[0], a.f[1], a.f[2 + zi]});
    }
    ++fd.decisions;
  }
  return fd;
}

double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 1.0;
  const double m = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  s = std::sqrt(s / static_cast<double>(v.size() - 1));
  return s > 0.0 ? s : 1.0;
}

double rank_corr(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = a.size();
  if (n < 3) return 0.0;
  auto ranks = [n](const std::vector<double>& v) {
    std::vector<size_t> idx(n);
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(), [&](size_t i, size_t j) { return v[i] < v[j]; });
    std::vector<double> r(n);
    for (size_t i = 0; i < n;) {
      size_t j = i;
      while (j + 1 < n && v[idx[j + 1]] == v[idx[i]]) ++j;
      for (size_t k = i; k <= j; ++k) r[idx[k]] = 0.5 * static_cast<double>(i + j);
      i = j + 1;
    }
    return r;
  };
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double m = 0.5 * static_cast<double>(n - 1);
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    sab += (ra[i] - m) * (rb[i] - m);
    saa += (ra[i] - m) * (ra[i] - m);
    sbb += (rb[i] - m) * (rb[i] - m);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

double reward_of(const Weights& w, const ArmSample& a, const std::vector<double>& zones) {
  size_t zi = 0;
  for (size_t i = 0; i < zones.size(); ++i)
    if (std::fabs(zones[i] - w.limit_zone) < std::fabs(zones[zi] - w.limit_zone)) zi = i;
  return w.distance * a.f[0] + w.manipulability * a.f[1] + w.joint_limit * a.f[2 + zi];
}

// Mean over decisions of (outcome of the arm the weights rank first) - (best outcome).
double regret(const std::vector<const DecisionSample*>& ds, const Weights& w,
              const std::vector<double>& zones, double thr, double hea_cost) {
  if (ds.empty()) return 0.0;
  double sum = 0.0;
  for (const DecisionSample* d : ds) {
    size_t best_r = 0;
    double best_y = HUGE_VAL;
    for (size_t i = 0; i < d->arms.size(); ++i) {
      if (reward_of(w, d->arms[i], zones) > reward_of(w, d->arms[best_r], zones)) best_r = i;
      best_y = std::min(best_y, outcome_of(d->arms[i], thr, hea_cost));
    }
    sum += outcome_of(d->arms[best_r], thr, hea_cost) - best_y;
  }
  return sum / static_cast<double>(ds.size());
}

FitResult fit_zone(const std::vector<const DecisionSample*>& ds, size_t zi, double zone,
                   double thr, const TuneOptions& opt) {
  FitResult fr;
  fr.zone = zone;
  const FitData fd = fit_data(ds, zi, thr, opt.hea_cost);
  if (fd.y.empty()) return fr;
  // The outcome is heavy-tailed (a few decisions near a limit or a singularity have outcomes
  // a hundred times the median): standardised within each decision, so that every decision
  // weighs the same and the fit is about the ranking of arms within a decision, which is all
  // the argmax uses. Decisions whose arms all had the same outcome carry no information.
  std::vector<double> yz = fd.y;
  {
    const double gs = stddev(fd.y);
    size_t i = 0;
    while (i < yz.size()) {
      size_t j = i;
      while (j < yz.size() && fd.decision[j] == fd.decision[i]) ++j;
      std::vector<double> part(yz.begin() + static_cast<long>(i), yz.begin() + static_cast<long>(j));
      const double m = std::accumulate(part.begin(), part.end(), 0.0) / static_cast<double>(part.size());
      double sd = 0.0;
      for (double v : part) sd += (v - m) * (v - m);
      sd = part.size() > 1 ? std::sqrt(sd / static_cast<double>(part.size() - 1)) : 0.0;
      for (size_t k = i; k < j; ++k) yz[k] = sd > 1e-6 * gs ? (yz[k] - m) / sd : 0.0;
      i = j;
    }
  }
  const double sy = 1.0;
  double sx[3];
  for (int c = 0; c < 3; ++c) {
    std::vector<double> col;
    for (const auto& x : fd.x) col.push_back(x[static_cast<size_t>(c)]);
    sx[c] = stddev(col);
  }
  std::vector<std::array<double, 3>> xs(fd.x.size());
  std::vector<double> ys(fd.y.size());
  for (size_t i = 0; i < fd.y.size(); ++i) {
    ys[i] = yz[i] / sy;
    for (int c = 0; c < 3; ++c) xs[i][static_cast<size_t>(c)] = fd.x[i][static_cast<size_t>(c)] / sx[c];
  }
  double g[3] = {0.0, 0.0, 0.0};
  std::vector<double> b(static_cast<size_t>(fd.decisions), 0.0);
  // Start: the per-decision means (g = 0).
  std::vector<int> cnt(static_cast<size_t>(fd.decisions), 0);
  for (size_t i = 0; i < ys.size(); ++i) {
    b[static_cast<size_t>(fd.decision[i])] += ys[i];
    ++cnt[static_cast<size_t>(fd.decision[i])];
  }
  for (size_t d = 0; d < b.size(); ++d) b[d] /= std::max(1, cnt[d]);
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::HuberLoss huber(1.0);  // in within-decision standard deviations
  for (size_t i = 0; i < ys.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<Residual, 1, 3, 1>(new Residual(ys[i], xs[i].data()));
    problem.AddResidualBlock(cost, &huber, g, &b[static_cast<size_t>(fd.decision[i])]);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.num_threads = 1;
  so.max_num_iterations = 200;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  fr.cost = sum.final_cost / static_cast<double>(ys.size());
  for (int c = 0; c < 3; ++c) fr.gamma[c] = g[c] * sy / sx[c];
  // outcome ~ b + gamma . F and reward = w . F ~ -(outcome) * c: w = -50 gamma / gamma_1.
  fr.usable = fr.gamma[0] > 0.0;
  if (fr.usable) {
    fr.w.distance = -50.0;
    fr.w.manipulability = round_sig(std::max(-1e5, std::min(1e5, -50.0 * fr.gamma[1] / fr.gamma[0])), 4);
    fr.w.joint_limit = round_sig(std::max(-1e5, std::min(1e5, -50.0 * fr.gamma[2] / fr.gamma[0])), 4);
    fr.w.limit_zone = zone;
  }
  // Within-decision rank correlation of -reward (the fitted weights) with the outcome.
  double rc = 0.0;
  int nd = 0;
  for (const DecisionSample* d : ds) {
    std::vector<double> pr, y;
    for (const ArmSample& a : d->arms) {
      pr.push_back(fr.gamma[0] * a.f[0] + fr.gamma[1] * a.f[1] + fr.gamma[2] * a.f[2 + zi]);
      y.push_back(outcome_of(a, thr, opt.hea_cost));
    }
    rc += rank_corr(pr, y);
    ++nd;
  }
  fr.spearman = nd > 0 ? rc / nd : 0.0;
  return fr;
}

// ---- Parallel runs --------------------------------------------------------------------------

template <class Fn>
void parallel_for(size_t n, int jobs, Fn&& fn, const std::function<void(size_t)>& on_done) {
  std::atomic<size_t> next(0), done(0);
  std::mutex mu;
  std::string error;
  auto worker = [&]() {
    for (;;) {
      const size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        fn(i);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lk(mu);
        if (error.empty()) error = e.what();
        next.store(n);
        return;
      }
      const size_t d = done.fetch_add(1) + 1;
      std::lock_guard<std::mutex> lk(mu);
      on_done(d);
    }
  };
  std::vector<std::thread> th;
  for (int j = 1; j < std::max(1, jobs); ++j) th.emplace_back(worker);
  worker();
  for (auto& x : th) x.join();
  if (!error.empty()) throw std::runtime_error(error);
}

void progress_line(bool on, const std::string& what, size_t d, size_t n, double el) {
  if (!on) return;
  const int width = 30;
  const int fill = n > 0 ? static_cast<int>(static_cast<double>(d) / static_cast<double>(n) * width) : width;
  std::string bar(static_cast<size_t>(fill), '#');
  bar.resize(static_cast<size_t>(width), '.');
  std::fprintf(stderr, "\r  %-28s [%s] %zu/%zu  %.0f s   ", what.c_str(), bar.c_str(), d, n, el);
  if (d == n) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

// ---- Held-out comparison --------------------------------------------------------------------

HeldoutStat boot_mean(const std::vector<double>& x, std::uint64_t seed) {
  HeldoutStat s;
  if (x.empty()) return s;
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  pks::Rng rng(seed);
  std::vector<double> m;
  const int B = 4000;
  for (int b = 0; b < B; ++b) {
    double sum = 0.0;
    for (size_t i = 0; i < x.size(); ++i)
      sum += x[std::min(x.size() - 1, static_cast<size_t>(rng.uniform() * static_cast<double>(x.size())))];
    m.push_back(sum / static_cast<double>(x.size()));
  }
  s.lo = pks_study::percentile(m, 2.5);
  s.hi = pks_study::percentile(m, 97.5);
  return s;
}

// Relative change of the mean, paired: sum(tuned) / sum(paper) - 1 over resampled pairs.
HeldoutStat boot_change(const std::vector<double>& paper, const std::vector<double>& tuned,
                        std::uint64_t seed) {
  HeldoutStat s;
  const size_t n = paper.size();
  if (n == 0) return s;
  const double sp = std::accumulate(paper.begin(), paper.end(), 0.0);
  const double st = std::accumulate(tuned.begin(), tuned.end(), 0.0);
  s.mean = sp > 0.0 ? st / sp - 1.0 : 0.0;
  pks::Rng rng(seed);
  std::vector<double> m;
  for (int b = 0; b < 4000; ++b) {
    double a = 0.0, c = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const size_t k = std::min(n - 1, static_cast<size_t>(rng.uniform() * static_cast<double>(n)));
      a += paper[k];
      c += tuned[k];
    }
    m.push_back(a > 0.0 ? c / a - 1.0 : 0.0);
  }
  s.lo = pks_study::percentile(m, 2.5);
  s.hi = pks_study::percentile(m, 97.5);
  return s;
}

struct PairedData {
  std::vector<double> le_p, le_t, hea_p, hea_t, path_p, path_t;
  int fail_p = 0, fail_t = 0;
};

HeldoutReport summarise(const std::string& name, const PairedData& d, double thr, std::uint64_t seed) {
  HeldoutReport h;
  h.scenario = name;
  h.trials = static_cast<int>(d.le_p.size());
  // One resampling stream for every statistic: both controllers' means are resampled over the
  // same (participant, task) pairs.
  h.le_paper = boot_mean(d.le_p, seed);
  h.le_tuned = boot_mean(d.le_t, seed);
  h.hea_paper = boot_mean(d.hea_p, seed);
  h.hea_tuned = boot_mean(d.hea_t, seed);
  h.path_paper = boot_mean(d.path_p, seed);
  h.path_tuned = boot_mean(d.path_t, seed);
  h.le_change = boot_change(d.le_p, d.le_t, seed);
  h.hea_change = boot_change(d.hea_p, d.hea_t, seed);
  h.path_change = boot_change(d.path_p, d.path_t, seed);
  h.failures_paper = d.fail_p;
  h.failures_tuned = d.fail_t;
  h.hea_threshold = thr;
  return h;
}

std::vector<std::pair<std::string, double>> reward_params(const Weights& w) {
  return {{"reward_distance", w.distance},
          {"reward_manipulability", w.manipulability},
          {"reward_joint_limit", w.joint_limit},
          {"reward_limit_zone", w.limit_zone}};
}

std::string base_name(const std::string& path) {
  std::string b = path.substr(path.rfind('/') == std::string::npos ? 0 : path.rfind('/') + 1);
  const size_t dot = b.rfind('.');
  return dot == std::string::npos ? b : b.substr(0, dot);
}

std::string iso_date(const std::string& given) {
  if (!given.empty()) return given;
  std::time_t t = std::time(nullptr);
  if (const char* e = std::getenv("SOURCE_DATE_EPOCH")) t = static_cast<std::time_t>(std::strtoll(e, nullptr, 10));
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
  return buf;
}

std::string fmt(double x, const char* f = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string json_stat(const HeldoutStat& s) {
  return "{\"mean\": " + fmt(s.mean, "%.10g") + ", \"ci95\": [" + fmt(s.lo, "%.10g") + ", " +
         fmt(s.hi, "%.10g") + "]}";
}

void make_dirs(const std::string& path) {
  std::string cur;
  for (size_t i = 0; i <= path.size(); ++i) {
    if ((i == path.size() || path[i] == '/') && !cur.empty())
      if (mkdir(cur.c_str(), 0777) != 0 && errno != EEXIST) throw std::runtime_error("cannot create " + cur);
    if (i < path.size()) cur += path[i];
  }
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << text;
}

}  // namespace

double round_sig(double x, int digits) {
  if (x == 0.0 || !std::isfinite(x)) return x;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return std::strtod(buf, nullptr);
}

std::string format_weights(const Weights& w, const std::vector<std::string>& comments) {
  std::string s = "pks-reward 1\n";
  for (const std::string& c : comments) s += "# " + c + "\n";
  s += "distance " + fmt(w.distance, "%.15g") + "\n";
  s += "manipulability " + fmt(w.manipulability, "%.15g") + "\n";
  s += "joint_limit " + fmt(w.joint_limit, "%.15g") + "\n";
  s += "limit_zone " + fmt(w.limit_zone, "%.15g") + "\n";
  return s;
}

Weights parse_weights(const std::string& text, const std::string& what) {
  pks_reward_t r;
  const pks_status_t st = pks_reward_parse(text.data(), text.size(), &r);
  if (st != PKS_OK) throw std::runtime_error(what + ": not a valid weights file (status " + std::to_string(st) + ")");
  Weights w;
  w.distance = r.distance;
  w.manipulability = r.manipulability;
  w.joint_limit = r.joint_limit;
  w.limit_zone = r.limit_zone_rad;
  return w;
}

std::string format_header(const Weights& w, const std::vector<std::string>& comments) {
  std::string s =
      "/* predikcs_reward_tuned.h - GENERATED by pks-tune (tools/tune, docs/tuning.md); do not edit.\n";
  for (const std::string& c : comments) s += " * " + c + "\n";
  s += " * Use: pks_reward_t r = PKS_REWARD_TUNED_INIT; cfg.predikcs.reward = r;\n"
       " * Field order of pks_reward_t: distance, manipulability, joint_limit, acceleration,\n"
       " * limit_zone_rad. */\n"
       "#ifndef PREDIKCS_REWARD_TUNED_H\n#define PREDIKCS_REWARD_TUNED_H\n\n";
  auto lit = [](double x) {  // a C double literal: the weights file's digits, with a point
    std::string t = fmt(x, "%.15g");
    if (t.find_first_of(".e") == std::string::npos) t += ".0";
    return t;
  };
  s += "#define PKS_REWARD_TUNED_INIT { " + lit(w.distance) + ", " + lit(w.manipulability) + ", " +
       lit(w.joint_limit) + ", 0.0, " + lit(w.limit_zone) + " }\n\n#endif /* PREDIKCS_REWARD_TUNED_H */\n";
  return s;
}

TuneResult run_tune(const TuneOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  TuneResult res;
  std::vector<pks_study::Scenario> train;
  for (const std::string& f : opt.train) train.push_back(pks_study::load_scenario(f));
  std::vector<pks_study::Scenario> held;
  for (const std::string& f : opt.heldout) held.push_back(pks_study::load_scenario(f));
  for (const auto& sc : train) pks_study::check_scenario_reachable(sc, true);
  const std::string date = iso_date(opt.date);

  Weights paper;
  Weights w = paper;
  std::vector<std::unique_ptr<RunData>> all_runs;  // every round's, pooled
  if (!opt.weights_in.empty()) {
    std::ifstream f(opt.weights_in, std::ios::binary);
    if (!f) throw std::runtime_error("cannot open " + opt.weights_in);
    std::stringstream ss;
    ss << f.rdbuf();
    w = parse_weights(ss.str(), opt.weights_in);
  } else {
    if (train.empty()) throw std::runtime_error("no training scenario (--train FILE)");
    struct Item {
      size_t sc;
      int p, t;
    };
    std::vector<Item> items;
    std::vector<std::vector<pks_study::OperatorParams>> ops(train.size());
    for (size_t s = 0; s < train.size(); ++s) {
      const int np = opt.participants > 0 ? opt.participants : train[s].population.participants;
      for (int p = 0; p < np; ++p) {
        ops[s].push_back(pks_study::draw_operator(train[s].population, opt.seed + 1000 * s, p));
        for (int t = 0; t < static_cast<int>(train[s].tasks.size()); ++t) items.push_back({s, p, t});
      }
    }
    for (int round = 1; round <= opt.rounds; ++round) {
      const auto tr0 = std::chrono::steady_clock::now();
      std::vector<std::unique_ptr<RunData>> runs(items.size());
      parallel_for(
          items.size(), opt.jobs,
          [&](size_t i) {
            const Item& it = items[i];
            runs[i].reset(new RunData(collect_run(train[it.sc], ops[it.sc][static_cast<size_t>(it.p)], it.t,
                                                  w, opt, opt.seed + 1000 * it.sc, it.p, round)));
          },
          [&](size_t d) {
            progress_line(opt.progress, "round " + std::to_string(round) + "/" + std::to_string(opt.rounds) + " collecting",
                          d, items.size(), seconds_since(t0));
          });
      if (round == 1) {
        std::vector<const std::vector<double>*> errs;
        for (const auto& r : runs) errs.push_back(&r->base_errors);
        size_t n = 0;
        for (const auto* e : errs) n += e->size();
        res.hea_threshold = n > 0 ? pks_study::hea_threshold(errs) : 0.0;
      }
      RoundReport rr;
      rr.round = round;
      rr.used = w;
      rr.runs = static_cast<int>(runs.size());
      std::vector<const DecisionSample*> this_round;
      for (const auto& r : runs) {
        rr.base_local_error += r->base_le;
        rr.base_hea += pks_study::count_above(r->base_errors, res.hea_threshold);
        rr.failures += r->failures;
        for (const DecisionSample& d : r->decisions) this_round.push_back(&d);
      }
      rr.base_local_error /= std::max(1, rr.runs);
      rr.base_hea /= std::max(1, rr.runs);
      for (auto& r : runs) all_runs.push_back(std::move(r));
      std::vector<const DecisionSample*> pooled;
      for (const auto& r : all_runs)
        for (const DecisionSample& d : r->decisions) pooled.push_back(&d);
      {
        // Every sample of every round so far: decision, arm (0 the controller's own target, 1
        // "stay", then Gaussian/uniform alternately), features, Local Error and HEA of the outcome.
        std::ostringstream c;
        c << "decision,arm,r1,r2";
        for (double z : opt.zones) c << ",r3_" << z;
        c << ",local_error,hea\n";
        c.precision(10);
        for (size_t d = 0; d < pooled.size(); ++d)
          for (size_t a = 0; a < pooled[d]->arms.size(); ++a) {
            const ArmSample& as = pooled[d]->arms[a];
            c << d << ',' << a;
            for (double x : as.f) c << ',' << x;
            int n = 0;
            for (float e : as.errors) n += static_cast<double>(e) > res.hea_threshold ? 1 : 0;
            c << ',' << as.le << ',' << n << '\n';
          }
        write_file(opt.out + "/samples.csv", c.str());
      }
      rr.decisions = static_cast<int>(this_round.size());
      for (const DecisionSample* d : pooled) rr.samples += static_cast<int>(d->arms.size());
      for (size_t zi = 0; zi < opt.zones.size(); ++zi)
        rr.fits.push_back(fit_zone(pooled, zi, opt.zones[zi], res.hea_threshold, opt));
      rr.chosen = -1;
      for (size_t zi = 0; zi < rr.fits.size(); ++zi)
        if (rr.fits[zi].usable && (rr.chosen < 0 || rr.fits[zi].cost < rr.fits[static_cast<size_t>(rr.chosen)].cost))
          rr.chosen = static_cast<int>(zi);
      rr.regret_paper = regret(this_round, paper, opt.zones, res.hea_threshold, opt.hea_cost);
      rr.regret_used = regret(this_round, w, opt.zones, res.hea_threshold, opt.hea_cost);
      if (rr.chosen >= 0) w = rr.fits[static_cast<size_t>(rr.chosen)].w;
      rr.regret_fit = regret(this_round, w, opt.zones, res.hea_threshold, opt.hea_cost);
      rr.wall_s = seconds_since(tr0);
      if (opt.progress)
        std::fprintf(stderr,
                     "  round %d: %d decisions x %d arms; training LE %.4g, HEA %.3g per run (weights "
                     "%.4g %.4g %.4g zone %.3g) -> fit %.4g %.4g %.4g zone %.3g (rank corr %.3f)\n",
                     round, rr.decisions, opt.arms, rr.base_local_error, rr.base_hea, rr.used.distance,
                     rr.used.manipulability, rr.used.joint_limit, rr.used.limit_zone, w.distance,
                     w.manipulability, w.joint_limit, w.limit_zone,
                     rr.chosen >= 0 ? rr.fits[static_cast<size_t>(rr.chosen)].spearman : 0.0);
      res.rounds.push_back(rr);
    }
  }
  // The weights returned: those of the round whose closed loop did best on the training runs
  // (Local Error; the same people and noise every round; round 1 ran the paper's weights). A fit
  // that predicts the outcome in sample but makes the closed loop worse is not kept; the last
  // fit, never run in closed loop, is reported (training.json) but not returned.
  if (!res.rounds.empty()) {
    size_t best = 0;
    for (size_t i = 1; i < res.rounds.size(); ++i)
      if (res.rounds[i].base_local_error < res.rounds[best].base_local_error) best = i;
    w = res.rounds[best].used;
    res.selected_round = static_cast<int>(best) + 1;
  }
  res.final = w;

  // ---- Files: weights, C initialiser, training figures -------------------------------------
  std::vector<std::string> com;
  com.push_back("Reward weights for PrediKCS (eqs. 14-17), " +
                std::string(opt.weights_in.empty() ? "tuned by pks-tune" : "given to pks-tune") +
                " on " + date + " (docs/tuning.md).");
  if (opt.weights_in.empty()) {
    std::string tr = "training scenarios:";
    for (const std::string& f : opt.train) tr += " " + base_name(f);
    com.push_back(tr + "; seed " + std::to_string(opt.seed) + (opt.quick ? " (QUICK mode)" : ""));
    com.push_back("method: closed-loop outcome regression, Huber loss (Ceres), distance weight fixed at -50;");
    com.push_back("  " + std::to_string(opt.rounds) + " rounds, " + std::to_string(opt.participants) +
                  " participants per scenario, runs cut at " + fmt(opt.max_time_s) + " s, a decision every " +
                  std::to_string(opt.decision_every) + " cycles, " + std::to_string(opt.arms) + " arms, " +
                  std::to_string(opt.rollouts) + " rollouts, outcome over " + fmt(opt.outcome_s) + " s");
    com.push_back("training HEA threshold (round 1, paper weights): " + fmt(res.hea_threshold, "%.4g"));
    com.push_back("selected: the weights of round " + std::to_string(res.selected_round) +
                  " (lowest training Local Error of the rounds run)");
    for (const RoundReport& rr : res.rounds) {
      std::string l = "round " + std::to_string(rr.round) + ": weights " + fmt(rr.used.distance, "%.4g") +
                      " " + fmt(rr.used.manipulability, "%.4g") + " " + fmt(rr.used.joint_limit, "%.4g") +
                      " zone " + fmt(rr.used.limit_zone, "%.3g") + "; training LE " +
                      fmt(rr.base_local_error, "%.4g") + ", HEA " + fmt(rr.base_hea, "%.4g") +
                      " per run; " + std::to_string(rr.failures) + " failed; " +
                      std::to_string(rr.decisions) + " decisions; regret paper " +
                      fmt(rr.regret_paper, "%.3g") + ", used " + fmt(rr.regret_used, "%.3g") + ", fit " +
                      fmt(rr.regret_fit, "%.3g");
      if (rr.chosen >= 0) l += "; rank corr " + fmt(rr.fits[static_cast<size_t>(rr.chosen)].spearman, "%.3f");
      com.push_back(l);
    }
  }
  write_file(opt.out + "/weights.txt", format_weights(w, com));
  write_file(opt.out + "/predikcs_reward_tuned.h", format_header(w, com));
  {
    std::ostringstream j;
    j << "{\n  \"date\": \"" << date << "\",\n  \"seed\": " << opt.seed << ",\n  \"quick\": "
      << (opt.quick ? "true" : "false") << ",\n  \"hea_threshold\": " << fmt(res.hea_threshold, "%.10g")
      << ",\n  \"weights\": {\"distance\": " << w.distance << ", \"manipulability\": " << w.manipulability
      << ", \"joint_limit\": " << w.joint_limit << ", \"limit_zone\": " << w.limit_zone
      << "},\n  \"rounds\": [";
    for (size_t i = 0; i < res.rounds.size(); ++i) {
      const RoundReport& rr = res.rounds[i];
      j << (i ? "," : "") << "\n    {\"round\": " << rr.round << ", \"decisions\": " << rr.decisions
        << ", \"pooled_samples\": " << rr.samples << ", \"training_local_error\": " << fmt(rr.base_local_error, "%.8g")
        << ", \"training_hea\": " << fmt(rr.base_hea, "%.8g") << ", \"training_failures\": " << rr.failures << ", \"regret_paper\": " << fmt(rr.regret_paper, "%.8g")
        << ", \"regret_used\": " << fmt(rr.regret_used, "%.8g") << ", \"regret_fit\": " << fmt(rr.regret_fit, "%.8g")
        << ", \"used\": [" << rr.used.distance << ", " << rr.used.manipulability << ", " << rr.used.joint_limit
        << ", " << rr.used.limit_zone << "], \"chosen_zone\": " << (rr.chosen >= 0 ? rr.fits[static_cast<size_t>(rr.chosen)].zone : -1.0)
        << ", \"fits\": [";
      for (size_t k = 0; k < rr.fits.size(); ++k) {
        const FitResult& f = rr.fits[k];
        j << (k ? ", " : "") << "{\"zone\": " << f.zone << ", \"cost\": " << fmt(f.cost, "%.8g")
          << ", \"gamma\": [" << fmt(f.gamma[0], "%.6g") << ", " << fmt(f.gamma[1], "%.6g") << ", "
          << fmt(f.gamma[2], "%.6g") << "], \"usable\": " << (f.usable ? "true" : "false")
          << ", \"weights\": [" << f.w.distance << ", " << f.w.manipulability << ", " << f.w.joint_limit
          << "], \"rank_corr\": " << fmt(f.spearman, "%.4f") << "}";
      }
      j << "], \"wall_s\": " << fmt(rr.wall_s, "%.1f") << "}";
    }
    j << "\n  ]\n}\n";
    write_file(opt.out + "/training.json", j.str());
  }

  // ---- Held-out comparison: the paper's weights against the tuned ones ----------------------
  if (!held.empty()) {
    PairedData pooled;
    for (size_t s = 0; s < held.size(); ++s) {
      pks_study::Scenario sc = held[s];
      const auto th0 = std::chrono::steady_clock::now();
      sc.controllers = {{"paper", "predikcs-long", reward_params(paper)},
                        {"tuned", "predikcs-long", reward_params(w)}};
      if (opt.budget_steps >= 0) sc.budget_steps = opt.budget_steps;
      if (opt.heldout_timeout_s > 0) sc.portion_timeout_s = opt.heldout_timeout_s;
      pks_study::StudyOptions so;
      so.participants = opt.heldout_participants;
      so.seed = opt.seed;
      so.jobs = opt.jobs;
      so.progress = opt.progress;
      if (opt.progress) std::fprintf(stderr, "  held-out %s:\n", base_name(opt.heldout[s]).c_str());
      const pks_study::StudyResult r = pks_study::run_study(sc, so);
      const std::string dir = opt.out + "/heldout-" + base_name(opt.heldout[s]);
      make_dirs(dir);
      pks_study::write_study(sc, so, r, dir);
      PairedData d;
      for (size_t i = 0; i + 1 < r.trials.size(); i += 2) {
        const pks_study::TrialResult& a = r.trials[i];
        const pks_study::TrialResult& b = r.trials[i + 1];
        if (a.controller != 0 || b.controller != 1) throw std::logic_error("trial order");
        d.le_p.push_back(a.metrics.local_error);
        d.le_t.push_back(b.metrics.local_error);
        d.hea_p.push_back(r.hea[i]);
        d.hea_t.push_back(r.hea[i + 1]);
        d.path_p.push_back(a.metrics.path);
        d.path_t.push_back(b.metrics.path);
        d.fail_p += a.failures;
        d.fail_t += b.failures;
      }
      HeldoutReport h = summarise(base_name(opt.heldout[s]), d, r.hea_threshold, opt.seed * 7919 + s);
      h.wall_s = seconds_since(th0);
      res.heldout.push_back(h);
      for (int k = 0; k < 6; ++k) {
        std::vector<double>* src[6] = {&d.le_p, &d.le_t, &d.hea_p, &d.hea_t, &d.path_p, &d.path_t};
        std::vector<double>* dst[6] = {&pooled.le_p, &pooled.le_t, &pooled.hea_p, &pooled.hea_t, &pooled.path_p, &pooled.path_t};
        dst[k]->insert(dst[k]->end(), src[k]->begin(), src[k]->end());
      }
      pooled.fail_p += d.fail_p;
      pooled.fail_t += d.fail_t;
    }
    res.heldout.push_back(summarise("pooled", pooled, 0.0, opt.seed * 7919 + 999));
    const HeldoutReport& P = res.heldout.back();
    std::ostringstream j;
    j << "{\n  \"date\": \"" << date << "\",\n  \"seed\": " << opt.seed << ",\n  \"heldout\": [";
    for (size_t s = 0; s < opt.heldout.size(); ++s) j << (s ? ", " : "") << "\"" << opt.heldout[s] << "\"";
    j << "],\n  \"weights_paper\": {\"distance\": " << paper.distance << ", \"manipulability\": "
      << paper.manipulability << ", \"joint_limit\": " << paper.joint_limit << ", \"limit_zone\": " << paper.limit_zone
      << "},\n  \"weights_tuned\": {\"distance\": " << w.distance << ", \"manipulability\": " << w.manipulability
      << ", \"joint_limit\": " << w.joint_limit << ", \"limit_zone\": " << w.limit_zone << "},\n"
      << "  \"trials_per_controller\": " << P.trials << ",\n"
      << "  \"local_error_paper\": " << fmt(P.le_paper.mean, "%.10g") << ",\n"
      << "  \"local_error_tuned\": " << fmt(P.le_tuned.mean, "%.10g") << ",\n"
      << "  \"hea_paper\": " << fmt(P.hea_paper.mean, "%.10g") << ",\n"
      << "  \"hea_tuned\": " << fmt(P.hea_tuned.mean, "%.10g") << ",\n"
      << "  \"path_distance_paper\": " << fmt(P.path_paper.mean, "%.10g") << ",\n"
      << "  \"path_distance_tuned\": " << fmt(P.path_tuned.mean, "%.10g") << ",\n"
      << "  \"ci95\": {\"local_error_paper\": [" << fmt(P.le_paper.lo, "%.10g") << ", " << fmt(P.le_paper.hi, "%.10g")
      << "], \"local_error_tuned\": [" << fmt(P.le_tuned.lo, "%.10g") << ", " << fmt(P.le_tuned.hi, "%.10g")
      << "], \"hea_paper\": [" << fmt(P.hea_paper.lo, "%.10g") << ", " << fmt(P.hea_paper.hi, "%.10g")
      << "], \"hea_tuned\": [" << fmt(P.hea_tuned.lo, "%.10g") << ", " << fmt(P.hea_tuned.hi, "%.10g")
      << "], \"path_distance_paper\": [" << fmt(P.path_paper.lo, "%.10g") << ", " << fmt(P.path_paper.hi, "%.10g")
      << "], \"path_distance_tuned\": [" << fmt(P.path_tuned.lo, "%.10g") << ", " << fmt(P.path_tuned.hi, "%.10g")
      << "]},\n"
      << "  \"change\": {\"local_error\": " << json_stat(P.le_change) << ", \"hea\": " << json_stat(P.hea_change)
      << ", \"path_distance\": " << json_stat(P.path_change) << "},\n"
      << "  \"failures_paper\": " << P.failures_paper << ",\n  \"failures_tuned\": " << P.failures_tuned << ",\n"
      << "  \"bar_local_error_10pct_lower\": " << (P.le_change.mean <= -0.10 ? "true" : "false") << ",\n"
      << "  \"per_scenario\": [";
    for (size_t s = 0; s + 1 < res.heldout.size(); ++s) {
      const HeldoutReport& h = res.heldout[s];
      j << (s ? "," : "") << "\n    {\"scenario\": \"" << h.scenario << "\", \"trials_per_controller\": " << h.trials
        << ", \"hea_threshold\": " << fmt(h.hea_threshold, "%.10g")
        << ", \"local_error_paper\": " << json_stat(h.le_paper) << ", \"local_error_tuned\": " << json_stat(h.le_tuned)
        << ", \"hea_paper\": " << json_stat(h.hea_paper) << ", \"hea_tuned\": " << json_stat(h.hea_tuned)
        << ", \"path_distance_paper\": " << json_stat(h.path_paper) << ", \"path_distance_tuned\": " << json_stat(h.path_tuned)
        << ", \"local_error_change\": " << json_stat(h.le_change) << ", \"hea_change\": " << json_stat(h.hea_change)
        << ", \"path_distance_change\": " << json_stat(h.path_change) << ", \"failures_paper\": " << h.failures_paper
        << ", \"failures_tuned\": " << h.failures_tuned << ", \"wall_s\": " << fmt(h.wall_s, "%.1f") << "}";
    }
    j << "\n  ]\n}\n";
    write_file(opt.out + "/report.json", j.str());
  }
  res.wall_s = seconds_since(t0);
  return res;
}

}  // namespace pks_tune
