// SPDX-License-Identifier: MIT
// The cyclic path of the CAN link (poll, feedback, send) and every encoder and decoder run
// with allocation trapped (tests/common/alloc_guard): any malloc or free while armed fails.
// The port here is a fixed ring, so that only the code under test could allocate.
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "alloc_guard.h"
#include "can_link.h"

#include "pks_cmocka.h"

namespace {

struct RingPort {
  pks_can_frame_t rx[64];
  int rx_n = 0, rx_pos = 0;
  std::uint64_t tx = 0;
  std::int64_t now = 1;
};

std::int64_t ring_now(void* c) { return static_cast<RingPort*>(c)->now; }
int ring_tx(void* c, const pks_can_frame_t*) {
  static_cast<RingPort*>(c)->tx++;
  return PKS_PORT_OK;
}
int ring_rx(void* c, pks_can_frame_t* f) {
  auto* p = static_cast<RingPort*>(c);
  if (p->rx_pos >= p->rx_n) return PKS_PORT_EMPTY;
  *f = p->rx[p->rx_pos++];
  return PKS_PORT_OK;
}

void test_guard_detects_allocation(void**) {
  pks_alloc_guard_arm();
  void* volatile p = std::malloc(16);
  std::free(p);
  assert_int_equal(pks_alloc_guard_disarm(), 2);
}

void test_cyclic_path_does_not_allocate(void**) {
  static RingPort port;  // static: the test itself must not allocate either
  pks_can_port_t t = {ring_now, &port, ring_tx, ring_rx, nullptr};
  pks_can_link_config_t cfg;
  pks_can_link_config_default(&cfg, 7);
  static pks_can_link_t link;
  assert_int_equal(pks_can_link_init(&link, &cfg, &t, 0), PKS_CAN_LINK_OK);
  double qd[7] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7}, q[7], v[7];
  pks_alloc_guard_arm();
  for (int cycle = 0; cycle < 10000; ++cycle) {
    port.rx_n = port.rx_pos = 0;
    for (int j = 0; j < 7; ++j) {
      pks_can_state_t m{cfg.node[j], cycle, static_cast<std::int16_t>(j), PKS_CAN_DRIVE_ENABLED,
                        static_cast<std::uint8_t>(cycle & 15)};
      pks_can_encode_state(&m, &port.rx[port.rx_n]);
      port.rx[port.rx_n++].timestamp_ns = port.now;
    }
    if (cycle % 1000 == 999) {  // an error event now and then: the fault path too
      pks_can_frame_t& e = port.rx[port.rx_n++];
      std::memset(&e, 0, sizeof e);
      e.flags = PKS_CAN_FLAG_ERROR;
      e.id = PKS_CAN_ERR_PASSIVE;
    }
    pks_can_link_poll(&link);
    pks_can_link_feedback(&link, port.now, q, v, nullptr);
    pks_can_link_send_velocity(&link, qd);
    if (cycle % 10 == 0) pks_can_link_send_heartbeat(&link, PKS_CAN_NMT_OPERATIONAL);
    if (link.fault) {
      pks_can_frame_t& a = port.rx[port.rx_n];
      std::memset(&a, 0, sizeof a);
      a.flags = PKS_CAN_FLAG_ERROR;
      a.id = PKS_CAN_ERR_ACTIVE;
      port.rx_n++;
      pks_can_link_poll(&link);
      pks_can_link_clear_fault(&link);
    }
    port.now += 10000000;
  }
  assert_int_equal(pks_alloc_guard_disarm(), 0);
  assert_int_equal(link.count.cycles, 10000);
  assert_int_equal(link.count.error_passive, 10);
  assert_true(port.tx >= 70000);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_guard_detects_allocation),
      cmocka_unit_test(test_cyclic_path_does_not_allocate),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
