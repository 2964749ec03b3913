// SPDX-License-Identifier: MIT
#include "pks_study/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pks/kinematics.hpp"

namespace pks_study {

TrajectoryMetrics measure_poses(const std::vector<Sample>& s, const std::vector<pks::Pose>& poses,
                                const pks::JointType* types) {
  if (poses.size() != s.size()) throw std::invalid_argument("measure_poses: one pose per sample");
  TrajectoryMetrics m;
  for (size_t k = 1; k < s.size(); ++k) {
    const Sample& a = s[k - 1];
    const Sample& b = s[k];
    double dq = 0.0, dq_max = 0.0;
    for (int j = 0; j < 7; ++j) {
      const double d = std::fabs(pks::joint_difference(b.q(j), a.q(j), types[j]));
      dq += d;
      dq_max = std::max(dq_max, d);
    }
    const bool no_command = !(a.u.squaredNorm() > 0.0);
    if (no_command && dq_max < kStationaryRad) {
      ++m.idle;
      continue;
    }
    m.path += pks::pose_distance(poses[k - 1], poses[k]);
    m.joint += dq;
    // The ideal pose: the previous recorded pose moved by the last twist over the interval.
    const pks::Pose ideal = pks::apply_twist(poses[k - 1], a.u, b.t - a.t);
    const double e = pks::pose_distance(poses[k], ideal);
    m.local_error += e * e;
    m.errors.push_back(e);
  }
  return m;
}

TrajectoryMetrics measure(const std::vector<Sample>& s, const pks::RobotModel& robot) {
  std::vector<pks::Pose> poses(s.size());
  for (size_t k = 0; k < s.size(); ++k) {
    double rot[9];
    robot.fk(s[k].q.data(), poses[k].p.data(), rot);
    poses[k].R = Eigen::Map<const pks::Mat3>(rot);
  }
  return measure_poses(s, poses, robot.joint_types);
}

double percentile(std::vector<double> x, double p) {
  if (x.empty()) throw std::invalid_argument("percentile of an empty set");
  std::sort(x.begin(), x.end());
  const double r = (static_cast<double>(x.size()) - 1.0) * p / 100.0;
  const size_t lo = static_cast<size_t>(std::floor(r));
  const size_t hi = std::min(lo + 1, x.size() - 1);
  const double f = r - static_cast<double>(lo);
  return x[lo] + (x[hi] - x[lo]) * f;
}

double hea_threshold(const std::vector<const std::vector<double>*>& all_errors) {
  std::vector<double> all;
  for (const auto* e : all_errors) all.insert(all.end(), e->begin(), e->end());
  return percentile(std::move(all), 95.0);
}

int count_above(const std::vector<double>& errors, double threshold) {
  int n = 0;
  for (double e : errors) n += e > threshold ? 1 : 0;
  return n;
}

std::vector<double> binned_squared_error(const std::vector<double>& errors, int bins) {
  std::vector<double> out(static_cast<size_t>(bins), 0.0);
  if (errors.empty() || bins <= 0) return out;
  const size_t n = errors.size();
  for (int b = 0; b < bins; ++b) {
    size_t lo = n * static_cast<size_t>(b) / static_cast<size_t>(bins);
    size_t hi = n * static_cast<size_t>(b + 1) / static_cast<size_t>(bins);
    if (hi <= lo) {  // fewer actions than bins: the action this part falls in
      lo = std::min(lo, n - 1);
      hi = lo + 1;
    }
    double sum = 0.0;
    for (size_t i = lo; i < hi; ++i) sum += errors[i] * errors[i];
    out[static_cast<size_t>(b)] = sum / static_cast<double>(hi - lo);
  }
  return out;
}

}  // namespace pks_study
