// SPDX-License-Identifier: MIT
#include "pks_study/prediction.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "pks/operator_model.hpp"
#include "pks/rng.hpp"

namespace pks_study {

namespace {

constexpr int kMaxGoals = 8;
using Model = pks::OperatorModel<kMaxGoals>;

// The pose the operator's real commands reach from stream[i0] after w seconds.
pks::Pose integrate_actual(const std::vector<OperatorStep>& s, size_t i0, double w) {
  pks::Pose p = s[i0].pose;
  const double t0 = s[i0].t, t1 = t0 + w;
  for (size_t j = i0; j + 1 < s.size() && s[j].t < t1; ++j) {
    const double d = std::fmin(s[j + 1].t, t1) - s[j].t;
    if (d > 0.0 && s[j].u.squaredNorm() > 0.0) p = pks::apply_twist(p, s[j].u, d);
  }
  return p;
}

// The pose one rollout of the model reaches from `from` after w seconds (rollout step dt).
pks::Pose integrate_model(const Model& m, const pks::Pose& from, double w, double dt,
                          pks::Rng* rng) {
  pks::Pose p = from;
  const int goal = m.sample_goal(rng);
  for (double done = 0.0; done < w - 1e-9;) {
    const double d = std::fmin(dt, w - done);
    p = pks::apply_twist(p, m.sample_command(p, goal, rng), d);
    done += d;
  }
  return p;
}

}  // namespace

void PredictionSums::add(const PredictionSums& o) {
  for (size_t m = 0; m < sum.size(); ++m)
    for (size_t w = 0; w < sum[m].size(); ++w) {
      sum[m][w] += o.sum[m][w];
      n[m][w] += o.n[m][w];
    }
}

PredictionSums empty_prediction_sums(const PredictionOptions& opt) {
  PredictionSums r;
  r.windows_s = opt.windows_s;
  r.sum.assign(r.models.size(), std::vector<double>(opt.windows_s.size(), 0.0));
  r.n.assign(r.models.size(), std::vector<long>(opt.windows_s.size(), 0));
  return r;
}

PredictionSums evaluate_prediction(const std::vector<OperatorStep>& stream,
                                   const std::vector<pks::Pose>& goals,
                                   const PredictionOptions& opt) {
  PredictionSums r = empty_prediction_sums(opt);
  if (goals.size() > static_cast<size_t>(kMaxGoals))
    throw std::runtime_error("evaluate_prediction: more than 8 goals");
  const pks::OperatorModelKind kinds[3] = {pks::OperatorModelKind::kLine,
                                           pks::OperatorModelKind::kGoal,
                                           pks::OperatorModelKind::kGamepad};
  Model models[3];
  for (int k = 0; k < 3; ++k) {
    pks::Params p = opt.params;
    p.op_model = kinds[k];
    models[k].configure(p);
    models[k].reset_commands();
    models[k].set_goals(goals.data(), static_cast<int>(goals.size()));
  }
  const double dt = opt.params.dt;
  double next_eval = -HUGE_VAL;
  bool commanded = false;
  long instant = 0;
  for (size_t i = 0; i < stream.size(); ++i) {
    const OperatorStep& st = stream[i];
    // The models' state at st.t: everything observed before this step (the command of this step
    // is what is to be predicted, together with the following ones).
    if (commanded && st.t >= next_eval) {
      next_eval = st.t + opt.every_s - 1e-9;
      ++instant;
      for (size_t w = 0; w < opt.windows_s.size(); ++w) {
        const double win = opt.windows_s[w];
        if (stream.back().t < st.t + win) continue;
        const pks::Pose actual = integrate_actual(stream, i, win);
        r.sum[0][w] += pks::pose_distance(actual, st.pose);  // zero: the pose stays
        ++r.n[0][w];
        for (int k = 0; k < 3; ++k) {
          pks::Rng rng(opt.seed * 0x9e3779b97f4a7c15ULL + static_cast<std::uint64_t>(instant) * 16 +
                       static_cast<std::uint64_t>(w));
          double e = 0.0;
          for (int s = 0; s < opt.samples; ++s)
            e += pks::pose_distance(actual, integrate_model(models[k], st.pose, win, dt, &rng));
          r.sum[static_cast<size_t>(k) + 1][w] += e / opt.samples;
          ++r.n[static_cast<size_t>(k) + 1][w];
        }
      }
    }
    for (int k = 0; k < 3; ++k) {
      if (st.gripper_event) models[k].reset_belief();
      if (st.observe && st.u.squaredNorm() > 0.0) models[k].observe(st.pose, st.u);
    }
    commanded = commanded || st.u.squaredNorm() > 0.0;
  }
  return r;
}

std::string prediction_table_md(const std::vector<std::string>& labels,
                                const std::vector<PredictionSums>& rows) {
  std::string out;
  char buf[256];
  for (size_t i = 0; i < rows.size(); ++i) {
    const PredictionSums& r = rows[i];
    if (i == 0) {
      out += "| data | model |";
      for (double w : r.windows_s) {
        std::snprintf(buf, sizeof buf, " error %g s |", w);
        out += buf;
      }
      out += " instants |\n|---|---|";
      for (size_t w = 0; w < r.windows_s.size(); ++w) out += "---|";
      out += "---|\n";
    }
    for (size_t m = 0; m < r.models.size(); ++m) {
      out += "| " + labels[i] + " | " + r.models[m] + " |";
      for (size_t w = 0; w < r.windows_s.size(); ++w) {
        std::snprintf(buf, sizeof buf, " %.4f |", r.mean(m, w));
        out += buf;
      }
      std::snprintf(buf, sizeof buf, " %ld |\n", r.n[m].empty() ? 0L : r.n[m][0]);
      out += buf;
    }
  }
  return out;
}

std::string prediction_csv(const std::vector<std::string>& labels,
                           const std::vector<PredictionSums>& rows) {
  std::string out = "data,model,window_s,mean_error,instants\n";
  char buf[512];
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t m = 0; m < rows[i].models.size(); ++m)
      for (size_t w = 0; w < rows[i].windows_s.size(); ++w) {
        std::snprintf(buf, sizeof buf, "%s,%s,%g,%.10g,%ld\n", labels[i].c_str(),
                      rows[i].models[m].c_str(), rows[i].windows_s[w], rows[i].mean(m, w),
                      rows[i].n[m][w]);
        out += buf;
      }
  return out;
}

}  // namespace pks_study
