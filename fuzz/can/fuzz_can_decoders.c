/* SPDX-License-Identifier: MIT */
/* libFuzzer harness for the CAN decoders (port/can_protocol.h) and the controller's receive
 * path (port/can_link.h). The input is a sequence of 14-byte records, each one frame as a port
 * could deliver it: id (4 bytes LE, any value), len (1 byte, any value, even > 64), flags (1
 * byte, any bits), 8 data bytes. Besides memory safety (ASan, UBSan) it checks:
 * - a decoder that accepts a frame re-encodes it to the same identifier, length and bytes
 *   (decoding is exact and canonical: no two frames mean the same message);
 * - classify agrees with the decoders about which message an identifier carries;
 * - the link takes every record once and counts each exactly once. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "can_link.h"
#include "can_protocol.h"

#define RECORD 14

typedef struct {
  const uint8_t* data;
  size_t size;
  size_t pos;
  int64_t now;
  uint64_t tx;
} feed_t;

static void record_to_frame(const uint8_t* r, pks_can_frame_t* f) {
  memset(f, 0, sizeof *f);
  f->id = (uint32_t)r[0] | ((uint32_t)r[1] << 8) | ((uint32_t)r[2] << 16) | ((uint32_t)r[3] << 24);
  f->len = r[4];
  f->flags = r[5];
  memcpy(f->data, r + 6, 8);
}

static int same_frame(const pks_can_frame_t* a, const pks_can_frame_t* b) {
  return a->id == b->id && a->len == b->len && memcmp(a->data, b->data, a->len) == 0;
}

static void check_decoders(const pks_can_frame_t* f) {
  uint8_t node = 0;
  const pks_can_kind_t kind = pks_can_classify(f->id, f->flags, &node);
  pks_can_frame_t g;
  pks_can_control_t c;
  pks_can_velocity_t v;
  pks_can_state_t s;
  pks_can_heartbeat_t h;
  const int rc_c = pks_can_decode_control(f, &c);
  const int rc_v = pks_can_decode_velocity(f, &v);
  const int rc_s = pks_can_decode_state(f, &s);
  const int rc_h = pks_can_decode_heartbeat(f, &h);
  const int accepted = (rc_c == PKS_CAN_OK) + (rc_v == PKS_CAN_OK) + (rc_s == PKS_CAN_OK) + (rc_h == PKS_CAN_OK);
  if (accepted > 1) abort();
  if (rc_c == PKS_CAN_OK) {
    if (kind != PKS_CAN_KIND_CONTROL || pks_can_encode_control(&c, &g) != PKS_CAN_OK || !same_frame(f, &g)) abort();
  }
  if (rc_v == PKS_CAN_OK) {
    if (kind != PKS_CAN_KIND_VELOCITY || v.node != node || pks_can_encode_velocity(&v, &g) != PKS_CAN_OK ||
        !same_frame(f, &g))
      abort();
  }
  if (rc_s == PKS_CAN_OK) {
    if (kind != PKS_CAN_KIND_STATE || s.node != node || pks_can_encode_state(&s, &g) != PKS_CAN_OK ||
        !same_frame(f, &g))
      abort();
  }
  if (rc_h == PKS_CAN_OK) {
    if (kind != PKS_CAN_KIND_HEARTBEAT || h.node != node || pks_can_encode_heartbeat(&h, &g) != PKS_CAN_OK ||
        !same_frame(f, &g))
      abort();
  }
  /* A frame of the protocol's kind never fails on its identifier. */
  if (kind == PKS_CAN_KIND_VELOCITY && rc_v == PKS_CAN_E_ID) abort();
  if (kind == PKS_CAN_KIND_STATE && rc_s == PKS_CAN_E_ID) abort();
  if (kind == PKS_CAN_KIND_CONTROL && rc_c == PKS_CAN_E_ID) abort();
  if (kind == PKS_CAN_KIND_HEARTBEAT && rc_h == PKS_CAN_E_ID) abort();
}

static int64_t fake_now(void* ctx) {
  feed_t* f = (feed_t*)ctx;
  f->now += 1000;
  return f->now;
}
static int fake_tx(void* ctx, const pks_can_frame_t* frame) {
  (void)frame;
  ((feed_t*)ctx)->tx++;
  return PKS_PORT_OK;
}
static int fake_rx(void* ctx, pks_can_frame_t* frame) {
  feed_t* f = (feed_t*)ctx;
  if (f->pos + RECORD > f->size) return PKS_PORT_EMPTY;
  record_to_frame(f->data + f->pos, frame);
  frame->timestamp_ns = f->now;
  f->pos += RECORD;
  return PKS_PORT_OK;
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  for (size_t p = 0; p + RECORD <= size; p += RECORD) {
    pks_can_frame_t f;
    record_to_frame(data + p, &f);
    check_decoders(&f);
  }
  feed_t feed = {data, size, 0, 1, 0};
  pks_can_port_t port = {fake_now, &feed, fake_tx, fake_rx, NULL};
  pks_can_link_config_t cfg;
  pks_can_link_config_default(&cfg, 7);
  cfg.max_rx_per_poll = 1 << 20;
  pks_can_link_t link;
  if (pks_can_link_init(&link, &cfg, &port, 0) != PKS_CAN_LINK_OK) abort();
  const int n = pks_can_link_poll(&link);
  if (n != (int)(size / RECORD)) abort();
  const pks_can_link_counters_t* k = &link.count;
  const uint64_t classified = k->error_events + k->rx_state + k->rx_heartbeat + k->rx_own_commands +
                              k->rx_unknown_id + k->rx_bad_format + k->rx_bad_length + k->rx_bad_check +
                              k->rx_bad_field + k->rx_repeated;
  if (k->rx_frames != (uint64_t)n || classified != k->rx_frames) abort();
  double q[7], v[7], zero[7] = {0, 0, 0, 0, 0, 0, 0};
  int64_t age;
  const int fresh = pks_can_link_feedback(&link, fake_now(&feed), q, v, &age);
  if (fresh < 0 || fresh > 7) abort();
  for (int j = 0; j < 7; ++j)
    if (q[j] != q[j] || v[j] != v[j]) abort(); /* finite by construction: counts x scale */
  pks_can_link_send_velocity(&link, zero);
  if (feed.tx < 7) abort();
  return 0;
}
