// SPDX-License-Identifier: MIT
// A scripted port table for the CAN link tests: frames queued for can_rx, every can_tx
// recorded, the transmit answer and the clock set by the test (fault injection through the
// port table: a full queue, a failing controller, error events, a clock that jumps).
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "can_protocol.h"
#include "pks_port.h"

namespace pks_test {

struct FakePort {
  std::deque<pks_can_frame_t> rx;
  std::vector<pks_can_frame_t> tx;
  int tx_answer = PKS_PORT_OK;  // what can_tx returns (the frame is recorded only on OK)
  int rx_answer = PKS_PORT_OK;  // what can_rx returns when frames are queued
  std::int64_t now = 1000000000;
  int tx_calls = 0;

  pks_can_port_t table() {
    pks_can_port_t p;
    p.ctx = this;
    p.now_ns = [](void* c) { return static_cast<FakePort*>(c)->now; };
    p.can_tx = [](void* c, const pks_can_frame_t* f) {
      auto* s = static_cast<FakePort*>(c);
      s->tx_calls++;
      if (s->tx_answer == PKS_PORT_OK) s->tx.push_back(*f);
      return s->tx_answer;
    };
    p.can_rx = [](void* c, pks_can_frame_t* f) {
      auto* s = static_cast<FakePort*>(c);
      if (s->rx.empty()) return PKS_PORT_EMPTY;
      if (s->rx_answer != PKS_PORT_OK) return s->rx_answer;
      *f = s->rx.front();
      s->rx.pop_front();
      return PKS_PORT_OK;
    };
    p.log = nullptr;
    return p;
  }

  void push_state(std::uint8_t node, std::int32_t pos, std::int16_t vel, std::uint8_t st,
                  std::uint8_t ctr, std::int64_t stamp) {
    pks_can_state_t m{node, pos, vel, st, ctr};
    pks_can_frame_t f;
    pks_can_encode_state(&m, &f);
    f.timestamp_ns = stamp;
    rx.push_back(f);
  }
  void push_error(std::uint32_t bits) {
    pks_can_frame_t f{};
    f.flags = PKS_CAN_FLAG_ERROR;
    f.id = bits;
    f.len = 8;
    f.timestamp_ns = now;
    rx.push_back(f);
  }
};

}  // namespace pks_test
