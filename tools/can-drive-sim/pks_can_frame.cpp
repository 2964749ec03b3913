// SPDX-License-Identifier: MIT
// pks-can-frame: prints one frame of predikcs' CAN protocol in cansend's syntax (ID#HEX), for
// tests and for poking at drives by hand (docs/can-protocol.md).
//   pks-can-frame velocity NODE RAD_S SEQ      VELOCITY for drive NODE
//   pks-can-frame control CMD NODE SEQ         CONTROL (CMD: disable enable quick_stop fault_reset;
//                                              NODE 0 = every drive)
//   pks-can-frame state NODE Q_RAD V_RAD_S STATE COUNTER
//   pks-can-frame heartbeat NODE NMT
// Options after the message: --flip-bit N (flip payload bit N: a frame that fails its check),
// --len N (send N bytes: a frame of the wrong length).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "can_protocol.h"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: pks-can-frame velocity NODE RAD_S SEQ | control CMD NODE SEQ |\n"
               "       state NODE Q_RAD V_RAD_S STATE COUNTER | heartbeat NODE NMT\n"
               "       [--flip-bit N] [--len N]\n");
  return 2;
}

long num(const char* s) { return std::strtol(s, nullptr, 0); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string kind = argv[1];
  pks_can_scale_t sc;
  pks_can_scale_default(&sc);
  pks_can_frame_t f;
  int rc = PKS_CAN_E_ARG, used = 0;
  if (kind == "velocity" && argc >= 5) {
    pks_can_velocity_t m;
    m.node = static_cast<std::uint8_t>(num(argv[2]));
    pks_can_to_counts32(std::atof(argv[3]), sc.command_velocity_rad_s, &m.velocity);
    m.seq = static_cast<std::uint16_t>(num(argv[4]));
    rc = pks_can_encode_velocity(&m, &f);
    used = 5;
  } else if (kind == "control" && argc >= 5) {
    static const char* const names[] = {"disable", "enable", "quick_stop", "fault_reset"};
    pks_can_control_t m;
    m.command = 255;
    for (unsigned c = 0; c < 4; ++c)
      if (!std::strcmp(argv[2], names[c])) m.command = static_cast<std::uint8_t>(c);
    m.node = static_cast<std::uint8_t>(num(argv[3]));
    m.seq = static_cast<std::uint16_t>(num(argv[4]));
    rc = pks_can_encode_control(&m, &f);
    used = 5;
  } else if (kind == "state" && argc >= 7) {
    pks_can_state_t m;
    m.node = static_cast<std::uint8_t>(num(argv[2]));
    pks_can_to_counts32(std::atof(argv[3]), sc.position_rad, &m.position);
    pks_can_to_counts16(std::atof(argv[4]), sc.state_velocity_rad_s, &m.velocity);
    m.state = static_cast<std::uint8_t>(num(argv[5]));
    m.counter = static_cast<std::uint8_t>(num(argv[6]));
    rc = pks_can_encode_state(&m, &f);
    used = 7;
  } else if (kind == "heartbeat" && argc >= 4) {
    pks_can_heartbeat_t m{static_cast<std::uint8_t>(num(argv[2])), static_cast<std::uint8_t>(num(argv[3]))};
    rc = pks_can_encode_heartbeat(&m, &f);
    used = 4;
  } else {
    return usage();
  }
  if (rc != PKS_CAN_OK) {
    std::fprintf(stderr, "pks-can-frame: %s\n", pks_can_status_str(rc));
    return 1;
  }
  for (int i = used; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--flip-bit") && i + 1 < argc) {
      const long b = num(argv[++i]);
      if (b < 0 || b >= 8 * f.len) return usage();
      f.data[b / 8] ^= static_cast<std::uint8_t>(1u << (b % 8));
    } else if (!std::strcmp(argv[i], "--len") && i + 1 < argc) {
      const long n = num(argv[++i]);
      if (n < 0 || n > 8) return usage();
      f.len = static_cast<std::uint8_t>(n);
    } else {
      return usage();
    }
  }
  std::printf("%03X#", static_cast<unsigned>(f.id));
  for (int i = 0; i < f.len; ++i) std::printf("%02X", f.data[i]);
  std::printf("\n");
  return 0;
}
