// SPDX-License-Identifier: MIT
// pks-ros-check: checks a bag recorded (rosbag record) from predikcs_node's cycle log
// (~cycle, std_msgs/String JSON: every input pks_step saw and its output, 17 digits), docs/ros.md.
//
//   pks-ros-check BAG --follow [--robot NAME] [--accel A --period P] [--min-checked N] [--damping L]
//       every successful cycle's guarantees, as seen from outside: with no flag that changes the
//       task part (saturation, damping, stale, zero twist, outside a limit, acceleration limit)
//       J(q) qdot equals the operator's twist (1e-9; with --damping, the damped least-squares
//       law's J J^T (J J^T + L^2 I)^-1 u); a zero twist gives exactly zero; a stale
//       twist never speeds a joint up, never reverses it, and slows it by at most accel x period;
//       a refused cycle commands exactly zero. Prints counts; exit 1 on any violation.
//   pks-ros-check BAG --replay KIND --seed S --period P [--recording ORIGINAL.bag]
//       the same inputs, in the same order, through pks-replay's controller (pks_study's adapter,
//       tools/study/src/core_adapter.cpp, as tools/replay builds it: kind KIND, the line operator
//       model for PrediKCS, seed S, period P, the cycle's unit budget); every output must match
//       the node's to 1e-12. With --recording, every twist the node used must be one of the
//       recording's, in recorded order (the conversion and rosbag play kept them).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "pks_robots/registry.hpp"
#include "pks_study/controllers.hpp"
#include "pks_tools/rosbag.hpp"
#include "predikcs.h"

namespace {

struct Cycle {
  double now_s = 0, twist_time_s = 0;
  int dof = 0, has_qdot = 0, gripper_events = 0, status = 0;
  long long max_units = 0, budget_ns = 0, search_units = 0;
  unsigned flags = 0;
  double q[7] = {0}, qdot[7] = {0}, twist[6] = {0}, out[7] = {0};
  bool nonfinite = false;
};

double one(const pks_tools::rosbag::JsonNumberArrays& j, const char* k) {
  const std::vector<double>* v = j.find(k);
  if (v == nullptr || v->size() != 1) throw std::runtime_error(std::string("cycle log: no scalar \"") + k + "\"");
  return (*v)[0];
}
void arr(const pks_tools::rosbag::JsonNumberArrays& j, const char* k, double* out, size_t n) {
  const std::vector<double>* v = j.find(k);
  if (v == nullptr || v->size() != n) throw std::runtime_error(std::string("cycle log: \"") + k + "\" is not " + std::to_string(n) + " numbers");
  std::copy(v->begin(), v->end(), out);
}

std::vector<Cycle> read_cycles(const std::string& path) {
  const pks_tools::rosbag::Bag bag = pks_tools::rosbag::Bag::open(path);
  std::vector<Cycle> out;
  for (const pks_tools::rosbag::Message& m : bag.messages()) {
    const std::string& topic = m.connection->topic;
    if (topic.size() < 6 || topic.compare(topic.size() - 6, 6, "/cycle") != 0) continue;
    if (m.connection->type != "std_msgs/String") throw std::runtime_error(topic + " is not std_msgs/String");
    const auto j = pks_tools::rosbag::parse_json_number_arrays(pks_tools::rosbag::decode_std_string(m.data, topic), topic);
    Cycle c;
    c.now_s = one(j, "now_s");
    c.twist_time_s = one(j, "twist_time_s");
    c.dof = static_cast<int>(one(j, "dof"));
    c.has_qdot = static_cast<int>(one(j, "has_qdot"));
    c.gripper_events = static_cast<int>(one(j, "gripper_events"));
    c.max_units = static_cast<long long>(one(j, "max_units"));
    c.budget_ns = static_cast<long long>(one(j, "budget_ns"));
    c.status = static_cast<int>(one(j, "status"));
    c.flags = static_cast<unsigned>(one(j, "flags"));
    c.search_units = static_cast<long long>(one(j, "search_units"));
    c.nonfinite = one(j, "nonfinite") != 0.0;
    arr(j, "q", c.q, 7);
    arr(j, "qdot", c.qdot, 7);
    arr(j, "twist", c.twist, 6);
    arr(j, "out", c.out, 7);
    out.push_back(c);
  }
  // rosbag record writes in arrival order, which is publication order for one publisher.
  return out;
}

void usage() {
  std::fprintf(stderr,
               "usage: pks-ros-check BAG --follow [--robot NAME] [--accel A] [--period P] [--min-checked N] [--damping L]\n"
               "       pks-ros-check BAG --replay KIND --seed S --period P [--recording BAG]\n");
}

// x = A^-1 b for a 6x6 symmetric positive definite A (Gaussian elimination with pivoting).
void solve6(double A[6][6], double b[6]) {
  for (int c = 0; c < 6; ++c) {
    int p = c;
    for (int r = c + 1; r < 6; ++r)
      if (std::fabs(A[r][c]) > std::fabs(A[p][c])) p = r;
    std::swap(A[c], A[p]);
    std::swap(b[c], b[p]);
    for (int r = c + 1; r < 6; ++r) {
      const double f = A[r][c] / A[c][c];
      for (int k = c; k < 6; ++k) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int c = 5; c >= 0; --c) {
    for (int k = c + 1; k < 6; ++k) b[c] -= A[c][k] * b[k];
    b[c] /= A[c][c];
  }
}

int follow(const std::vector<Cycle>& cs, const std::string& robot, double accel, double period, long min_checked,
           double damping) {
  pks_config_t cfg;
  if (pks_config_default(&cfg, PKS_PRESET_MIN_NORM, robot.c_str()) != PKS_OK) throw std::runtime_error("unknown robot " + robot);
  cfg.profile = PKS_PROFILE_MCU;
  const size_t align = pks_controller_align();
  std::vector<unsigned char> mem(pks_controller_size(PKS_PROFILE_MCU) + align);
  void* p = mem.data() + (align - reinterpret_cast<uintptr_t>(mem.data()) % align) % align;
  pks_controller_t* ctl = nullptr;
  const pks_status_t st = pks_init(p, pks_controller_size(PKS_PROFILE_MCU), &cfg, &ctl);
  if (st != PKS_OK) throw std::runtime_error(std::string("pks_init: ") + pks_status_str(st));
  long checked = 0, zero = 0, stale = 0, refused = 0, other = 0, bad = 0;
  double worst = 0.0;
  const unsigned task_changing = PKS_FLAG_SATURATED | PKS_FLAG_NEAR_SINGULAR | PKS_FLAG_STALE | PKS_FLAG_ZERO_TWIST |
                                 PKS_FLAG_OUTSIDE_LIMITS | PKS_FLAG_ACCEL_LIMITED;
  const double* prev = nullptr;
  for (size_t i = 0; i < cs.size(); ++i) {
    const Cycle& c = cs[i];
    auto fail = [&](const std::string& what) {
      if (++bad <= 10) std::fprintf(stderr, "pks-ros-check: cycle %zu (t %.4f): %s\n", i, c.now_s, what.c_str());
    };
    if (c.status != PKS_OK) {
      ++refused;
      for (double x : c.out)
        if (x != 0.0) fail("a refused cycle commands non-zero");
    } else if (c.flags & PKS_FLAG_ZERO_TWIST) {
      ++zero;
      for (double x : c.out)
        if (x != 0.0 && !(c.flags & PKS_FLAG_ACCEL_LIMITED)) fail("a zero twist commands non-zero");
    } else if (c.flags & PKS_FLAG_STALE) {
      ++stale;
      if (prev != nullptr)
        for (int j = 0; j < 7; ++j) {
          if (std::fabs(c.out[j]) > std::fabs(prev[j]) + 1e-12) fail("stale ramp speeds joint " + std::to_string(j) + " up");
          if (c.out[j] * prev[j] < 0.0) fail("stale ramp reverses joint " + std::to_string(j));
          if (accel > 0.0 && std::fabs(c.out[j] - prev[j]) > accel * period + 1e-9)
            fail("stale ramp slows joint " + std::to_string(j) + " faster than the acceleration limit");
        }
    } else if ((c.flags & task_changing) == 0 && !c.nonfinite) {
      double J[42];
      if (pks_jacobian(ctl, c.q, J) != PKS_OK) {
        fail("pks_jacobian refused q");
      } else {
        // The task velocity the law owes: u, or for damped least squares (an independent
        // statement of it) J J^T (J J^T + lambda^2 I)^-1 u.
        double want[6];
        std::copy(c.twist, c.twist + 6, want);
        if (damping > 0.0) {
          double A[6][6], y[6];
          for (int r = 0; r < 6; ++r)
            for (int k = 0; k < 6; ++k) {
              A[r][k] = r == k ? damping * damping : 0.0;
              for (int j = 0; j < 7; ++j) A[r][k] += J[6 * j + r] * J[6 * j + k];
            }
          std::copy(c.twist, c.twist + 6, y);
          solve6(A, y);  // y = (J J^T + l^2 I)^-1 u; want = u - l^2 y
          for (int r = 0; r < 6; ++r) want[r] = c.twist[r] - damping * damping * y[r];
        }
        double e = 0.0, un = 0.0;
        for (int r = 0; r < 6; ++r) {
          double t = 0.0;
          for (int j = 0; j < 7; ++j) t += J[6 * j + r] * c.out[j];
          e = std::max(e, std::fabs(t - want[r]));
          un = std::max(un, std::fabs(c.twist[r]));
        }
        worst = std::max(worst, e);
        if (e > 1e-9 * (1.0 + un)) fail("J qdot differs from the twist by " + std::to_string(e));
        ++checked;
      }
    } else {
      ++other;
    }
    prev = c.out;
  }
  std::printf("pks-ros-check: %zu cycles: %ld followed the twist (max |J qdot - u| %.3g), %ld zero-twist, %ld stale, "
              "%ld refused, %ld other; %ld violations\n",
              cs.size(), checked, worst, zero, stale, refused, other, bad);
  if (checked < min_checked) {
    std::fprintf(stderr, "pks-ros-check: only %ld cycles could be checked against the twist (need %ld)\n", checked, min_checked);
    return 1;
  }
  return bad == 0 ? 0 : 1;
}

int replay(const std::vector<Cycle>& cs, const std::string& kind, unsigned long long seed, double period,
           const std::string& recording) {
  const pks::RobotModel* robot = pks::robots::find("fetch_gripper");
  if (robot == nullptr) throw std::runtime_error("robot fetch_gripper not compiled in");
  pks_study::ControllerSetup s;
  s.spec.label = kind;
  s.spec.kind = kind;
  if (kind.rfind("predikcs", 0) == 0) s.spec.params.emplace_back("op_model", 1.0);  // as pks-replay
  s.robot = robot;
  s.period_s = period;
  s.seed = seed;
  auto ctl = pks_study::make_controller(s);
  ctl->set_goals({});
  double worst = 0.0;
  long bad = 0;
  for (size_t i = 0; i < cs.size(); ++i) {
    const Cycle& c = cs[i];
    if (c.status != PKS_OK || c.dof != 7 || c.has_qdot != 1 || c.budget_ns != 0 || c.nonfinite) {
      std::fprintf(stderr, "pks-ros-check: cycle %zu: status %d dof %d has_qdot %d budget_ns %lld: not a replayable cycle\n",
                   i, c.status, c.dof, c.has_qdot, c.budget_ns);
      return 1;
    }
    pks_study::CycleIn in{c.q, c.qdot, c.twist, c.twist_time_s, c.now_s, c.gripper_events != 0, c.max_units};
    double qdot[7];
    pks_study::CycleStats st;
    ctl->step(in, qdot, &st);
    for (int j = 0; j < 7; ++j) {
      const double e = std::fabs(qdot[j] - c.out[j]);
      worst = std::max(worst, e);
      if (!(e <= 1e-12) && ++bad <= 10)
        std::fprintf(stderr, "pks-ros-check: cycle %zu joint %d: node %.17g, replay %.17g\n", i, j, c.out[j], qdot[j]);
    }
    if (st.search_units != c.search_units && ++bad <= 10)
      std::fprintf(stderr, "pks-ros-check: cycle %zu: node searched %lld units, replay %lld\n", i, c.search_units,
                   static_cast<long long>(st.search_units));
  }
  long matched = 0, moving = 0;
  if (!recording.empty()) {
    const auto rec = pks_tools::rosbag::read_fetch_teleop(recording);
    size_t k = 0;
    for (size_t i = 0; i < cs.size(); ++i) {
      bool zero = true;
      for (double x : cs[i].twist) zero = zero && x == 0.0;
      if (zero) continue;
      ++moving;
      auto same = [&](size_t r) {
        for (int a = 0; a < 6; ++a)
          if (rec[r].twist[static_cast<size_t>(a)] != cs[i].twist[a]) return false;
        return true;
      };
      while (k < rec.size() && !same(k)) ++k;
      if (k == rec.size()) {
        std::fprintf(stderr, "pks-ros-check: cycle %zu: twist not in the recording (in order)\n", i);
        return 1;
      }
      ++matched;
    }
  }
  std::printf("pks-ros-check: %zu cycles through pks-replay's %s controller: max |node - replay| = %.3g rad/s, "
              "%ld mismatches; %ld/%ld moving twists found in the recording in order\n",
              cs.size(), kind.c_str(), worst, bad, matched, moving);
  return bad == 0 && !cs.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    usage();
    return 2;
  }
  const std::string bag = argv[1];
  std::string mode, kind, robot = "fetch_gripper", recording;
  double accel = 0.0, period = 0.01, damping = 0.0;
  unsigned long long seed = 1;
  long min_checked = 1;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) {
        usage();
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--follow") mode = "follow";
    else if (a == "--replay") {
      mode = "replay";
      kind = val();
    } else if (a == "--robot") robot = val();
    else if (a == "--accel") accel = std::atof(val().c_str());
    else if (a == "--period") period = std::atof(val().c_str());
    else if (a == "--seed") seed = std::strtoull(val().c_str(), nullptr, 10);
    else if (a == "--damping") damping = std::atof(val().c_str());
    else if (a == "--min-checked") min_checked = std::atol(val().c_str());
    else if (a == "--recording") recording = val();
    else {
      usage();
      return 2;
    }
  }
  try {
    const std::vector<Cycle> cs = read_cycles(bag);
    if (mode == "follow") return follow(cs, robot, accel, period, min_checked, damping);
    if (mode == "replay") return replay(cs, kind, seed, period, recording);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pks-ros-check: %s\n", e.what());
    return 1;
  }
  usage();
  return 2;
}
