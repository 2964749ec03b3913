// SPDX-License-Identifier: MIT
// pks-can-teleop: a firmware-like teleoperation loop on CAN. Every 10 ms it reads the joint
// states the drives sent (port/can_link.h over the SocketCAN port), takes the operator's twist
// (a simulated operator doing the study's task, or a recording), runs pks_step (predikcs.h)
// with a time budget, and sends one VELOCITY frame per joint. It prints cycle statistics
// (deadline misses, worst cycle time), how well the arm tracked the operator, and every
// counter of the link.
//
// Safety behaviour (docs/can-protocol.md):
//   - it enables the drives and starts stepping only when every drive reports ENABLED;
//   - stale feedback (older than --feedback-timeout-ms), a drive that leaves ENABLED after the
//     start, an error-passive or bus-off report or a failing port latch a fault: the link then
//     commands rest (QUICK_STOP once, zero velocities) until the loop ends;
//   - when the operator stream stops, the controller's stale-twist guard ramps the arm to rest;
//   - SIGINT/SIGTERM: QUICK_STOP, summary, exit. SIGKILL: the drives' own watchdogs stop them.
// Nothing is allocated in the cycle: the controller lives in static memory, the link and the
// port in static structs (a recording is read into memory before the loop starts).
//
// Time: --clock real (default) paces the loop on CLOCK_MONOTONIC, one cycle per period, as
// firmware would. --clock sim runs in simulated time: the controller's time advances by one
// period per cycle and, instead of sleeping, the loop waits for every drive's STATE answering
// its last command (drives in lockstep, pks-can-drive-sim --lockstep), so the run is the same
// however slow the machine (an emulated one under qemu). Either way the budget of pks_step is
// real time, and a cycle whose work took longer than the period counts as a deadline miss.
//
// Usage: pks-can-teleop [--iface vcan0] [--seconds 20] [--operator sim|FILE.bag] [--clock real|sim]
//          [--operator-seconds S] [--preset NAME] [--profile mcu|desktop] [--budget-ms 3]
//          [--budget-units N]
//          [--rate-hz 100] [--first-node 0x11] [--feedback-timeout-ms 50] [--print-every N]
//          [--idle-search] [--seed N] [--print-q0]
// --print-q0 prints the start pose the drives must have (the study's, or the recording's first
// joint state) as q1,q2,... and exits.
// Exit status: 0 when the run ended without a fault, 3 when it ended in a fault (the arm at
// rest), 1 when the interface or the controller could not be set up, 2 for a usage error.
#include <array>
#include <atomic>
#include <cinttypes>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "can_link.h"
#include "pks_socketcan.h"
#include "pks_tools/rosbag.hpp"
#include "predikcs.h"

namespace {

constexpr int kDof = 7;

std::atomic<int> g_signal{0};
void on_signal(int s) { g_signal = s; }

alignas(PKS_CONTROLLER_ALIGN) unsigned char g_mem[PKS_CONTROLLER_SIZE_DESKTOP];
pks_socketcan_t g_can;
pks_can_link_t g_link;

// ---- small rigid-body helpers (3x3 column-major, as pks_fk returns) ------------------------
struct Pose {
  double p[3];
  double R[9];  // column-major
};

double R_at(const double* R, int r, int c) { return R[3 * c + r]; }

// Rotation vector (axis * angle) of Ra * Rb^T: the world-frame rotation from b to a.
void rotation_error(const double* Ra, const double* Rb, double w[3]) {
  double M[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += R_at(Ra, r, k) * R_at(Rb, c, k);
      M[r][c] = s;
    }
  const double tr = M[0][0] + M[1][1] + M[2][2];
  const double cosang = std::fmax(-1.0, std::fmin(1.0, 0.5 * (tr - 1.0)));
  const double ang = std::acos(cosang);
  double v[3] = {M[2][1] - M[1][2], M[0][2] - M[2][0], M[1][0] - M[0][1]};
  const double s = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (s < 1e-9) {
    if (ang < 1e-6) {
      w[0] = w[1] = w[2] = 0;
      return;
    }
    // Near pi: the axis is the column of (M + I) with the largest norm.
    int best = 0;
    double bn = -1;
    for (int c = 0; c < 3; ++c) {
      const double n = std::sqrt((M[0][c] + (c == 0)) * (M[0][c] + (c == 0)) +
                                 (M[1][c] + (c == 1)) * (M[1][c] + (c == 1)) +
                                 (M[2][c] + (c == 2)) * (M[2][c] + (c == 2)));
      if (n > bn) bn = n, best = c;
    }
    for (int r = 0; r < 3; ++r) w[r] = ang * (M[r][best] + (r == best)) / bn;
    return;
  }
  for (int i = 0; i < 3; ++i) w[i] = ang * v[i] / s;
}

// The paper's pose distance (eq. 22): 2.67 x metres + geodesic radians.
double pose_distance(const Pose& a, const Pose& b) {
  double w[3];
  rotation_error(a.R, b.R, w);
  const double dp = std::sqrt((a.p[0] - b.p[0]) * (a.p[0] - b.p[0]) + (a.p[1] - b.p[1]) * (a.p[1] - b.p[1]) +
                              (a.p[2] - b.p[2]) * (a.p[2] - b.p[2]));
  return 2.67 * dp + std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
}

// The pose after holding twist (lin, ang) for dt (rotation by exp([ang dt]x) in the world frame).
Pose apply_twist(const Pose& a, const double lin[3], const double ang[3], double dt) {
  Pose b;
  for (int i = 0; i < 3; ++i) b.p[i] = a.p[i] + lin[i] * dt;
  const double wx = ang[0] * dt, wy = ang[1] * dt, wz = ang[2] * dt;
  const double th = std::sqrt(wx * wx + wy * wy + wz * wz);
  double E[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  if (th > 1e-12) {
    const double kx = wx / th, ky = wy / th, kz = wz / th, c = std::cos(th), s = std::sin(th), v = 1 - c;
    E[0][0] = c + kx * kx * v; E[0][1] = kx * ky * v - kz * s; E[0][2] = kx * kz * v + ky * s;
    E[1][0] = ky * kx * v + kz * s; E[1][1] = c + ky * ky * v; E[1][2] = ky * kz * v - kx * s;
    E[2][0] = kz * kx * v - ky * s; E[2][1] = kz * ky * v + kx * s; E[2][2] = c + kz * kz * v;
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += E[r][k] * R_at(a.R, k, c);
      b.R[3 * c + r] = s;
    }
  return b;
}

// ---- operators ------------------------------------------------------------------------------

// The study's Task 1 as a gamepad operator would do it (tools/demo's operator): one mode at a
// time (angular until the gripper points down, then linear), per-axis caps 0.075 m/s and
// 0.2 rad/s, proportional toward each waypoint in turn. Waypoints in torso_lift_link: above a
// cube on the floor 0.45 m in front of base_link, 0.20 m above the floor, back up
// (../shared/notes/fetch-task-geometry.md).
struct SimOperator {
  static constexpr int kWaypoints = 3;
  Pose wp[kWaypoints];
  int next = 0;
  SimOperator() {
    const double kBaseToTorsoX = 0.086875, kBaseToTorsoZ = 0.37743;  // fetch.urdf, torso at 0
    const double down[9] = {0, 0, -1, 0, 1, 0, 1, 0, 0};  // column-major: gripper x axis down
    const double x = 0.45 + kBaseToTorsoX;
    const double z[kWaypoints] = {0.45 - kBaseToTorsoZ, 0.20 - kBaseToTorsoZ, 0.45 - kBaseToTorsoZ};
    for (int i = 0; i < kWaypoints; ++i) {
      wp[i].p[0] = x;
      wp[i].p[1] = 0.0;
      wp[i].p[2] = z[i];
      std::memcpy(wp[i].R, down, sizeof down);
    }
  }
  bool done() const { return next >= kWaypoints; }
  void command(const Pose& ee, double lin[3], double ang[3]) {
    lin[0] = lin[1] = lin[2] = ang[0] = ang[1] = ang[2] = 0;
    if (done()) return;
    const Pose& g = wp[next];
    double dl[3] = {g.p[0] - ee.p[0], g.p[1] - ee.p[1], g.p[2] - ee.p[2]}, da[3];
    rotation_error(g.R, ee.R, da);
    const double nl = std::sqrt(dl[0] * dl[0] + dl[1] * dl[1] + dl[2] * dl[2]);
    const double na = std::sqrt(da[0] * da[0] + da[1] * da[1] + da[2] * da[2]);
    if (nl < 0.01 && na < 0.05) {
      ++next;
      return;
    }
    if (na >= 0.05) {
      for (int i = 0; i < 3; ++i) ang[i] = std::fmax(-0.2, std::fmin(0.2, 1.5 * da[i]));
    } else {
      for (int i = 0; i < 3; ++i) lin[i] = std::fmax(-0.075, std::fmin(0.075, 1.5 * dl[i]));
    }
  }
};

// A recording's operator (../shared/data/fetch-teleop): its twists replayed on their own time
// base (from the first message), its first joint state as the start pose.
struct Recording {
  std::vector<double> t;
  std::vector<std::array<double, 6>> twist;
  double q0[kDof];
  std::size_t idx = 0;
  bool load(const std::string& path) {
    try {
      const auto s = pks_tools::rosbag::read_fetch_teleop(path);
      if (s.empty()) return false;
      for (const auto& m : s) {
        t.push_back(m.t - s.front().t);
        twist.push_back(m.twist);
      }
      for (int j = 0; j < kDof; ++j) q0[j] = s.front().q[j];
      return true;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pks-can-teleop: %s\n", e.what());
      return false;
    }
  }
  double span() const { return t.empty() ? 0 : t.back(); }
  // The newest sample at or before `now` (seconds since the start). Amortised O(1).
  bool at(double now, double lin[3], double ang[3], double* stamp) {
    while (idx + 1 < t.size() && t[idx + 1] <= now) ++idx;  // bound: the recording's length
    if (t.empty() || t[idx] > now) return false;
    for (int i = 0; i < 3; ++i) lin[i] = twist[idx][i], ang[i] = twist[idx][3 + i];
    *stamp = t[idx];
    return true;
  }
};

struct Options {
  std::string iface = "vcan0";
  std::string robot = "fetch_gripper";
  std::string op = "sim";
  double seconds = 20.0;
  double operator_seconds = -1;  // default: seconds - 2 (sim) or the recording's span
  std::string preset = "predikcs_on_robot";
  std::string profile = "mcu";
  double budget_ms = 3.0;
  long budget_units = PKS_MAX_BUDGET_UNITS;
  double rate_hz = 100.0;
  int first_node = PKS_CAN_DEFAULT_FIRST_DRIVE_NODE;
  double feedback_timeout_ms = 50.0;
  int print_every = 100;
  bool idle_search = false;
  bool print_q0 = false;
  bool sim_clock = false;
  std::uint64_t seed = 1;
};

int preset_code(const std::string& s) {
  const char* names[] = {"min_norm", "damped", "gradient_projection", "predikct", "predikcs_short",
                         "predikcs_long", "predikcs_on_robot", "min_norm_sns", "damped_sns",
                         "servo_like", "predikcs"};
  static_assert(sizeof(names) / sizeof(names[0]) == PKS_PRESET_COUNT, "a name per preset");
  for (int i = 0; i < PKS_PRESET_COUNT; ++i)
    if (s == names[i]) return i;
  return -1;
}

void usage() {
  std::fprintf(stderr,
               "usage: pks-can-teleop [--iface vcan0] [--seconds 20] [--operator sim|FILE.bag] [--clock real|sim]\n"
               "         [--operator-seconds S] [--preset predikcs_on_robot] [--profile mcu|desktop]\n"
               "         [--budget-ms 3] [--budget-units N] [--rate-hz 100] [--first-node 0x11] [--feedback-timeout-ms 50]\n"
               "         [--print-every 100] [--idle-search] [--seed N] [--print-q0]\n");
}

const char* fault_names(std::uint32_t f, char* buf, std::size_t n) {
  buf[0] = 0;
  const char* names[] = {"bus-off", "error-passive", "tx-failed", "rx-failed", "loop"};
  for (int i = 0; i < 5; ++i)
    if (f & (1u << i)) {
      if (buf[0]) std::strncat(buf, "+", n - std::strlen(buf) - 1);
      std::strncat(buf, names[i], n - std::strlen(buf) - 1);
    }
  if (!buf[0]) std::snprintf(buf, n, "none");
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) { usage(); std::exit(2); }
      return argv[++i];
    };
    if (a == "--iface") o.iface = next();
    else if (a == "--seconds") o.seconds = std::atof(next());
    else if (a == "--operator") o.op = next();
    else if (a == "--operator-seconds") o.operator_seconds = std::atof(next());
    else if (a == "--preset") o.preset = next();
    else if (a == "--profile") o.profile = next();
    else if (a == "--budget-ms") o.budget_ms = std::atof(next());
    else if (a == "--budget-units") o.budget_units = std::atol(next());
    else if (a == "--rate-hz") o.rate_hz = std::atof(next());
    else if (a == "--first-node") o.first_node = static_cast<int>(std::strtol(next(), nullptr, 0));
    else if (a == "--feedback-timeout-ms") o.feedback_timeout_ms = std::atof(next());
    else if (a == "--print-every") o.print_every = std::atoi(next());
    else if (a == "--idle-search") o.idle_search = true;
    else if (a == "--print-q0") o.print_q0 = true;
    else if (a == "--clock") {
      const std::string c = next();
      if (c != "sim" && c != "real") { usage(); return 2; }
      o.sim_clock = c == "sim";
    }
    else if (a == "--seed") o.seed = std::strtoull(next(), nullptr, 0);
    else { usage(); return 2; }
  }
  const int preset = preset_code(o.preset);
  if (preset < 0 || o.budget_units < 0 || o.budget_units > PKS_MAX_BUDGET_UNITS || !(o.seconds > 0) || !(o.rate_hz > 0) || o.budget_ms < 0 || !(o.feedback_timeout_ms > 0) ||
      (o.profile != "mcu" && o.profile != "desktop") || o.first_node < 1 || o.first_node + kDof - 1 > 127) {
    usage();
    return 2;
  }
  SimOperator sim;
  Recording rec;
  const bool use_rec = o.op != "sim";
  if (use_rec && !rec.load(o.op)) return 1;
  if (o.print_q0) {  // the start pose the drives must have: the recording's first, or the study's
    const double study[kDof] = {0, -1.0, 0, 0.95, 0, 1.06, 0};
    for (int j = 0; j < kDof; ++j) std::printf("%s%.6f", j ? "," : "", use_rec ? rec.q0[j] : study[j]);
    std::printf("\n");
    return 0;
  }
  if (o.operator_seconds < 0) o.operator_seconds = use_rec ? rec.span() : std::fmax(0.0, o.seconds - 2.0);

  // ---- the controller -------------------------------------------------------------------------
  const double period_s = 1.0 / o.rate_hz;
  pks_config_t cfg;
  pks_status_t st = pks_config_default(&cfg, preset, o.robot.c_str());
  if (st != PKS_OK) { std::fprintf(stderr, "pks_config_default: %s\n", pks_status_str(st)); return 1; }
  cfg.profile = o.profile == "mcu" ? PKS_PROFILE_MCU : PKS_PROFILE_DESKTOP;
  cfg.period_s = period_s;
  cfg.limit_output_accel = 1;
  cfg.seed = o.seed;
  cfg.port.now_ns = pks_socketcan_now_ns;  // the same clock as the CAN port's
  cfg.port.ctx = nullptr;
  pks_controller_t* ctl = nullptr;
  st = pks_init(g_mem, sizeof g_mem, &cfg, &ctl);
  if (st != PKS_OK) { std::fprintf(stderr, "pks_init: %s\n", pks_status_str(st)); return 1; }
  {
    pks_pose_t goal;
    goal.pos_m[0] = sim.wp[1].p[0];
    goal.pos_m[1] = sim.wp[1].p[1];
    goal.pos_m[2] = sim.wp[1].p[2];
    goal.quat_wxyz[0] = std::sqrt(0.5);  // gripper pointing down: 90 degrees about y
    goal.quat_wxyz[1] = 0;
    goal.quat_wxyz[2] = std::sqrt(0.5);
    goal.quat_wxyz[3] = 0;
    if (!use_rec && (st = pks_set_goals(ctl, &goal, 1)) != PKS_OK) {
      std::fprintf(stderr, "pks_set_goals: %s\n", pks_status_str(st));
      return 1;
    }
  }

  // ---- CAN ------------------------------------------------------------------------------------
  // Kernel filters: STATE and HEARTBEAT of every node (strangers are counted by the link).
  const pks_socketcan_filter_t filters[] = {{PKS_CAN_ID_STATE_BASE, PKS_CAN_FUNCTION_MASK, 0},
                                            {PKS_CAN_ID_HEARTBEAT_BASE, PKS_CAN_FUNCTION_MASK, 0}};
  int rc = pks_socketcan_open(&g_can, o.iface.c_str(), filters, 2, 0);
  if (rc < 0) {
    std::fprintf(stderr, "pks-can-teleop: cannot open %s: %s\n", o.iface.c_str(), std::strerror(-rc));
    return 1;
  }
  pks_can_port_t port;
  pks_socketcan_port(&g_can, &port);
  pks_can_link_config_t lc;
  pks_can_link_config_default(&lc, kDof);
  for (int j = 0; j < kDof; ++j) lc.node[j] = static_cast<std::uint8_t>(o.first_node + j);
  lc.feedback_timeout_ns = static_cast<std::int64_t>(o.feedback_timeout_ms * 1e6);
  // In simulated time, freshness is "answered our last command" (waited for below), not age.
  if (o.sim_clock) lc.feedback_timeout_ns = 1000000000;
  const std::int64_t t0 = pks_socketcan_now_ns(nullptr);
  // A new session starts its counters elsewhere, so that drives never take its frames for
  // replays of an earlier session's.
  const auto first_seq = static_cast<std::uint16_t>((t0 / 1000000) & 0xFFFF);
  if (pks_can_link_init(&g_link, &lc, &port, first_seq) != PKS_CAN_LINK_OK) {
    std::fprintf(stderr, "pks-can-teleop: bad link configuration\n");
    return 1;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  std::printf("teleop: %s on %s, drives 0x%02X..0x%02X, %.0f Hz, preset %s (%s profile), budget %.1f ms / %ld units, "
              "operator %s for %.1f s, run %.1f s, %s time, first seq %u\n",
              o.robot.c_str(), o.iface.c_str(), o.first_node, o.first_node + kDof - 1, o.rate_hz,
              o.preset.c_str(), o.profile.c_str(), o.budget_ms, o.budget_units, use_rec ? "recording" : "simulated",
              o.operator_seconds, o.seconds, o.sim_clock ? "simulated" : "real", static_cast<unsigned>(first_seq));
  std::fflush(stdout);

  // ---- start: enable the drives, wait until every one reports ENABLED ------------------------
  const std::int64_t period_ns = static_cast<std::int64_t>(1e9 / o.rate_hz);
  double q[kDof], v[kDof];
  std::int64_t age = 0;
  bool ready = false;
  for (int k = 0; k < 500 && !g_signal; ++k) {  // bound: 5 s
    pks_can_link_poll(&g_link);
    if (pks_can_link_feedback(&g_link, pks_socketcan_now_ns(nullptr), q, v, &age) == kDof) {
      ready = true;
      break;
    }
    if (k % 10 == 0) pks_can_link_send_control(&g_link, PKS_CAN_CMD_ENABLE, PKS_CAN_NODE_ALL);
    pks_socketcan_sleep_until(pks_socketcan_now_ns(nullptr) + period_ns);
  }
  if (!ready) {
    std::fprintf(stderr, "pks-can-teleop: the drives did not report ENABLED within 5 s\n");
    pks_socketcan_close(&g_can);
    return 1;
  }
  const std::int64_t start_ns = pks_socketcan_now_ns(nullptr);
  std::printf("teleop: drives enabled after %.3f s, q = [", (start_ns - t0) * 1e-9);
  for (int j = 0; j < kDof; ++j) std::printf("%s%.4f", j ? " " : "", q[j]);
  std::printf("]\n");
  std::fflush(stdout);

  // ---- the loop -------------------------------------------------------------------------------
  const long cycles = std::lround(o.seconds * o.rate_hz);
  const pks_budget_t budget = {o.budget_units, static_cast<std::int64_t>(o.budget_ms * 1e6)};
  std::uint64_t misses = 0, late_wakeups = 0, step_errors = 0, stale_feedback = 0, drive_left = 0;
  std::int64_t worst_cycle_ns = 0, sum_cycle_ns = 0, worst_wake_ns = 0;
  double twist_stamp = -1.0, lin[3] = {0, 0, 0}, ang[3] = {0, 0, 0};
  double track_sq = 0, track_worst = 0;
  long track_n = 0, stale_flags = 0;
  double rest_at = -1.0, operator_stopped_at = -1.0;
  Pose prev_ee{};
  double prev_lin[3] = {0, 0, 0}, prev_ang[3] = {0, 0, 0};
  bool have_prev = false, fault_reported = false;
  double last_qdot[kDof] = {0, 0, 0, 0, 0, 0, 0};
  long i = 0;
  std::int64_t deadline = start_ns;
  for (; i < cycles && !g_signal; ++i) {
    const std::int64_t wake = pks_socketcan_now_ns(nullptr);
    const std::int64_t lateness = wake - deadline;
    if (lateness > worst_wake_ns) worst_wake_ns = lateness;
    if (lateness > period_ns / 2) ++late_wakeups;
    const double now_s = o.sim_clock ? i * period_s : (wake - start_ns) * 1e-9;

    pks_can_link_poll(&g_link);
    const int fresh = pks_can_link_feedback(&g_link, wake, q, v, &age);
    if (fresh < kDof && !g_link.fault) {
      // Stale feedback or a drive that stopped following: the loop cannot control the arm.
      if (age > lc.feedback_timeout_ns) ++stale_feedback;
      else ++drive_left;
      pks_can_link_raise(&g_link);
    }

    pks_pose_t ee_pose;
    double rot[9];
    Pose ee;
    const bool have_pose = pks_fk(ctl, q, &ee_pose, rot) == PKS_OK;
    if (have_pose) {
      std::memcpy(ee.p, ee_pose.pos_m, sizeof ee.p);
      std::memcpy(ee.R, rot, sizeof ee.R);
      // Tracking: the pose reached against the pose last cycle's twist asked for.
      if (have_prev && operator_stopped_at < 0) {
        const Pose want = apply_twist(prev_ee, prev_lin, prev_ang, period_s);
        const double e = pose_distance(ee, want);
        track_sq += e * e;
        track_worst = std::fmax(track_worst, e);
        ++track_n;
      }
    }
    // The operator: new twists until --operator-seconds, then silence.
    if (now_s < o.operator_seconds) {
      if (use_rec) {
        double stamp;
        if (rec.at(now_s, lin, ang, &stamp)) twist_stamp = stamp;
      } else if (have_pose) {
        sim.command(ee, lin, ang);
        twist_stamp = now_s;
      }
    } else if (operator_stopped_at < 0) {
      operator_stopped_at = now_s;
      std::printf("teleop: t=%.3f operator stream stopped\n", now_s);
      std::fflush(stdout);
    }

    pks_input_t in;
    std::memset(&in, 0, sizeof in);
    in.dof = kDof;
    in.has_qdot = 1;
    std::memcpy(in.q_rad, q, sizeof q);
    std::memcpy(in.qdot_rad_s, v, sizeof v);
    std::memcpy(in.twist_lin_m_s, lin, sizeof lin);
    std::memcpy(in.twist_ang_rad_s, ang, sizeof ang);
    in.twist_time_s = twist_stamp < 0 ? now_s - 1e3 : twist_stamp;  // no twist yet: stale
    in.now_s = now_s;
    pks_output_t out;
    st = pks_step(ctl, &in, &budget, &out);
    if (st != PKS_OK) ++step_errors;  // out.qdot_rad_s is zero: rest
    if (st == PKS_OK && (out.flags & PKS_FLAG_STALE)) ++stale_flags;
    const std::int64_t sent_ns = pks_socketcan_now_ns(nullptr);
    pks_can_link_send_velocity(&g_link, out.qdot_rad_s);
    if (i % 10 == 0) pks_can_link_send_heartbeat(&g_link, PKS_CAN_NMT_OPERATIONAL);
    std::memcpy(last_qdot, out.qdot_rad_s, sizeof last_qdot);

    if (g_link.fault && !fault_reported) {
      char buf[64];
      std::printf("teleop: t=%.3f FAULT %s (bus %s): the arm is commanded to rest\n", now_s,
                  fault_names(g_link.fault, buf, sizeof buf), pks_can_bus_state_str(g_link.bus_state));
      std::fflush(stdout);
      fault_reported = true;
    }
    // At rest: nothing commanded (or a fault commands zero) and every drive still.
    bool still = true;
    for (int j = 0; j < kDof; ++j)
      if ((!g_link.fault && out.qdot_rad_s[j] != 0.0) || std::fabs(v[j]) > 1e-3) still = false;
    if (still && rest_at < 0 && (operator_stopped_at >= 0 || g_link.fault)) {
      rest_at = now_s;
      std::printf("teleop: t=%.3f arm at rest (%s)\n", now_s, g_link.fault ? "fault" : "operator stopped");
      std::fflush(stdout);
    }
    if (!still) rest_at = -1.0;
    if (have_pose) {
      prev_ee = ee;
      std::memcpy(prev_lin, lin, sizeof lin);
      std::memcpy(prev_ang, ang, sizeof ang);
      have_prev = true;
    }

    const std::int64_t done = pks_socketcan_now_ns(nullptr);
    const std::int64_t cyc = done - wake;
    sum_cycle_ns += cyc;
    if (cyc > worst_cycle_ns) worst_cycle_ns = cyc;
    if (o.sim_clock) {
      if (cyc > period_ns) ++misses;
    } else {
      deadline += period_ns;
      if (done > deadline) {
        ++misses;
        deadline = done;  // start the next period now: never a burst of catch-up cycles
      }
    }
    if (o.print_every > 0 && (i + 1) % o.print_every == 0) {
      std::printf("teleop: t=%6.2f ee=(%.3f %.3f %.3f) wp %d/%d flags 0x%03x worst cycle %.2f ms misses %" PRIu64
                  " fb age %.1f ms\n",
                  now_s, ee.p[0], ee.p[1], ee.p[2], sim.next, SimOperator::kWaypoints, out.flags,
                  worst_cycle_ns * 1e-6, misses, age * 1e-6);
      std::fflush(stdout);
    }
    if (o.sim_clock) {
      // Lockstep: every drive answers this cycle's command with a STATE; wait (1 s at most).
      const std::int64_t give_up = done + 1000000000;
      for (;;) {  // bound: frames until give_up
        pks_can_link_poll(&g_link);
        int answered = 0;
        for (int j = 0; j < kDof; ++j) answered += g_link.joint[j].stamp_ns >= sent_ns;
        if (answered == kDof || g_link.fault) break;
        if (pks_socketcan_wait(&g_can, give_up) <= 0) {
          ++stale_feedback;
          pks_can_link_raise(&g_link);
          break;
        }
      }
      deadline = pks_socketcan_now_ns(nullptr);
    } else {
      if (o.idle_search && !g_link.fault) {
        pks_budget_t idle = {PKS_MAX_BUDGET_UNITS, deadline - pks_socketcan_now_ns(nullptr) - 1000000};
        if (idle.budget_ns > 0) pks_search(ctl, &idle, nullptr);
      }
      pks_socketcan_sleep_until(deadline);
    }
  }
  // Leave the drives stopped whatever happens next.
  pks_can_link_send_control(&g_link, PKS_CAN_CMD_QUICK_STOP, PKS_CAN_NODE_ALL);

  pks_diagnostics_t diag;
  pks_get_diagnostics(ctl, &diag);
  const pks_can_link_counters_t& k = g_link.count;
  char fbuf[64];
  std::printf("teleop: cycles=%ld first_seq=%u sim_time_s=%.2f deadline_misses=%" PRIu64 " late_wakeups=%" PRIu64
              " worst_cycle_ms=%.3f mean_cycle_ms=%.3f worst_wake_ms=%.3f step_errors=%" PRIu64
              " stale_twist_cycles=%ld stale_feedback=%" PRIu64 " drive_left=%" PRIu64 "\n",
              i, static_cast<unsigned>(first_seq), i * period_s, misses, late_wakeups, worst_cycle_ns * 1e-6,
              i ? sum_cycle_ns * 1e-6 / i : 0.0, worst_wake_ns * 1e-6, step_errors, stale_flags, stale_feedback,
              drive_left);
  char wps[16];
  if (use_rec) std::snprintf(wps, sizeof wps, "-");
  else std::snprintf(wps, sizeof wps, "%d/%d", sim.next, SimOperator::kWaypoints);
  std::printf("teleop: waypoints=%s track_rms=%.5f track_worst=%.5f operator_stopped_at=%.3f rest_at=%.3f "
              "fault=%s bus=%s search_units=%" PRIu64 " deadline_overruns=%" PRIu64 " guard_faults=%" PRIu64 "\n",
              wps, track_n ? std::sqrt(track_sq / track_n) : 0.0,
              track_worst, operator_stopped_at, rest_at, fault_names(g_link.fault, fbuf, sizeof fbuf),
              pks_can_bus_state_str(g_link.bus_state), diag.search_units, diag.deadline_overruns,
              diag.guard_faults);
  std::printf("teleop: link tx_frames=%" PRIu64 " tx_full=%" PRIu64 " tx_errors=%" PRIu64 " rest_cycles=%" PRIu64
              " rx_frames=%" PRIu64 " rx_state=%" PRIu64 " rx_heartbeat=%" PRIu64 " rx_unknown_id=%" PRIu64
              " rx_bad_length=%" PRIu64 " rx_bad_check=%" PRIu64 " rx_bad_field=%" PRIu64 " rx_bad_format=%" PRIu64
              " rx_repeated=%" PRIu64 " rx_lost=%" PRIu64 " error_events=%" PRIu64 " bus_off=%" PRIu64
              " error_passive=%" PRIu64 " rx_dropped=%" PRIu64 "\n",
              k.tx_frames, k.tx_full, k.tx_errors, k.rest_cycles, k.rx_frames, k.rx_state, k.rx_heartbeat,
              k.rx_unknown_id, k.rx_bad_length, k.rx_bad_check, k.rx_bad_field, k.rx_bad_format, k.rx_repeated,
              k.rx_lost, k.error_events, k.bus_off, k.error_passive, g_can.dropped_rx);
  std::printf("teleop: final q = [");
  for (int j = 0; j < kDof; ++j) std::printf("%s%.4f", j ? " " : "", q[j]);
  std::printf("] last qdot = [");
  for (int j = 0; j < kDof; ++j) std::printf("%s%.4f", j ? " " : "", last_qdot[j]);
  std::printf("]\n");
  std::fflush(stdout);
  pks_socketcan_close(&g_can);
  return g_link.fault ? 3 : 0;
}
