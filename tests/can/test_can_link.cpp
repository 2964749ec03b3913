// SPDX-License-Identifier: MIT
// The controller's CAN link (port/can_link.h) through a scripted port table: commands and
// their sequence numbers, feedback and its age, every kind of rejected frame, and faults
// injected through the table (error-passive, bus-off, a full transmit queue, a failing
// transmitter and receiver, a clock that jumps).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "can_link.h"
#include "fake_port.hpp"

#include "pks_cmocka.h"

using pks_test::FakePort;

namespace {

constexpr int kJoints = 7;

struct Rig {
  FakePort port;
  pks_can_port_t table;
  pks_can_link_config_t cfg;
  pks_can_link_t link;
  explicit Rig(std::uint16_t first_seq = 100) {
    table = port.table();
    pks_can_link_config_default(&cfg, kJoints);
    assert_int_equal(pks_can_link_init(&link, &cfg, &table, first_seq), PKS_CAN_LINK_OK);
  }
  // Every drive reports ENABLED at position j rad, counter ctr, stamped now.
  void all_states(std::uint8_t ctr, std::uint8_t st = PKS_CAN_DRIVE_ENABLED) {
    for (int j = 0; j < kJoints; ++j)
      port.push_state(cfg.node[j], (j + 1) * 1000000, static_cast<std::int16_t>(-j * 100), st, ctr, port.now);
  }
  int velocity_frames_with_value(std::int32_t v) const {
    int n = 0;
    for (const auto& f : port.tx) {
      pks_can_velocity_t m;
      if (pks_can_decode_velocity(&f, &m) == PKS_CAN_OK && m.velocity == v) ++n;
    }
    return n;
  }
  int controls(std::uint8_t cmd) const {
    int n = 0;
    for (const auto& f : port.tx) {
      pks_can_control_t m;
      if (pks_can_decode_control(&f, &m) == PKS_CAN_OK && m.command == cmd) ++n;
    }
    return n;
  }
};

void test_init_refuses_bad_config(void**) {
  FakePort p;
  pks_can_port_t t = p.table();
  pks_can_link_t link;
  pks_can_link_config_t c;
  pks_can_link_config_default(&c, kJoints);
  assert_int_equal(pks_can_link_init(&link, &c, &t, 0), PKS_CAN_LINK_OK);
  pks_can_link_config_t bad = c;
  bad.n_joints = 0;
  assert_int_equal(pks_can_link_init(&link, &bad, &t, 0), PKS_CAN_LINK_E_CONFIG);
  bad = c;
  bad.n_joints = PKS_CAN_LINK_MAX_JOINTS + 1;
  assert_int_equal(pks_can_link_init(&link, &bad, &t, 0), PKS_CAN_LINK_E_CONFIG);
  bad = c;
  bad.node[3] = bad.node[2];  // two joints on one node
  assert_int_equal(pks_can_link_init(&link, &bad, &t, 0), PKS_CAN_LINK_E_CONFIG);
  bad = c;
  bad.node[0] = 0;
  assert_int_equal(pks_can_link_init(&link, &bad, &t, 0), PKS_CAN_LINK_E_CONFIG);
  bad = c;
  bad.node[0] = bad.controller_node;
  assert_int_equal(pks_can_link_init(&link, &bad, &t, 0), PKS_CAN_LINK_E_CONFIG);
  bad = c;
  bad.scale.command_velocity_rad_s = std::nan("");
  assert_int_equal(pks_can_link_init(&link, &bad, &t, 0), PKS_CAN_LINK_E_CONFIG);
  bad = c;
  bad.feedback_timeout_ns = 0;
  assert_int_equal(pks_can_link_init(&link, &bad, &t, 0), PKS_CAN_LINK_E_CONFIG);
  pks_can_port_t no_rx = t;
  no_rx.can_rx = nullptr;
  assert_int_equal(pks_can_link_init(&link, &c, &no_rx, 0), PKS_CAN_LINK_E_CONFIG);
  assert_int_equal(pks_can_link_init(nullptr, &c, &t, 0), PKS_CAN_LINK_E_ARG);
}

void test_velocity_frames_per_cycle(void**) {
  Rig r(65534);  // wraps during the test
  double qd[kJoints];
  for (int j = 0; j < kJoints; ++j) qd[j] = 0.1 * (j - 3);
  for (int cycle = 0; cycle < 4; ++cycle) {
    assert_int_equal(pks_can_link_send_velocity(&r.link, qd), PKS_CAN_LINK_OK);
  }
  assert_int_equal(r.port.tx.size(), 4 * kJoints);
  for (int cycle = 0; cycle < 4; ++cycle)
    for (int j = 0; j < kJoints; ++j) {
      pks_can_velocity_t m;
      assert_int_equal(pks_can_decode_velocity(&r.port.tx[cycle * kJoints + j], &m), PKS_CAN_OK);
      assert_int_equal(m.node, r.cfg.node[j]);
      assert_int_equal(m.seq, static_cast<std::uint16_t>(65534 + cycle));  // one per cycle
      assert_int_equal(m.velocity, static_cast<std::int32_t>(std::lround(qd[j] * 1e6)));
    }
  assert_int_equal(r.link.count.cycles, 4);
  assert_int_equal(r.link.count.tx_frames, 4 * kJoints);
  // A non-finite command is refused whole: nothing goes out.
  qd[5] = std::numeric_limits<double>::infinity();
  assert_int_equal(pks_can_link_send_velocity(&r.link, qd), PKS_CAN_LINK_E_ARG);
  qd[5] = std::nan("");
  assert_int_equal(pks_can_link_send_velocity(&r.link, qd), PKS_CAN_LINK_E_ARG);
  assert_int_equal(r.port.tx.size(), 4 * kJoints);
  assert_int_equal(r.link.count.cycles, 4);
}

void test_feedback_and_age(void**) {
  Rig r;
  double q[kJoints], v[kJoints];
  std::int64_t age = 0;
  assert_int_equal(pks_can_link_feedback(&r.link, r.port.now, q, v, &age), 0);
  assert_true(age == std::numeric_limits<std::int64_t>::max());  // nothing yet
  r.all_states(0);
  assert_int_equal(pks_can_link_poll(&r.link), kJoints);
  r.port.now += 3000000;  // 3 ms later
  assert_int_equal(pks_can_link_feedback(&r.link, r.port.now, q, v, &age), kJoints);
  assert_int_equal(age, 3000000);
  for (int j = 0; j < kJoints; ++j) {
    assert_true(std::fabs(q[j] - (j + 1)) < 1e-12);
    assert_true(std::fabs(v[j] - (-j * 0.1)) < 1e-12);
  }
  // The clock jumps by a second: every state is stale, none counts as fresh.
  r.port.now += 1000000000;
  assert_int_equal(pks_can_link_feedback(&r.link, r.port.now, q, v, &age), 0);
  assert_true(age > r.cfg.feedback_timeout_ns);
  // Fresh again, but a drive that is not ENABLED does not count.
  r.all_states(1);
  r.port.push_state(r.cfg.node[2], 0, 0, PKS_CAN_DRIVE_WATCHDOG, 2, r.port.now);
  pks_can_link_poll(&r.link);
  assert_int_equal(pks_can_link_feedback(&r.link, r.port.now, nullptr, nullptr, nullptr), kJoints - 1);
  assert_int_equal(r.link.joint[2].drive_state, PKS_CAN_DRIVE_WATCHDOG);
  // A frame without a kernel stamp is stamped at poll time.
  r.port.push_state(r.cfg.node[0], 0, 0, PKS_CAN_DRIVE_ENABLED, 3, 0);
  r.port.now += 5;
  pks_can_link_poll(&r.link);
  assert_int_equal(r.link.joint[0].stamp_ns, r.port.now);
}

void test_rejected_frames_counted_never_applied(void**) {
  Rig r;
  r.all_states(0);
  pks_can_link_poll(&r.link);
  const double q2 = r.link.joint[2].position_rad;
  pks_can_frame_t good;
  pks_can_state_t m{r.cfg.node[2], 999999999, 0, PKS_CAN_DRIVE_ENABLED, 1};
  pks_can_encode_state(&m, &good);
  pks_can_frame_t f = good;
  f.data[7] ^= 0x01;  // bad check
  r.port.rx.push_back(f);
  f = good;
  f.len = 7;  // wrong length
  r.port.rx.push_back(f);
  f = good;
  f.id = 0x180 + 0x55;  // a node that is not ours
  r.port.rx.push_back(f);
  f = good;
  f.id = 0x123;  // outside the protocol
  r.port.rx.push_back(f);
  f = good;
  f.flags = PKS_CAN_FLAG_EXTENDED;
  r.port.rx.push_back(f);
  r.port.push_state(r.cfg.node[2], 999999999, 0, PKS_CAN_DRIVE_ENABLED, 0, r.port.now);  // repeated counter
  r.port.push_state(r.cfg.node[2], 999999999, 0, PKS_CAN_DRIVE_ENABLED, 12, r.port.now);  // old counter
  pks_can_velocity_t vm{r.cfg.node[2], 5, 5};  // a command frame from someone else
  pks_can_encode_velocity(&vm, &f);
  r.port.rx.push_back(f);
  assert_int_equal(pks_can_link_poll(&r.link), 8);
  const pks_can_link_counters_t& k = r.link.count;
  assert_int_equal(k.rx_bad_check, 1);
  assert_int_equal(k.rx_bad_length, 1);
  assert_int_equal(k.rx_unknown_id, 2);
  assert_int_equal(k.rx_bad_format, 1);
  assert_int_equal(k.rx_repeated, 2);
  assert_int_equal(k.rx_own_commands, 1);
  assert_int_equal(k.rx_state, kJoints);
  assert_true(r.link.joint[2].position_rad == q2);  // none of them was applied
  assert_int_equal(r.link.fault, 0u);
  // A gap in the counter is accepted and counted as lost frames.
  r.port.push_state(r.cfg.node[2], 0, 0, PKS_CAN_DRIVE_ENABLED, 4, r.port.now);
  pks_can_link_poll(&r.link);
  assert_int_equal(k.rx_lost, 3);
  // Heartbeats.
  pks_can_heartbeat_t hb{r.cfg.node[4], PKS_CAN_NMT_OPERATIONAL};
  pks_can_encode_heartbeat(&hb, &f);
  f.timestamp_ns = 77;
  r.port.rx.push_back(f);
  pks_can_link_poll(&r.link);
  assert_int_equal(r.link.joint[4].nmt, PKS_CAN_NMT_OPERATIONAL);
  assert_int_equal(r.link.joint[4].heartbeat_ns, 77);
}

void test_poll_is_bounded(void**) {
  Rig r;
  for (int i = 0; i < 1000; ++i) r.all_states(static_cast<std::uint8_t>(i & 15));
  int total = 0, polls = 0;
  for (;;) {
    const int n = pks_can_link_poll(&r.link);
    assert_true(n <= r.cfg.max_rx_per_poll);
    if (n == 0) break;
    total += n;
    ++polls;
  }
  assert_int_equal(total, 1000 * kJoints);
  assert_true(polls >= 1000 * kJoints / r.cfg.max_rx_per_poll);
}

void test_tx_full_never_blocks_nor_faults(void**) {
  Rig r;
  double qd[kJoints] = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  r.port.tx_answer = PKS_PORT_TX_FULL;
  assert_int_equal(pks_can_link_send_velocity(&r.link, qd), PKS_CAN_LINK_OK);
  assert_int_equal(r.port.tx_calls, kJoints);  // one try per frame, no retry loop
  assert_int_equal(r.link.count.tx_full, kJoints);
  assert_int_equal(r.link.fault, 0u);
  r.port.tx_answer = PKS_PORT_OK;
  assert_int_equal(pks_can_link_send_velocity(&r.link, qd), PKS_CAN_LINK_OK);
  // The dropped cycle's number is skipped (the drives see a loss), never reused.
  pks_can_velocity_t m;
  assert_int_equal(pks_can_decode_velocity(&r.port.tx[0], &m), PKS_CAN_OK);
  assert_int_equal(m.seq, 101);
  // Sent + not sent accounts for every frame of every cycle.
  assert_int_equal(r.link.count.tx_frames + r.link.count.tx_full, 2 * kJoints);
}

void test_error_passive_is_a_fault_and_rests_the_arm(void**) {
  Rig r;
  double qd[kJoints] = {0.5, -0.5, 0.5, -0.5, 0.5, -0.5, 0.5};
  assert_int_equal(pks_can_link_send_velocity(&r.link, qd), PKS_CAN_LINK_OK);
  r.port.push_error(PKS_CAN_ERR_WARNING);
  pks_can_link_poll(&r.link);
  assert_int_equal(r.link.fault, 0u);  // warning: counted only
  assert_int_equal(r.link.bus_state, PKS_CAN_BUS_WARNING);
  r.port.push_error(PKS_CAN_ERR_PASSIVE);
  pks_can_link_poll(&r.link);
  assert_true(r.link.fault & PKS_CAN_FAULT_ERROR_PASSIVE);
  assert_int_equal(r.link.bus_state, PKS_CAN_BUS_PASSIVE);
  r.port.tx.clear();
  for (int i = 0; i < 3; ++i) assert_int_equal(pks_can_link_send_velocity(&r.link, qd), PKS_CAN_LINK_FAULTED);
  assert_int_equal(r.controls(PKS_CAN_CMD_QUICK_STOP), 1);  // once per fault
  assert_int_equal(r.velocity_frames_with_value(0), 3 * kJoints);  // rest, whatever was asked
  assert_int_equal(r.link.count.rest_cycles, 3);
  assert_int_equal(pks_can_link_send_control(&r.link, PKS_CAN_CMD_ENABLE, 0), PKS_CAN_LINK_FAULTED);
  assert_int_equal(pks_can_link_clear_fault(&r.link), PKS_CAN_LINK_FAULTED);  // still passive
  r.port.push_error(PKS_CAN_ERR_ACTIVE);
  pks_can_link_poll(&r.link);
  assert_int_equal(r.link.bus_state, PKS_CAN_BUS_ACTIVE);
  assert_true(r.link.fault != 0u);  // latched until cleared
  assert_int_equal(pks_can_link_clear_fault(&r.link), PKS_CAN_LINK_OK);
  assert_int_equal(pks_can_link_send_control(&r.link, PKS_CAN_CMD_ENABLE, 0), PKS_PORT_OK);
  r.port.tx.clear();
  assert_int_equal(pks_can_link_send_velocity(&r.link, qd), PKS_CAN_LINK_OK);
  assert_int_equal(r.velocity_frames_with_value(500000), 4);
}

void test_bus_off_is_a_fault(void**) {
  Rig r;
  double qd[kJoints] = {0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2};
  r.all_states(0);
  r.port.push_error(PKS_CAN_ERR_BUS_OFF | PKS_CAN_ERR_PROTOCOL);
  pks_can_link_poll(&r.link);
  assert_true(r.link.fault & PKS_CAN_FAULT_BUS_OFF);
  assert_int_equal(r.link.bus_state, PKS_CAN_BUS_OFF);
  assert_int_equal(r.link.count.bus_off, 1);
  assert_int_equal(r.link.count.protocol_errors, 1);
  // Off the bus the port refuses to send: counted, the cycle does not block, rest is latched.
  r.port.tx_answer = PKS_PORT_E_DOWN;
  assert_int_equal(pks_can_link_send_velocity(&r.link, qd), PKS_CAN_LINK_FAULTED);
  assert_true(r.link.fault & PKS_CAN_FAULT_TX);
  assert_true(r.link.count.tx_errors >= kJoints);
  assert_int_equal(r.link.quick_stop_sent, 0);  // not out yet: retried next cycle
  r.port.push_error(PKS_CAN_ERR_RESTARTED);
  pks_can_link_poll(&r.link);
  assert_int_equal(r.link.bus_state, PKS_CAN_BUS_ACTIVE);
  assert_int_equal(r.link.count.restarted, 1);
  r.port.tx_answer = PKS_PORT_OK;
  assert_int_equal(pks_can_link_send_velocity(&r.link, qd), PKS_CAN_LINK_FAULTED);
  assert_int_equal(r.controls(PKS_CAN_CMD_QUICK_STOP), 1);
  assert_int_equal(r.velocity_frames_with_value(0), kJoints);
  assert_int_equal(pks_can_link_clear_fault(&r.link), PKS_CAN_LINK_OK);
}

void test_port_failures_are_faults(void**) {
  Rig r;
  double qd[kJoints] = {0, 0, 0, 0, 0, 0, 0};
  r.port.tx_answer = PKS_PORT_E_IO;
  pks_can_link_send_velocity(&r.link, qd);
  assert_true(r.link.fault & PKS_CAN_FAULT_TX);
  Rig r2;
  r2.all_states(0);
  r2.port.rx_answer = PKS_PORT_E_IO;
  assert_int_equal(pks_can_link_poll(&r2.link), 0);  // stops at the first error
  assert_true(r2.link.fault & PKS_CAN_FAULT_RX);
  assert_int_equal(r2.link.count.rx_port_errors, 1);
  Rig r3;
  pks_can_link_raise(&r3.link);
  assert_int_equal(pks_can_link_send_velocity(&r3.link, qd), PKS_CAN_LINK_FAULTED);
  assert_int_equal(pks_can_link_clear_fault(&r3.link), PKS_CAN_LINK_OK);
  assert_int_equal(pks_can_link_send_heartbeat(&r3.link, PKS_CAN_NMT_OPERATIONAL), PKS_PORT_OK);
  pks_can_heartbeat_t hb;
  assert_int_equal(pks_can_decode_heartbeat(&r3.port.tx.back(), &hb), PKS_CAN_OK);
  assert_int_equal(hb.node, r3.cfg.controller_node);
  for (int s = -1; s <= 4; ++s) assert_non_null(pks_can_bus_state_str(s));
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_init_refuses_bad_config),
      cmocka_unit_test(test_velocity_frames_per_cycle),
      cmocka_unit_test(test_feedback_and_age),
      cmocka_unit_test(test_rejected_frames_counted_never_applied),
      cmocka_unit_test(test_poll_is_bounded),
      cmocka_unit_test(test_tx_full_never_blocks_nor_faults),
      cmocka_unit_test(test_error_passive_is_a_fault_and_rests_the_arm),
      cmocka_unit_test(test_bus_off_is_a_fault),
      cmocka_unit_test(test_port_failures_are_faults),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
