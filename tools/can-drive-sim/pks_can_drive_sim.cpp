// SPDX-License-Identifier: MIT
// pks-can-drive-sim: simulated joint drives on a CAN interface, the other end of predikcs' CAN
// protocol (docs/can-protocol.md). One drive per joint of a robot from the registry:
//   - follows VELOCITY frames while ENABLED, within the joint's velocity and position limits and
//     an acceleration limit, integrating the position every tick;
//   - publishes STATE (position, velocity, drive state) every tick and HEARTBEAT periodically;
//   - stops by itself (state WATCHDOG, ramp at --stop-decel) when no valid VELOCITY frame came
//     within --watchdog-ms, and needs an ENABLE to move again;
//   - stops (state CHECK_STOP) when a frame for it fails its check, until the next valid one;
//   - rejects and counts frames of a wrong length, unknown identifiers, failed checks and
//     repeated or old sequence numbers: none of them changes what the drive does, except that
//     a failed check stops it.
// Prints every state change, and a summary of every counter when it ends (SIGINT, SIGTERM or
// --seconds). Exit status 0, or 2 for a usage error, 1 when the interface cannot be opened.
//
// Time: by default a drive integrates every --tick-ms of real time and publishes STATE then.
// With --lockstep it follows in simulated time instead: each accepted VELOCITY frame advances
// its drive by one tick (--tick-ms) and publishes its STATE at once, so a loop running in
// simulated time (pks-can-teleop --clock sim) gets the same trajectory however slow the machine
// is (an emulated one). What is not following commands (the watchdog, ramps to rest, drives
// that are not ENABLED) still runs on real time, every --tick-ms.
#include <atomic>
#include <cinttypes>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "can_protocol.h"
#include "pks_robots/registry.hpp"
#include "pks_socketcan.h"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

struct Options {
  std::string iface = "vcan0";
  std::string robot = "fetch_gripper";
  int first_node = PKS_CAN_DEFAULT_FIRST_DRIVE_NODE;
  std::vector<double> q0;
  double watchdog_ms = 100.0;
  double tick_ms = 10.0;
  double heartbeat_ms = 100.0;
  double accel = 20.0;       // rad/s^2 toward the commanded velocity
  double stop_decel = 10.0;  // rad/s^2 when stopping by itself or on QUICK_STOP
  double seconds = 0.0;      // 0: until a signal
  bool enabled = false;      // start ENABLED (demo convenience; the protocol starts DISABLED)
  bool lockstep = false;
  bool verbose = false;
  pks_can_scale_t scale;
};

const char* state_name(int s) {
  static const char* const n[] = {"DISABLED", "ENABLED", "QUICK_STOP", "WATCHDOG", "CHECK_STOP", "FAULT"};
  return s >= 0 && s < 6 ? n[s] : "?";
}

struct Drive {
  std::uint8_t node = 0;
  double q = 0, v = 0, target = 0;
  double vmax = 1, lower = -INFINITY, upper = INFINITY;
  int state = PKS_CAN_DRIVE_DISABLED;
  std::int64_t last_cmd_ns = 0;
  std::int64_t trip_ns = 0;    // when the watchdog tripped (0: not tripped since ENABLE)
  std::int64_t stopped_ns = 0; // when it came to rest after the trip
  pks_can_seq_rx_t seq{};
  std::uint8_t counter = 0;
  // counters
  std::uint64_t accepted = 0, lost = 0, repeated = 0, old = 0, bad_check = 0, bad_length = 0,
                not_enabled = 0, watchdog_trips = 0, limit_stops = 0, state_tx = 0;
  double max_abs_v = 0;
  double worst_trip_latency_ms = 0, worst_stop_latency_ms = 0;
};

struct Sim {
  Options opt;
  std::vector<Drive> d;
  pks_socketcan_t can{};
  pks_can_seq_rx_t control_seq{};
  std::int64_t t0 = 0;
  std::uint64_t unknown_id = 0, control_bad_check = 0, control_bad_length = 0, control_bad_field = 0,
                control_repeated = 0, control_accepted = 0, bad_format = 0, error_frames = 0,
                tx_full = 0, tx_errors = 0;

  double t(std::int64_t ns) const { return (ns - t0) * 1e-9; }

  void set_state(Drive& x, int s, std::int64_t now, const char* why) {
    if (x.state == s) return;
    std::printf("drive-sim: t=%.3f node 0x%02X %s -> %s (%s)\n", t(now), x.node, state_name(x.state),
                state_name(s), why);
    std::fflush(stdout);
    x.state = s;
    publish(x);  // the controller hears of it now, not at the next tick or command
  }

  Drive* by_node(std::uint8_t node) {
    for (auto& x : d)
      if (x.node == node) return &x;
    return nullptr;
  }

  void send(const pks_can_frame_t& f) {
    const int rc = pks_socketcan_tx(&can, &f);
    if (rc == PKS_PORT_TX_FULL) tx_full++;
    else if (rc != PKS_PORT_OK) tx_errors++;
  }

  void on_control(const pks_can_frame_t& f, std::int64_t now) {
    pks_can_control_t m;
    const int rc = pks_can_decode_control(&f, &m);
    if (rc == PKS_CAN_E_LENGTH) { control_bad_length++; return; }
    if (rc == PKS_CAN_E_CHECK) {
      control_bad_check++;
      for (auto& x : d) check_stop(x, now, "CONTROL failed its check");
      return;
    }
    if (rc != PKS_CAN_OK) { control_bad_field++; return; }
    if (pks_can_seq_check(&control_seq, m.seq, nullptr) < 0) { control_repeated++; return; }
    control_accepted++;
    for (auto& x : d) {
      if (m.node != PKS_CAN_NODE_ALL && m.node != x.node) continue;
      switch (m.command) {
        case PKS_CAN_CMD_ENABLE:
          if (x.state == PKS_CAN_DRIVE_FAULT) break;
          pks_can_seq_reset(&x.seq);
          x.target = 0;
          x.last_cmd_ns = now;  // the watchdog starts now
          x.trip_ns = x.stopped_ns = 0;
          set_state(x, PKS_CAN_DRIVE_ENABLED, now, "ENABLE");
          break;
        case PKS_CAN_CMD_DISABLE:
          x.v = x.target = 0;
          set_state(x, PKS_CAN_DRIVE_DISABLED, now, "DISABLE");
          break;
        case PKS_CAN_CMD_QUICK_STOP:
          x.target = 0;
          set_state(x, PKS_CAN_DRIVE_QUICK_STOP, now, "QUICK_STOP");
          break;
        case PKS_CAN_CMD_FAULT_RESET:
          if (x.state == PKS_CAN_DRIVE_FAULT) set_state(x, PKS_CAN_DRIVE_DISABLED, now, "FAULT_RESET");
          break;
      }
    }
  }

  void check_stop(Drive& x, std::int64_t now, const char* why) {
    if (x.state == PKS_CAN_DRIVE_ENABLED) {
      x.target = 0;
      set_state(x, PKS_CAN_DRIVE_CHECK_STOP, now, why);
    }
  }

  void on_velocity(const pks_can_frame_t& f, std::uint8_t node, std::int64_t now) {
    Drive* x = by_node(node);
    if (!x) { unknown_id++; return; }
    pks_can_velocity_t m;
    const int rc = pks_can_decode_velocity(&f, &m);
    if (rc == PKS_CAN_E_LENGTH) { x->bad_length++; return; }
    if (rc == PKS_CAN_E_CHECK) {
      x->bad_check++;
      check_stop(*x, now, "VELOCITY failed its check");
      return;
    }
    if (rc != PKS_CAN_OK) { bad_format++; return; }
    if (x->state != PKS_CAN_DRIVE_ENABLED && x->state != PKS_CAN_DRIVE_CHECK_STOP) {
      x->not_enabled++;
      return;
    }
    std::uint32_t lost = 0;
    const int s = pks_can_seq_check(&x->seq, m.seq, &lost);
    if (s == PKS_CAN_SEQ_REPEAT) { x->repeated++; return; }
    if (s == PKS_CAN_SEQ_OLD) { x->old++; return; }
    x->accepted++;
    x->lost += lost;
    const double v = m.velocity * opt.scale.command_velocity_rad_s;
    x->target = std::fmax(-x->vmax, std::fmin(x->vmax, v));
    x->last_cmd_ns = now;
    if (x->state == PKS_CAN_DRIVE_CHECK_STOP) set_state(*x, PKS_CAN_DRIVE_ENABLED, now, "valid VELOCITY");
    if (opt.lockstep) {
      advance(*x, opt.tick_ms * 1e-3, now);
      publish(*x);
    }
  }

  void on_frame(const pks_can_frame_t& f, std::int64_t now) {
    if (f.flags & PKS_CAN_FLAG_ERROR) { error_frames++; return; }
    std::uint8_t node = 0;
    const pks_can_kind_t k = pks_can_classify(f.id, 0, &node);
    if (f.flags & (PKS_CAN_FLAG_EXTENDED | PKS_CAN_FLAG_RTR)) { bad_format++; return; }
    if (k == PKS_CAN_KIND_CONTROL) on_control(f, now);
    else if (k == PKS_CAN_KIND_VELOCITY) on_velocity(f, node, now);
    else unknown_id++;
  }

  // Watchdog, then one step of dt seconds: velocity toward its target within the acceleration
  // limit (or the stop deceleration), position integrated, hard stop at the joint's limits.
  void advance(Drive& x, double dt, std::int64_t now) {
    const bool following = x.state == PKS_CAN_DRIVE_ENABLED;
    if ((following || x.state == PKS_CAN_DRIVE_CHECK_STOP) &&
        now - x.last_cmd_ns > static_cast<std::int64_t>(opt.watchdog_ms * 1e6)) {
      x.watchdog_trips++;
      x.trip_ns = now;
      x.stopped_ns = 0;
      const double lat = (now - x.last_cmd_ns) * 1e-6;
      x.worst_trip_latency_ms = std::fmax(x.worst_trip_latency_ms, lat);
      x.target = 0;
      pks_can_seq_reset(&control_seq);  // the controller is gone: a new one may start anywhere
      char why[64];
      std::snprintf(why, sizeof why, "no valid VELOCITY for %.1f ms", lat);
      set_state(x, PKS_CAN_DRIVE_WATCHDOG, now, why);
    }
    const double want = x.state == PKS_CAN_DRIVE_ENABLED ? x.target : 0.0;
    if (x.state == PKS_CAN_DRIVE_DISABLED || x.state == PKS_CAN_DRIVE_FAULT) {
      x.v = 0;
    } else {
      const double a = x.state == PKS_CAN_DRIVE_ENABLED ? opt.accel : opt.stop_decel;
      x.v += std::fmax(-a * dt, std::fmin(a * dt, want - x.v));
    }
    double q = x.q + x.v * dt;
    if (q > x.upper || q < x.lower) {  // a hard stop at the joint's limit
      q = std::fmax(x.lower, std::fmin(x.upper, q));
      x.v = 0;
      x.limit_stops++;
    }
    x.q = q;
    x.max_abs_v = std::fmax(x.max_abs_v, std::fabs(x.v));
    if (x.trip_ns && !x.stopped_ns && x.v == 0.0) {
      x.stopped_ns = now;
      x.worst_stop_latency_ms = std::fmax(x.worst_stop_latency_ms, (now - x.last_cmd_ns) * 1e-6);
      std::printf("drive-sim: t=%.3f node 0x%02X at rest %.1f ms after its last command\n", t(now),
                  x.node, (now - x.last_cmd_ns) * 1e-6);
      std::fflush(stdout);
    }
  }

  void publish(Drive& x) {
    pks_can_state_t m;
    m.node = x.node;
    pks_can_to_counts32(x.q, opt.scale.position_rad, &m.position);
    pks_can_to_counts16(x.v, opt.scale.state_velocity_rad_s, &m.velocity);
    m.state = static_cast<std::uint8_t>(x.state);
    m.counter = x.counter;
    x.counter = static_cast<std::uint8_t>((x.counter + 1) & 15);
    pks_can_frame_t f;
    pks_can_encode_state(&m, &f);
    send(f);
    x.state_tx++;
  }

  // The real-time tick. In lockstep, a drive that follows commands moves only with them (its
  // watchdog is still checked here); everything else moves on real time.
  void tick(double dt, std::int64_t now) {
    for (auto& x : d) {
      if (opt.lockstep && x.state == PKS_CAN_DRIVE_ENABLED) {
        advance(x, 0.0, now);
        continue;
      }
      advance(x, dt, now);
      publish(x);
    }
  }

  void heartbeat() {
    for (auto& x : d) {
      pks_can_heartbeat_t m{x.node, PKS_CAN_NMT_OPERATIONAL};
      pks_can_frame_t f;
      pks_can_encode_heartbeat(&m, &f);
      send(f);
    }
  }

  void summary(std::int64_t now) {
    std::uint64_t acc = 0, rep = 0, old = 0, chk = 0, len = 0, ne = 0, trips = 0, lost = 0;
    double trip_lat = 0, stop_lat = 0;
    for (auto& x : d) {
      std::printf("drive-sim: node 0x%02X state=%s q=%.6f v=%.6f accepted=%" PRIu64 " lost=%" PRIu64
                  " repeated=%" PRIu64 " old=%" PRIu64 " bad_check=%" PRIu64 " bad_length=%" PRIu64
                  " not_enabled=%" PRIu64 " watchdog_trips=%" PRIu64 " limit_stops=%" PRIu64
                  " max_abs_v=%.6f\n",
                  x.node, state_name(x.state), x.q, x.v, x.accepted, x.lost, x.repeated, x.old,
                  x.bad_check, x.bad_length, x.not_enabled, x.watchdog_trips, x.limit_stops, x.max_abs_v);
      acc += x.accepted; rep += x.repeated; old += x.old; chk += x.bad_check; len += x.bad_length;
      ne += x.not_enabled; trips += x.watchdog_trips; lost += x.lost;
      trip_lat = std::fmax(trip_lat, x.worst_trip_latency_ms);
      stop_lat = std::fmax(stop_lat, x.worst_stop_latency_ms);
    }
    std::printf("drive-sim: totals t=%.3f accepted=%" PRIu64 " lost=%" PRIu64 " repeated=%" PRIu64
                " old=%" PRIu64 " bad_check=%" PRIu64 " bad_length=%" PRIu64 " unknown_id=%" PRIu64
                " bad_format=%" PRIu64 " not_enabled=%" PRIu64 " control_accepted=%" PRIu64
                " control_repeated=%" PRIu64 " control_bad_check=%" PRIu64 " control_bad_length=%" PRIu64
                " control_bad_field=%" PRIu64 " error_frames=%" PRIu64 " watchdog_trips=%" PRIu64
                " trip_latency_ms=%.1f stop_latency_ms=%.1f tx_full=%" PRIu64 " tx_errors=%" PRIu64
                " rx_dropped=%" PRIu64 "\n",
                t(now), acc, lost, rep, old, chk, len, unknown_id, bad_format, ne, control_accepted,
                control_repeated, control_bad_check, control_bad_length, control_bad_field, error_frames,
                trips, trip_lat, stop_lat, tx_full, tx_errors, can.dropped_rx);
    std::fflush(stdout);
  }
};

bool parse_list(const char* s, std::vector<double>* out) {
  out->clear();
  const char* p = s;
  while (*p) {
    char* end;
    const double v = std::strtod(p, &end);
    if (end == p) return false;
    out->push_back(v);
    p = *end == ',' ? end + 1 : end;
    if (*end && *end != ',') return false;
  }
  return true;
}

void usage() {
  std::fprintf(stderr,
               "usage: pks-can-drive-sim [--iface vcan0] [--robot fetch_gripper] [--first-node 0x11]\n"
               "         [--q0 q1,q2,...] [--watchdog-ms 100] [--tick-ms 10] [--heartbeat-ms 100]\n"
               "         [--accel 20] [--stop-decel 10] [--seconds S] [--enabled] [--lockstep] [--verbose]\n"
               "         [--command-velocity-scale 1e-6] [--position-scale 1e-6] [--state-velocity-scale 1e-3]\n");
}

}  // namespace

int main(int argc, char** argv) {
  Sim sim;
  Options& o = sim.opt;
  pks_can_scale_default(&o.scale);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) { usage(); std::exit(2); }
      return argv[++i];
    };
    if (a == "--iface") o.iface = next();
    else if (a == "--robot") o.robot = next();
    else if (a == "--first-node") o.first_node = static_cast<int>(std::strtol(next(), nullptr, 0));
    else if (a == "--q0") { if (!parse_list(next(), &o.q0)) { usage(); return 2; } }
    else if (a == "--watchdog-ms") o.watchdog_ms = std::atof(next());
    else if (a == "--tick-ms") o.tick_ms = std::atof(next());
    else if (a == "--heartbeat-ms") o.heartbeat_ms = std::atof(next());
    else if (a == "--accel") o.accel = std::atof(next());
    else if (a == "--stop-decel") o.stop_decel = std::atof(next());
    else if (a == "--seconds") o.seconds = std::atof(next());
    else if (a == "--enabled") o.enabled = true;
    else if (a == "--lockstep") o.lockstep = true;
    else if (a == "--verbose") o.verbose = true;
    else if (a == "--command-velocity-scale") o.scale.command_velocity_rad_s = std::atof(next());
    else if (a == "--position-scale") o.scale.position_rad = std::atof(next());
    else if (a == "--state-velocity-scale") o.scale.state_velocity_rad_s = std::atof(next());
    else { usage(); return 2; }
  }
  const pks::RobotModel* robot = pks::robots::find(o.robot.c_str());
  if (!robot) { std::fprintf(stderr, "pks-can-drive-sim: unknown robot '%s'\n", o.robot.c_str()); return 2; }
  if (!pks_can_scale_valid(&o.scale) || !(o.tick_ms > 0) || !(o.watchdog_ms > 0) || !(o.heartbeat_ms > 0) ||
      !(o.accel > 0) || !(o.stop_decel > 0) || o.first_node < 1 || o.first_node + robot->dof - 1 > 127 ||
      (!o.q0.empty() && static_cast<int>(o.q0.size()) != robot->dof)) {
    usage();
    return 2;
  }
  for (int j = 0; j < robot->dof; ++j) {
    Drive x;
    x.node = static_cast<std::uint8_t>(o.first_node + j);
    x.vmax = robot->velocity[j];
    x.lower = robot->lower[j];
    x.upper = robot->upper[j];
    x.q = o.q0.empty() ? 0.0 : o.q0[j];
    if (x.q < x.lower || x.q > x.upper) { std::fprintf(stderr, "pks-can-drive-sim: q0[%d] outside its limits\n", j); return 2; }
    pks_can_seq_reset(&x.seq);
    sim.d.push_back(x);
  }
  pks_can_seq_reset(&sim.control_seq);
  // Kernel filters: CONTROL and the VELOCITY function code (every node, so that frames for
  // nodes nobody has are seen and counted), and error frames.
  const pks_socketcan_filter_t filters[] = {{PKS_CAN_ID_CONTROL, 0x7FF, 0},
                                            {PKS_CAN_ID_VELOCITY_BASE, PKS_CAN_FUNCTION_MASK, 0}};
  const int rc = pks_socketcan_open(&sim.can, o.iface.c_str(), filters, 2, 0);
  if (rc < 0) {
    std::fprintf(stderr, "pks-can-drive-sim: cannot open %s: %s\n", o.iface.c_str(), std::strerror(-rc));
    return 1;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const std::int64_t start = pks_socketcan_now_ns(nullptr);
  sim.t0 = start;
  if (o.enabled)
    for (auto& x : sim.d) {
      x.last_cmd_ns = start;
      sim.set_state(x, PKS_CAN_DRIVE_ENABLED, start, "--enabled");
    }
  std::printf("drive-sim: %d drives (%s) on %s, nodes 0x%02X..0x%02X, watchdog %.0f ms, tick %.0f ms%s\n",
              robot->dof, robot->name, o.iface.c_str(), o.first_node, o.first_node + robot->dof - 1,
              o.watchdog_ms, o.tick_ms, o.lockstep ? ", lockstep" : "");
  std::fflush(stdout);
  const std::int64_t tick_ns = static_cast<std::int64_t>(o.tick_ms * 1e6);
  const std::int64_t hb_ns = static_cast<std::int64_t>(o.heartbeat_ms * 1e6);
  const std::int64_t end = o.seconds > 0 ? start + static_cast<std::int64_t>(o.seconds * 1e9) : INT64_MAX;
  std::int64_t next_tick = start + tick_ns, next_hb = start, last_tick = start;
  sim.heartbeat();
  while (!g_stop) {
    const std::int64_t now0 = pks_socketcan_now_ns(nullptr);
    if (now0 >= end) break;
    if (now0 < next_tick) pks_socketcan_wait(&sim.can, next_tick < end ? next_tick : end);
    // Read everything pending (a raw socket drops frames once its buffer fills).
    pks_can_frame_t f;
    for (int n = 0; n < 4096 && pks_socketcan_rx(&sim.can, &f) == PKS_PORT_OK; ++n)
      sim.on_frame(f, f.timestamp_ns ? f.timestamp_ns : pks_socketcan_now_ns(nullptr));
    const std::int64_t now = pks_socketcan_now_ns(nullptr);
    if (now >= next_tick) {
      double dt = (now - last_tick) * 1e-9;
      if (dt > 0.05) dt = 0.05;  // a stalled process does not jump the arm
      sim.tick(dt, now);
      last_tick = now;
      next_tick += tick_ns;
      if (next_tick <= now) next_tick = now + tick_ns;  // skip missed ticks, never burst
    }
    if (now >= next_hb) {
      sim.heartbeat();
      next_hb += hb_ns;
      if (next_hb <= now) next_hb = now + hb_ns;
    }
  }
  sim.summary(pks_socketcan_now_ns(nullptr));
  pks_socketcan_close(&sim.can);
  return 0;
}
