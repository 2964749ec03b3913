/* SPDX-License-Identifier: MIT */
/* The CAN protocol's encoders and decoders (docs/can-protocol.md). Pure C99: no OS header, no
 * allocation, no globals but constant strings. */
#include "can_protocol.h"

#include <string.h>

/* Little-endian field access: the protocol is little-endian like CANopen. */
static void put_u16(uint8_t* p, uint16_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)(v >> 8);
}
static void put_u32(uint8_t* p, uint32_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)((v >> 8) & 0xFFu);
  p[2] = (uint8_t)((v >> 16) & 0xFFu);
  p[3] = (uint8_t)(v >> 24);
}
static uint16_t get_u16(const uint8_t* p) { return (uint16_t)(p[0] | (uint16_t)(p[1] << 8)); }
static uint32_t get_u32(const uint8_t* p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
/* Two's complement conversions without implementation-defined casts. */
static uint32_t from_i32(int32_t v) { return v < 0 ? (uint32_t)(-(v + 1)) ^ 0xFFFFFFFFu : (uint32_t)v; }
static int32_t to_i32(uint32_t u) {
  return u > 0x7FFFFFFFu ? -(int32_t)(u ^ 0xFFFFFFFFu) - 1 : (int32_t)u;
}
static uint16_t from_i16(int16_t v) {
  return v < 0 ? (uint16_t)((uint16_t)(-(v + 1)) ^ 0xFFFFu) : (uint16_t)v;
}
static int16_t to_i16(uint16_t u) {
  return u > 0x7FFFu ? (int16_t)(-(int16_t)(u ^ 0xFFFFu) - 1) : (int16_t)u;
}

uint16_t pks_can_crc16(const uint8_t* bytes, uint32_t n) {
  uint16_t crc = 0xFFFFu;
  for (uint32_t i = 0; i < n; ++i) { /* bound: n (at most 11 in the protocol) */
    crc = (uint16_t)(crc ^ (uint16_t)(bytes[i] << 8));
    for (int b = 0; b < 8; ++b) /* bound: 8 */
      crc = (crc & 0x8000u) ? (uint16_t)((crc << 1) ^ 0x1021u) : (uint16_t)(crc << 1);
  }
  return crc;
}

uint8_t pks_can_crc8(const uint8_t* bytes, uint32_t n) {
  uint8_t crc = 0xFFu;
  for (uint32_t i = 0; i < n; ++i) { /* bound: n (at most 10 in the protocol) */
    crc = (uint8_t)(crc ^ bytes[i]);
    for (int b = 0; b < 8; ++b) /* bound: 8 */
      crc = (crc & 0x80u) ? (uint8_t)((crc << 1) ^ 0x2Fu) : (uint8_t)(crc << 1);
  }
  return (uint8_t)(crc ^ 0xFFu);
}

/* The checked bytes: the identifier (2 bytes, little-endian) and the length come first, so a
 * frame delivered under another identifier or cut short fails its check (AUTOSAR E2E's
 * "data ID" idea). */
static uint32_t check_input(uint32_t id, uint8_t len, const uint8_t* data, uint32_t n,
                            uint8_t* out) {
  out[0] = (uint8_t)(id & 0xFFu);
  out[1] = (uint8_t)((id >> 8) & 0xFFu);
  out[2] = len;
  memcpy(out + 3, data, n);
  return n + 3u;
}
static uint16_t frame_crc16(uint32_t id, uint8_t len, const uint8_t* data) {
  uint8_t buf[16];
  const uint32_t n = check_input(id, len, data, 6u, buf);
  return pks_can_crc16(buf, n);
}
static uint8_t frame_crc8(uint32_t id, uint8_t len, const uint8_t* data) {
  uint8_t buf[16];
  const uint32_t n = check_input(id, len, data, 7u, buf);
  return pks_can_crc8(buf, n);
}

static void clear(pks_can_frame_t* f, uint32_t id, uint8_t len) {
  memset(f, 0, sizeof *f);
  f->id = id;
  f->len = len;
}

static int node_ok(uint8_t node) { return node >= PKS_CAN_NODE_MIN && node <= PKS_CAN_NODE_MAX; }

pks_can_kind_t pks_can_classify(uint32_t id, uint8_t flags, uint8_t* node) {
  pks_can_kind_t kind = PKS_CAN_KIND_UNKNOWN;
  uint8_t n = 0;
  if (!(flags & (PKS_CAN_FLAG_EXTENDED | PKS_CAN_FLAG_RTR | PKS_CAN_FLAG_ERROR)) && id <= 0x7FFu) {
    const uint32_t fn = id & PKS_CAN_FUNCTION_MASK;
    n = (uint8_t)(id & PKS_CAN_NODE_MASK);
    if (id == PKS_CAN_ID_CONTROL) {
      kind = PKS_CAN_KIND_CONTROL;
      n = 0;
    } else if (n != 0) {
      if (fn == PKS_CAN_ID_STATE_BASE) kind = PKS_CAN_KIND_STATE;
      else if (fn == PKS_CAN_ID_VELOCITY_BASE) kind = PKS_CAN_KIND_VELOCITY;
      else if (fn == PKS_CAN_ID_HEARTBEAT_BASE) kind = PKS_CAN_KIND_HEARTBEAT;
    }
    if (kind == PKS_CAN_KIND_UNKNOWN) n = 0;
  }
  if (node) *node = n;
  return kind;
}

const char* pks_can_status_str(int code) {
  switch (code) {
    case PKS_CAN_OK: return "ok";
    case PKS_CAN_E_ID: return "wrong identifier";
    case PKS_CAN_E_FORMAT: return "wrong frame format";
    case PKS_CAN_E_LENGTH: return "wrong length";
    case PKS_CAN_E_CHECK: return "check failed";
    case PKS_CAN_E_FIELD: return "field out of range";
    case PKS_CAN_E_ARG: return "invalid argument";
    default: return "unknown status";
  }
}

/* The checks every decoder makes before its own: identifier kind, format, length. */
static int precheck(const pks_can_frame_t* f, pks_can_kind_t want, uint8_t len, uint8_t* node) {
  if (!f) return PKS_CAN_E_ARG;
  if (f->flags & (PKS_CAN_FLAG_EXTENDED | PKS_CAN_FLAG_RTR | PKS_CAN_FLAG_ERROR)) {
    /* Name the identifier problem first when the bare identifier is not this message. */
    uint8_t n;
    if (pks_can_classify(f->id, 0, &n) != want) return PKS_CAN_E_ID;
    return PKS_CAN_E_FORMAT;
  }
  if (pks_can_classify(f->id, f->flags, node) != want) return PKS_CAN_E_ID;
  if (f->len != len) return PKS_CAN_E_LENGTH;
  return PKS_CAN_OK;
}

int pks_can_encode_control(const pks_can_control_t* m, pks_can_frame_t* f) {
  if (!m || !f) return PKS_CAN_E_ARG;
  if (m->command >= PKS_CAN_CMD_COUNT) return PKS_CAN_E_FIELD;
  if (m->node > PKS_CAN_NODE_MAX) return PKS_CAN_E_ID;
  clear(f, PKS_CAN_ID_CONTROL, PKS_CAN_LEN_CONTROL);
  f->data[0] = m->command;
  f->data[1] = m->node;
  put_u16(f->data + 2, m->seq);
  /* bytes 4..5 reserved, zero */
  put_u16(f->data + 6, frame_crc16(f->id, f->len, f->data));
  return PKS_CAN_OK;
}

int pks_can_decode_control(const pks_can_frame_t* f, pks_can_control_t* m) {
  uint8_t node;
  int rc = precheck(f, PKS_CAN_KIND_CONTROL, PKS_CAN_LEN_CONTROL, &node);
  if (rc != PKS_CAN_OK) return rc;
  if (!m) return PKS_CAN_E_ARG;
  if (get_u16(f->data + 6) != frame_crc16(f->id, f->len, f->data)) return PKS_CAN_E_CHECK;
  if (f->data[0] >= PKS_CAN_CMD_COUNT || f->data[1] > PKS_CAN_NODE_MAX || f->data[4] != 0 ||
      f->data[5] != 0)
    return PKS_CAN_E_FIELD;
  m->command = f->data[0];
  m->node = f->data[1];
  m->seq = get_u16(f->data + 2);
  return PKS_CAN_OK;
}

int pks_can_encode_velocity(const pks_can_velocity_t* m, pks_can_frame_t* f) {
  if (!m || !f) return PKS_CAN_E_ARG;
  if (!node_ok(m->node)) return PKS_CAN_E_ID;
  clear(f, PKS_CAN_ID_VELOCITY_BASE + m->node, PKS_CAN_LEN_VELOCITY);
  put_u32(f->data, from_i32(m->velocity));
  put_u16(f->data + 4, m->seq);
  put_u16(f->data + 6, frame_crc16(f->id, f->len, f->data));
  return PKS_CAN_OK;
}

int pks_can_decode_velocity(const pks_can_frame_t* f, pks_can_velocity_t* m) {
  uint8_t node;
  int rc = precheck(f, PKS_CAN_KIND_VELOCITY, PKS_CAN_LEN_VELOCITY, &node);
  if (rc != PKS_CAN_OK) return rc;
  if (!m) return PKS_CAN_E_ARG;
  if (get_u16(f->data + 6) != frame_crc16(f->id, f->len, f->data)) return PKS_CAN_E_CHECK;
  m->node = node;
  m->velocity = to_i32(get_u32(f->data));
  m->seq = get_u16(f->data + 4);
  return PKS_CAN_OK;
}

int pks_can_encode_state(const pks_can_state_t* m, pks_can_frame_t* f) {
  if (!m || !f) return PKS_CAN_E_ARG;
  if (!node_ok(m->node)) return PKS_CAN_E_ID;
  if (m->state >= PKS_CAN_DRIVE_STATE_COUNT || m->counter > 15u) return PKS_CAN_E_FIELD;
  clear(f, PKS_CAN_ID_STATE_BASE + m->node, PKS_CAN_LEN_STATE);
  put_u32(f->data, from_i32(m->position));
  put_u16(f->data + 4, from_i16(m->velocity));
  f->data[6] = (uint8_t)(m->state | (uint8_t)(m->counter << 4));
  f->data[7] = frame_crc8(f->id, f->len, f->data);
  return PKS_CAN_OK;
}

int pks_can_decode_state(const pks_can_frame_t* f, pks_can_state_t* m) {
  uint8_t node;
  int rc = precheck(f, PKS_CAN_KIND_STATE, PKS_CAN_LEN_STATE, &node);
  if (rc != PKS_CAN_OK) return rc;
  if (!m) return PKS_CAN_E_ARG;
  if (f->data[7] != frame_crc8(f->id, f->len, f->data)) return PKS_CAN_E_CHECK;
  if ((f->data[6] & 0x0Fu) >= PKS_CAN_DRIVE_STATE_COUNT) return PKS_CAN_E_FIELD;
  m->node = node;
  m->position = to_i32(get_u32(f->data));
  m->velocity = to_i16(get_u16(f->data + 4));
  m->state = (uint8_t)(f->data[6] & 0x0Fu);
  m->counter = (uint8_t)(f->data[6] >> 4);
  return PKS_CAN_OK;
}

int pks_can_encode_heartbeat(const pks_can_heartbeat_t* m, pks_can_frame_t* f) {
  if (!m || !f) return PKS_CAN_E_ARG;
  if (!node_ok(m->node)) return PKS_CAN_E_ID;
  clear(f, PKS_CAN_ID_HEARTBEAT_BASE + m->node, PKS_CAN_LEN_HEARTBEAT);
  f->data[0] = m->nmt;
  return PKS_CAN_OK;
}

int pks_can_decode_heartbeat(const pks_can_frame_t* f, pks_can_heartbeat_t* m) {
  uint8_t node;
  int rc = precheck(f, PKS_CAN_KIND_HEARTBEAT, PKS_CAN_LEN_HEARTBEAT, &node);
  if (rc != PKS_CAN_OK) return rc;
  if (!m) return PKS_CAN_E_ARG;
  m->node = node;
  m->nmt = f->data[0];
  return PKS_CAN_OK;
}

void pks_can_seq_reset(pks_can_seq_rx_t* s) {
  s->last = 0;
  s->valid = 0;
  s->reserved = 0;
}

/* delta = seq - last modulo 2^bits; half_range = 2^(bits-1). */
static int serial_check(pks_can_seq_rx_t* s, uint16_t seq, uint32_t delta, uint32_t half_range,
                        uint32_t* lost) {
  if (lost) *lost = 0;
  if (!s->valid) {
    s->valid = 1;
    s->last = seq;
    return PKS_CAN_SEQ_FIRST;
  }
  if (delta == 0) return PKS_CAN_SEQ_REPEAT;
  if (delta >= half_range) return PKS_CAN_SEQ_OLD;
  s->last = seq;
  if (delta == 1) return PKS_CAN_SEQ_NEXT;
  if (lost) *lost = delta - 1u;
  return PKS_CAN_SEQ_GAP;
}

int pks_can_seq_check(pks_can_seq_rx_t* s, uint16_t seq, uint32_t* lost) {
  const uint32_t delta = (uint32_t)(uint16_t)(seq - s->last);
  return serial_check(s, seq, delta, 0x8000u, lost);
}

int pks_can_counter4_check(pks_can_seq_rx_t* s, uint8_t counter, uint32_t* lost) {
  const uint32_t delta = (uint32_t)((counter - s->last) & 0x0F);
  return serial_check(s, (uint16_t)(counter & 0x0Fu), delta, 8u, lost);
}

void pks_can_scale_default(pks_can_scale_t* s) {
  s->command_velocity_rad_s = PKS_CAN_DEFAULT_COMMAND_VELOCITY_SCALE;
  s->position_rad = PKS_CAN_DEFAULT_POSITION_SCALE;
  s->state_velocity_rad_s = PKS_CAN_DEFAULT_STATE_VELOCITY_SCALE;
}

/* x > 0 and finite (x - x is 0 only for finite x; NaN fails every comparison). */
static int positive_finite(double x) { return x > 0.0 && x - x == 0.0; }

int pks_can_scale_valid(const pks_can_scale_t* s) {
  return s && positive_finite(s->command_velocity_rad_s) && positive_finite(s->position_rad) &&
         positive_finite(s->state_velocity_rad_s);
}

static int to_counts(double value, double scale, double lo, double hi, double* out) {
  *out = 0.0;
  if (!positive_finite(scale) || value != value) return PKS_CAN_E_ARG;
  const double c = value / scale;
  /* Saturated only when the nearest integer is outside the range: a value that rounds onto
   * the limit (32767 * 1e-3 / 1e-3 = 32767.000000000004) is exact. */
  if (c >= hi + 0.5) {
    *out = hi;
    return 1;
  }
  if (c <= lo - 0.5) {
    *out = lo;
    return 1;
  }
  /* Round half away from zero; the truncating cast is exact inside the range. */
  const double r = c >= 0.0 ? c + 0.5 : c - 0.5;
  double t = (double)(int64_t)r;
  if (t > hi) t = hi;
  if (t < lo) t = lo;
  *out = t;
  return 0;
}

int pks_can_to_counts32(double value, double scale, int32_t* out) {
  double c;
  const int rc = to_counts(value, scale, -2147483648.0, 2147483647.0, &c);
  *out = (int32_t)c;
  return rc;
}

int pks_can_to_counts16(double value, double scale, int16_t* out) {
  double c;
  const int rc = to_counts(value, scale, -32768.0, 32767.0, &c);
  *out = (int16_t)c;
  return rc;
}
