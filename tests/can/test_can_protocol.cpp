// SPDX-License-Identifier: MIT
// Exhaustive tests of the CAN protocol's pure encoders and decoders (port/can_protocol.h):
// every identifier, every length, every sequence number, every field value of the small fields,
// every 1-, 2- and 3-bit corruption of the checked bytes, the sequence trackers against their
// definition, and golden frames computed independently (tests/can/pks_can_decode.py's CRCs).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <random>

#include "can_protocol.h"

#include "pks_cmocka.h"

namespace {

constexpr std::uint64_t kSeed = 20261213;

pks_can_frame_t velocity_frame(std::uint8_t node, std::int32_t v, std::uint16_t seq) {
  pks_can_velocity_t m{node, v, seq};
  pks_can_frame_t f;
  assert_int_equal(pks_can_encode_velocity(&m, &f), PKS_CAN_OK);
  return f;
}

pks_can_frame_t state_frame(std::uint8_t node, std::int32_t p, std::int16_t v, std::uint8_t st,
                            std::uint8_t ctr) {
  pks_can_state_t m{node, p, v, st, ctr};
  pks_can_frame_t f;
  assert_int_equal(pks_can_encode_state(&m, &f), PKS_CAN_OK);
  return f;
}

pks_can_frame_t control_frame(std::uint8_t cmd, std::uint8_t node, std::uint16_t seq) {
  pks_can_control_t m{cmd, node, seq};
  pks_can_frame_t f;
  assert_int_equal(pks_can_encode_control(&m, &f), PKS_CAN_OK);
  return f;
}

std::string hex(const pks_can_frame_t& f) {
  char buf[200];
  int n = std::snprintf(buf, sizeof buf, "%03X#", static_cast<unsigned>(f.id));
  for (int i = 0; i < f.len; ++i) n += std::snprintf(buf + n, sizeof buf - n, "%02X", f.data[i]);
  return buf;
}

void test_crc_catalogue(void**) {
  // The check values of the CRC catalogue ("123456789").
  const std::uint8_t msg[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  assert_int_equal(pks_can_crc16(msg, 9), 0x29B1);
  assert_int_equal(pks_can_crc8(msg, 9), 0xDF);
  assert_int_equal(pks_can_crc16(msg, 0), 0xFFFF);
  assert_int_equal(pks_can_crc8(msg, 0), 0x00);
}

// Frames computed by the independent Python implementation (tests/can/pks_can_decode.py,
// `--golden`); they pin the byte layout of docs/can-protocol.md.
void test_golden_frames(void**) {
  assert_string_equal(hex(velocity_frame(0x11, 1234567, 42)).c_str(), "211#87D612002A004045");
  assert_string_equal(hex(velocity_frame(0x17, -1000000, 0xFFFF)).c_str(), "217#C0BDF0FFFFFF791A");
  assert_string_equal(hex(state_frame(0x11, -2500000, -1500, 1, 9)).c_str(), "191#60DAD9FF24FA9118");
  assert_string_equal(hex(control_frame(PKS_CAN_CMD_ENABLE, 0, 7)).c_str(), "010#010007000000ACCC");
  assert_string_equal(hex(control_frame(PKS_CAN_CMD_QUICK_STOP, 0x13, 300)).c_str(),
                      "010#02132C010000A5F6");
  pks_can_heartbeat_t hb{0x01, PKS_CAN_NMT_OPERATIONAL};
  pks_can_frame_t f;
  assert_int_equal(pks_can_encode_heartbeat(&hb, &f), PKS_CAN_OK);
  assert_string_equal(hex(f).c_str(), "701#05");
}

void test_velocity_round_trip(void**) {
  std::printf("seed %llu\n", static_cast<unsigned long long>(kSeed));
  // Every sequence number for a few nodes, every node for a few sequence numbers.
  const std::int32_t vs[] = {0, 1, -1, 1000000, -1000000, std::numeric_limits<std::int32_t>::max(),
                             std::numeric_limits<std::int32_t>::min()};
  for (std::uint8_t node : {std::uint8_t{1}, std::uint8_t{0x11}, std::uint8_t{127}})
    for (std::uint32_t seq = 0; seq <= 0xFFFF; ++seq) {
      const std::int32_t v = vs[seq % 7];
      pks_can_frame_t f = velocity_frame(node, v, static_cast<std::uint16_t>(seq));
      pks_can_velocity_t m;
      assert_int_equal(pks_can_decode_velocity(&f, &m), PKS_CAN_OK);
      assert_int_equal(m.node, node);
      assert_int_equal(m.velocity, v);
      assert_int_equal(m.seq, seq);
    }
  std::mt19937_64 rng(kSeed);
  for (int node = 1; node <= 127; ++node)
    for (int k = 0; k < 2000; ++k) {
      const auto v = static_cast<std::int32_t>(static_cast<std::uint32_t>(rng()));
      const auto seq = static_cast<std::uint16_t>(rng());
      pks_can_frame_t f = velocity_frame(static_cast<std::uint8_t>(node), v, seq);
      assert_int_equal(f.id, 0x200u + node);
      assert_int_equal(f.len, 8);
      pks_can_velocity_t m;
      assert_int_equal(pks_can_decode_velocity(&f, &m), PKS_CAN_OK);
      assert_true(m.node == node && m.velocity == v && m.seq == seq);
    }
}

void test_state_round_trip(void**) {
  std::mt19937_64 rng(kSeed + 1);
  // Every velocity count, every state, every counter.
  for (std::int32_t v = -32768; v <= 32767; ++v) {
    const auto st = static_cast<std::uint8_t>((v + 32768) % PKS_CAN_DRIVE_STATE_COUNT);
    const auto ctr = static_cast<std::uint8_t>(((v + 32768) / 7) % 16);
    const auto p = static_cast<std::int32_t>(static_cast<std::uint32_t>(rng()));
    const auto node = static_cast<std::uint8_t>(1 + (v + 32768) % 127);
    pks_can_frame_t f = state_frame(node, p, static_cast<std::int16_t>(v), st, ctr);
    pks_can_state_t m;
    assert_int_equal(pks_can_decode_state(&f, &m), PKS_CAN_OK);
    assert_true(m.node == node && m.position == p && m.velocity == v && m.state == st &&
                m.counter == ctr);
  }
  for (std::int32_t p : {std::numeric_limits<std::int32_t>::min(), -1, 0, 1,
                         std::numeric_limits<std::int32_t>::max()}) {
    pks_can_frame_t f = state_frame(5, p, 0, 0, 0);
    pks_can_state_t m;
    assert_int_equal(pks_can_decode_state(&f, &m), PKS_CAN_OK);
    assert_int_equal(m.position, p);
  }
}

void test_control_and_heartbeat_round_trip(void**) {
  for (unsigned cmd = 0; cmd < PKS_CAN_CMD_COUNT; ++cmd)
    for (unsigned node = 0; node <= 127; ++node)
      for (std::uint32_t seq : {0u, 1u, 255u, 256u, 32767u, 32768u, 65535u}) {
        pks_can_frame_t f = control_frame(static_cast<std::uint8_t>(cmd), static_cast<std::uint8_t>(node),
                                          static_cast<std::uint16_t>(seq));
        pks_can_control_t m;
        assert_int_equal(pks_can_decode_control(&f, &m), PKS_CAN_OK);
        assert_true(m.command == cmd && m.node == node && m.seq == seq);
      }
  for (unsigned node = 1; node <= 127; ++node)
    for (unsigned nmt = 0; nmt <= 255; ++nmt) {
      pks_can_heartbeat_t hb{static_cast<std::uint8_t>(node), static_cast<std::uint8_t>(nmt)};
      pks_can_frame_t f;
      assert_int_equal(pks_can_encode_heartbeat(&hb, &f), PKS_CAN_OK);
      pks_can_heartbeat_t m;
      assert_int_equal(pks_can_decode_heartbeat(&f, &m), PKS_CAN_OK);
      assert_true(m.node == node && m.nmt == nmt);
    }
}

void test_encoders_refuse(void**) {
  pks_can_frame_t f;
  for (unsigned node : {0u, 128u, 200u, 255u}) {
    pks_can_velocity_t v{static_cast<std::uint8_t>(node), 0, 0};
    assert_int_equal(pks_can_encode_velocity(&v, &f), PKS_CAN_E_ID);
    pks_can_state_t s{static_cast<std::uint8_t>(node), 0, 0, 0, 0};
    assert_int_equal(pks_can_encode_state(&s, &f), PKS_CAN_E_ID);
    pks_can_heartbeat_t h{static_cast<std::uint8_t>(node), 5};
    assert_int_equal(pks_can_encode_heartbeat(&h, &f), PKS_CAN_E_ID);
  }
  pks_can_control_t c{PKS_CAN_CMD_COUNT, 0, 0};
  assert_int_equal(pks_can_encode_control(&c, &f), PKS_CAN_E_FIELD);
  c = {0, 128, 0};
  assert_int_equal(pks_can_encode_control(&c, &f), PKS_CAN_E_ID);
  pks_can_state_t s{1, 0, 0, PKS_CAN_DRIVE_STATE_COUNT, 0};
  assert_int_equal(pks_can_encode_state(&s, &f), PKS_CAN_E_FIELD);
  s = {1, 0, 0, 0, 16};
  assert_int_equal(pks_can_encode_state(&s, &f), PKS_CAN_E_FIELD);
  assert_int_equal(pks_can_encode_velocity(nullptr, &f), PKS_CAN_E_ARG);
  pks_can_velocity_t v{1, 0, 0};
  assert_int_equal(pks_can_encode_velocity(&v, nullptr), PKS_CAN_E_ARG);
  assert_int_equal(pks_can_decode_velocity(nullptr, &v), PKS_CAN_E_ARG);
  for (int rc = 1; rc >= -7; --rc) assert_non_null(pks_can_status_str(rc));
}

// Decodes f with the decoder of `kind`, returns its code.
int decode_as(pks_can_kind_t kind, const pks_can_frame_t& f) {
  switch (kind) {
    case PKS_CAN_KIND_CONTROL: { pks_can_control_t m; return pks_can_decode_control(&f, &m); }
    case PKS_CAN_KIND_STATE: { pks_can_state_t m; return pks_can_decode_state(&f, &m); }
    case PKS_CAN_KIND_VELOCITY: { pks_can_velocity_t m; return pks_can_decode_velocity(&f, &m); }
    case PKS_CAN_KIND_HEARTBEAT: { pks_can_heartbeat_t m; return pks_can_decode_heartbeat(&f, &m); }
    default: return 99;
  }
}

void test_every_identifier(void**) {
  const pks_can_kind_t kinds[] = {PKS_CAN_KIND_CONTROL, PKS_CAN_KIND_STATE, PKS_CAN_KIND_VELOCITY,
                                  PKS_CAN_KIND_HEARTBEAT};
  int counts[5] = {0, 0, 0, 0, 0};
  for (std::uint32_t id = 0; id <= 0x7FF; ++id) {
    std::uint8_t node = 99;
    const pks_can_kind_t k = pks_can_classify(id, 0, &node);
    counts[k]++;
    pks_can_kind_t want = PKS_CAN_KIND_UNKNOWN;
    const std::uint32_t n = id & 0x7F, fn = id & 0x780;
    if (id == 0x010) want = PKS_CAN_KIND_CONTROL;
    else if (n != 0 && fn == 0x180) want = PKS_CAN_KIND_STATE;
    else if (n != 0 && fn == 0x200) want = PKS_CAN_KIND_VELOCITY;
    else if (n != 0 && fn == 0x700) want = PKS_CAN_KIND_HEARTBEAT;
    assert_int_equal(k, want);
    assert_int_equal(node, (want == PKS_CAN_KIND_UNKNOWN || want == PKS_CAN_KIND_CONTROL) ? 0 : n);
    // The same identifier as extended, remote or error frame is never a protocol message.
    assert_int_equal(pks_can_classify(id, PKS_CAN_FLAG_EXTENDED, nullptr), PKS_CAN_KIND_UNKNOWN);
    assert_int_equal(pks_can_classify(id, PKS_CAN_FLAG_RTR, nullptr), PKS_CAN_KIND_UNKNOWN);
    assert_int_equal(pks_can_classify(id, PKS_CAN_FLAG_ERROR, nullptr), PKS_CAN_KIND_UNKNOWN);
    // Each decoder refuses every identifier that is not its own, whatever the payload.
    pks_can_frame_t f;
    std::memset(&f, 0xA5, sizeof f);
    f.flags = 0;
    f.id = id;
    for (pks_can_kind_t d : kinds) {
      f.len = d == PKS_CAN_KIND_HEARTBEAT ? 1 : 8;
      const int rc = decode_as(d, f);
      if (d != want) assert_int_equal(rc, PKS_CAN_E_ID);
      else assert_int_not_equal(rc, PKS_CAN_E_ID);
    }
  }
  assert_int_equal(counts[PKS_CAN_KIND_CONTROL], 1);
  assert_int_equal(counts[PKS_CAN_KIND_STATE], 127);
  assert_int_equal(counts[PKS_CAN_KIND_VELOCITY], 127);
  assert_int_equal(counts[PKS_CAN_KIND_HEARTBEAT], 127);
  for (std::uint32_t id : {0x800u, 0x1FFFFFFFu, 0xFFFFFFFFu})
    assert_int_equal(pks_can_classify(id, 0, nullptr), PKS_CAN_KIND_UNKNOWN);
}

void test_every_length_and_format(void**) {
  const pks_can_frame_t good[4] = {control_frame(1, 0, 3), state_frame(0x12, 5, 6, 1, 2),
                                   velocity_frame(0x12, 77, 9), [] {
                                     pks_can_heartbeat_t h{0x12, 5};
                                     pks_can_frame_t f;
                                     pks_can_encode_heartbeat(&h, &f);
                                     return f;
                                   }()};
  const pks_can_kind_t kinds[4] = {PKS_CAN_KIND_CONTROL, PKS_CAN_KIND_STATE, PKS_CAN_KIND_VELOCITY,
                                   PKS_CAN_KIND_HEARTBEAT};
  for (int k = 0; k < 4; ++k) {
    for (int len = 0; len <= 64; ++len) {
      pks_can_frame_t f = good[k];
      f.len = static_cast<std::uint8_t>(len);
      const int rc = decode_as(kinds[k], f);
      if (len == good[k].len) assert_int_equal(rc, PKS_CAN_OK);
      else assert_int_equal(rc, PKS_CAN_E_LENGTH);
      f.flags = PKS_CAN_FLAG_FD | PKS_CAN_FLAG_BRS;  // the optional CAN FD transport
      assert_int_equal(decode_as(kinds[k], f), len == good[k].len ? PKS_CAN_OK : PKS_CAN_E_LENGTH);
    }
    for (std::uint8_t flag : {PKS_CAN_FLAG_EXTENDED, PKS_CAN_FLAG_RTR, PKS_CAN_FLAG_ERROR}) {
      pks_can_frame_t f = good[k];
      f.flags = flag;
      assert_int_equal(decode_as(kinds[k], f), PKS_CAN_E_FORMAT);
    }
  }
}

// Flips `nbits` distinct bits among the checked bits (the node part of the identifier and every
// payload bit) of frame f in every combination; the decoder of its kind must refuse each.
template <class Decode>
long flip_all(const pks_can_frame_t& f, int nbits, Decode decode) {
  const int payload_bits = 8 * f.len;
  const int total = 7 + payload_bits;  // identifier bits 0..6 (the node) first
  auto flip = [&](pks_can_frame_t* g, int b) {
    if (b < 7) g->id ^= 1u << b;
    else g->data[(b - 7) / 8] ^= static_cast<std::uint8_t>(1u << ((b - 7) % 8));
  };
  long n = 0;
  for (int a = 0; a < total; ++a)
    for (int b = nbits > 1 ? a + 1 : total; b < (nbits > 1 ? total : total + 1); ++b)
      for (int c = nbits > 2 ? b + 1 : total; c < (nbits > 2 ? total : total + 1); ++c) {
        pks_can_frame_t g = f;
        flip(&g, a);
        if (nbits > 1) flip(&g, b);
        if (nbits > 2) flip(&g, c);
        const int rc = decode(g);
        if (rc == PKS_CAN_OK) {
          std::printf("undetected %d-bit error at bits %d %d %d of %s\n", nbits, a, b, c, hex(f).c_str());
          fail();
        }
        ++n;
      }
  return n;
}

void test_corruption_detected(void**) {
  std::mt19937_64 rng(kSeed + 2);
  long checked = 0;
  auto vel = [](const pks_can_frame_t& g) { pks_can_velocity_t m; return pks_can_decode_velocity(&g, &m); };
  auto ctl = [](const pks_can_frame_t& g) { pks_can_control_t m; return pks_can_decode_control(&g, &m); };
  auto st = [](const pks_can_frame_t& g) { pks_can_state_t m; return pks_can_decode_state(&g, &m); };
  for (int k = 0; k < 6; ++k) {
    const auto node = static_cast<std::uint8_t>(1 + rng() % 127);
    const auto v = static_cast<std::int32_t>(static_cast<std::uint32_t>(rng()));
    const auto seq = static_cast<std::uint16_t>(rng());
    for (int nbits = 1; nbits <= 3; ++nbits) {
      checked += flip_all(velocity_frame(node, v, seq), nbits, vel);
      checked += flip_all(control_frame(static_cast<std::uint8_t>(rng() % 4), node, seq), nbits, ctl);
      checked += flip_all(state_frame(node, v, static_cast<std::int16_t>(seq), static_cast<std::uint8_t>(rng() % 6),
                                      static_cast<std::uint8_t>(rng() % 16)),
                          nbits, st);
    }
  }
  std::printf("%ld corrupted frames, every one refused\n", checked);
}

void test_sequence_tracker(void**) {
  std::mt19937_64 rng(kSeed + 3);
  std::uint16_t lasts[8] = {0, 1, 0x7FFF, 0x8000, 0xFFFF, 0, 0, 0};
  for (int i = 5; i < 8; ++i) lasts[i] = static_cast<std::uint16_t>(rng());
  for (std::uint16_t last : lasts)
    for (std::uint32_t next = 0; next <= 0xFFFF; ++next) {
      pks_can_seq_rx_t s;
      pks_can_seq_reset(&s);
      std::uint32_t lost = 77;
      assert_int_equal(pks_can_seq_check(&s, last, &lost), PKS_CAN_SEQ_FIRST);
      assert_int_equal(lost, 0);
      const std::uint32_t d = static_cast<std::uint16_t>(next - last);
      const int rc = pks_can_seq_check(&s, static_cast<std::uint16_t>(next), &lost);
      if (d == 0) assert_int_equal(rc, PKS_CAN_SEQ_REPEAT);
      else if (d == 1) assert_int_equal(rc, PKS_CAN_SEQ_NEXT);
      else if (d < 0x8000) { assert_int_equal(rc, PKS_CAN_SEQ_GAP); assert_int_equal(lost, d - 1); }
      else assert_int_equal(rc, PKS_CAN_SEQ_OLD);
      assert_int_equal(s.last, rc >= 0 ? next : last);
    }
  for (unsigned last = 0; last < 16; ++last)
    for (unsigned next = 0; next < 16; ++next) {
      pks_can_seq_rx_t s;
      pks_can_seq_reset(&s);
      std::uint32_t lost;
      assert_int_equal(pks_can_counter4_check(&s, static_cast<std::uint8_t>(last), &lost), PKS_CAN_SEQ_FIRST);
      const unsigned d = (next - last) & 15u;
      const int rc = pks_can_counter4_check(&s, static_cast<std::uint8_t>(next), &lost);
      if (d == 0) assert_int_equal(rc, PKS_CAN_SEQ_REPEAT);
      else if (d == 1) assert_int_equal(rc, PKS_CAN_SEQ_NEXT);
      else if (d < 8) { assert_int_equal(rc, PKS_CAN_SEQ_GAP); assert_int_equal(lost, d - 1); }
      else assert_int_equal(rc, PKS_CAN_SEQ_OLD);
    }
  // A whole wrap of the 16-bit counter in order: all NEXT.
  pks_can_seq_rx_t s;
  pks_can_seq_reset(&s);
  assert_int_equal(pks_can_seq_check(&s, 65000, nullptr), PKS_CAN_SEQ_FIRST);
  for (std::uint32_t i = 1; i <= 70000; ++i)
    assert_int_equal(pks_can_seq_check(&s, static_cast<std::uint16_t>(65000 + i), nullptr), PKS_CAN_SEQ_NEXT);
}

void test_scaling(void**) {
  pks_can_scale_t sc;
  pks_can_scale_default(&sc);
  assert_true(pks_can_scale_valid(&sc));
  pks_can_scale_t bad = sc;
  bad.position_rad = 0.0;
  assert_false(pks_can_scale_valid(&bad));
  bad.position_rad = std::numeric_limits<double>::infinity();
  assert_false(pks_can_scale_valid(&bad));
  bad.position_rad = std::nan("");
  assert_false(pks_can_scale_valid(&bad));
  std::int32_t c32;
  std::int16_t c16;
  assert_int_equal(pks_can_to_counts32(1.0, 1e-6, &c32), 0);
  assert_int_equal(c32, 1000000);
  assert_int_equal(pks_can_to_counts32(-0.5e-6, 1e-6, &c32), 0);  // halves away from zero
  assert_int_equal(c32, -1);
  assert_int_equal(pks_can_to_counts32(0.49e-6, 1e-6, &c32), 0);
  assert_int_equal(c32, 0);
  assert_int_equal(pks_can_to_counts32(1e9, 1e-6, &c32), 1);
  assert_int_equal(c32, std::numeric_limits<std::int32_t>::max());
  assert_int_equal(pks_can_to_counts32(-std::numeric_limits<double>::infinity(), 1e-6, &c32), 1);
  assert_int_equal(c32, std::numeric_limits<std::int32_t>::min());
  assert_int_equal(pks_can_to_counts32(std::nan(""), 1e-6, &c32), PKS_CAN_E_ARG);
  assert_int_equal(c32, 0);
  assert_int_equal(pks_can_to_counts32(1.0, 0.0, &c32), PKS_CAN_E_ARG);
  assert_int_equal(pks_can_to_counts32(2147.4836469, 1e-6, &c32), 0);  // rounds onto the maximum
  assert_int_equal(c32, std::numeric_limits<std::int32_t>::max());
  assert_int_equal(pks_can_to_counts16(40.0, 1e-3, &c16), 1);
  assert_int_equal(c16, 32767);
  assert_int_equal(pks_can_to_counts16(-40.0, 1e-3, &c16), 1);
  assert_int_equal(c16, -32768);
  // counts -> value -> counts is the identity for every 16-bit count and sampled 32-bit ones.
  for (std::int32_t c = -32768; c <= 32767; ++c) {
    assert_int_equal(pks_can_to_counts16(c * sc.state_velocity_rad_s, sc.state_velocity_rad_s, &c16), 0);
    assert_int_equal(c16, c);
  }
  std::mt19937_64 rng(kSeed + 4);
  for (int k = 0; k < 200000; ++k) {
    const auto c = static_cast<std::int32_t>(static_cast<std::uint32_t>(rng()));
    assert_int_equal(pks_can_to_counts32(c * sc.position_rad, sc.position_rad, &c32), 0);
    assert_int_equal(c32, c);
  }
  // value -> counts -> value is within half a count.
  for (int k = 0; k < 200000; ++k) {
    const double v = std::uniform_real_distribution<double>(-2000.0, 2000.0)(rng);
    assert_int_equal(pks_can_to_counts32(v, sc.command_velocity_rad_s, &c32), 0);
    assert_true(std::fabs(c32 * sc.command_velocity_rad_s - v) <= 0.5000001 * sc.command_velocity_rad_s);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_crc_catalogue),
      cmocka_unit_test(test_golden_frames),
      cmocka_unit_test(test_velocity_round_trip),
      cmocka_unit_test(test_state_round_trip),
      cmocka_unit_test(test_control_and_heartbeat_round_trip),
      cmocka_unit_test(test_encoders_refuse),
      cmocka_unit_test(test_every_identifier),
      cmocka_unit_test(test_every_length_and_format),
      cmocka_unit_test(test_corruption_detected),
      cmocka_unit_test(test_sequence_tracker),
      cmocka_unit_test(test_scaling),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
