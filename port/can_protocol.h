/* SPDX-License-Identifier: MIT */
/* can_protocol.h: predikcs' CAN protocol between the controller and the joint drives, as pure
 * encode/decode functions. The byte layout is docs/can-protocol.md; port/predikcs.dbc describes
 * the same frames for CAN tools.
 *
 * In the spirit of CiA 402 velocity mode on classic CAN 2.0 (11-bit identifiers, 8 bytes):
 *   0x010          CONTROL    controller -> drives  enable / disable / quick stop / fault reset
 *   0x180 + node   STATE      drive -> controller   position, velocity, drive state
 *   0x200 + node   VELOCITY   controller -> drive   target velocity (one frame per joint)
 *   0x700 + node   HEARTBEAT  every node            NMT state (CANopen heartbeat, 1 byte)
 * Command frames (CONTROL, VELOCITY) carry a 16-bit sequence counter and a CRC-16 over their
 * identifier, length and payload, so that a drive detects loss, repetition and corruption.
 * STATE frames carry a 4-bit counter and a CRC-8.
 *
 * Every function is pure (no globals, no OS, no allocation), O(1): at most 11 bytes through a
 * bitwise CRC. Decoders never read past frame->len nor past 8 bytes, and accept any input.
 * C99 and C++. */
#ifndef PKS_CAN_PROTOCOL_H
#define PKS_CAN_PROTOCOL_H

#include <stdint.h>

#include "pks_port.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Identifiers ------------------------------------------------------------------------ */

#define PKS_CAN_ID_CONTROL 0x010u
#define PKS_CAN_ID_STATE_BASE 0x180u
#define PKS_CAN_ID_VELOCITY_BASE 0x200u
#define PKS_CAN_ID_HEARTBEAT_BASE 0x700u
#define PKS_CAN_FUNCTION_MASK 0x780u /* the function code: identifier without the node */
#define PKS_CAN_NODE_MASK 0x07Fu
#define PKS_CAN_NODE_MIN 1u
#define PKS_CAN_NODE_MAX 127u
#define PKS_CAN_NODE_ALL 0u /* CONTROL's target: every drive */

/* Payload lengths (exact: any other length is rejected). */
#define PKS_CAN_LEN_CONTROL 8u
#define PKS_CAN_LEN_VELOCITY 8u
#define PKS_CAN_LEN_STATE 8u
#define PKS_CAN_LEN_HEARTBEAT 1u

/* Default node numbers: the controller 0x01, joint j's drive 0x11 + j. */
#define PKS_CAN_DEFAULT_CONTROLLER_NODE 0x01u
#define PKS_CAN_DEFAULT_FIRST_DRIVE_NODE 0x11u

typedef enum pks_can_kind_t {
  PKS_CAN_KIND_UNKNOWN = 0, /* not part of the protocol (or an extended/RTR/error frame) */
  PKS_CAN_KIND_CONTROL = 1,
  PKS_CAN_KIND_STATE = 2,
  PKS_CAN_KIND_VELOCITY = 3,
  PKS_CAN_KIND_HEARTBEAT = 4
} pks_can_kind_t;

/* Which message an identifier carries, from the identifier and flags alone (no length or CRC
 * check: the decoders do those). *node (may be NULL) gets the node, 0 for CONTROL. Node 0 is
 * not valid for STATE, VELOCITY and HEARTBEAT: those identifiers are UNKNOWN. */
pks_can_kind_t pks_can_classify(uint32_t id, uint8_t flags, uint8_t* node);

/* ---- Return codes ----------------------------------------------------------------------- */

#define PKS_CAN_OK 0
#define PKS_CAN_E_ID (-1)     /* identifier is not this message, or node out of 1..127 */
#define PKS_CAN_E_FORMAT (-2) /* extended, remote or error frame where a data frame is needed */
#define PKS_CAN_E_LENGTH (-3) /* payload length is not the message's */
#define PKS_CAN_E_CHECK (-4)  /* CRC mismatch */
#define PKS_CAN_E_FIELD (-5)  /* a field out of range (reserved bits, unknown command/state) */
#define PKS_CAN_E_ARG (-6)    /* NULL pointer or a value that cannot be encoded */

/* A short constant name for a return code ("ok", "bad length", ...). Never NULL. */
const char* pks_can_status_str(int code);

/* ---- Messages (raw integer fields; scaling below) --------------------------------------- */

/* CONTROL commands, after CiA 402's controlword transitions. */
typedef enum pks_can_command_t {
  PKS_CAN_CMD_DISABLE = 0,     /* power stage off: velocity 0 at once */
  PKS_CAN_CMD_ENABLE = 1,      /* operation enabled: follow VELOCITY frames */
  PKS_CAN_CMD_QUICK_STOP = 2,  /* ramp to rest, ignore VELOCITY until ENABLE */
  PKS_CAN_CMD_FAULT_RESET = 3  /* leave FAULT for DISABLED */
} pks_can_command_t;
#define PKS_CAN_CMD_COUNT 4u

/* Drive states reported in STATE (4 bits). */
typedef enum pks_can_drive_state_t {
  PKS_CAN_DRIVE_DISABLED = 0,   /* not following commands (power-up, DISABLE) */
  PKS_CAN_DRIVE_ENABLED = 1,    /* following VELOCITY frames */
  PKS_CAN_DRIVE_QUICK_STOP = 2, /* commanded quick stop: ramping to rest or at rest */
  PKS_CAN_DRIVE_WATCHDOG = 3,   /* no valid VELOCITY within the drive's watchdog: stopped by
                                   itself; needs ENABLE */
  PKS_CAN_DRIVE_CHECK_STOP = 4, /* a frame for this drive failed its check: stopping until the
                                   next valid VELOCITY frame */
  PKS_CAN_DRIVE_FAULT = 5       /* internal fault: needs FAULT_RESET then ENABLE */
} pks_can_drive_state_t;
#define PKS_CAN_DRIVE_STATE_COUNT 6u

/* CANopen NMT states in HEARTBEAT. */
#define PKS_CAN_NMT_BOOTUP 0x00u
#define PKS_CAN_NMT_STOPPED 0x04u
#define PKS_CAN_NMT_OPERATIONAL 0x05u
#define PKS_CAN_NMT_PRE_OPERATIONAL 0x7Fu

typedef struct pks_can_control_t {
  uint8_t command; /* pks_can_command_t */
  uint8_t node;    /* target drive, PKS_CAN_NODE_ALL for every drive */
  uint16_t seq;    /* the controller's CONTROL sequence counter */
} pks_can_control_t;

typedef struct pks_can_velocity_t {
  uint8_t node;     /* the drive, 1..127 */
  int32_t velocity; /* target velocity, counts of pks_can_scale_t.command_velocity */
  uint16_t seq;     /* the controller's cycle counter (one value per cycle, every joint) */
} pks_can_velocity_t;

typedef struct pks_can_state_t {
  uint8_t node;      /* the drive, 1..127 */
  int32_t position;  /* counts of pks_can_scale_t.position */
  int16_t velocity;  /* counts of pks_can_scale_t.state_velocity */
  uint8_t state;     /* pks_can_drive_state_t */
  uint8_t counter;   /* 0..15, +1 per STATE frame of this drive */
} pks_can_state_t;

typedef struct pks_can_heartbeat_t {
  uint8_t node; /* 1..127 */
  uint8_t nmt;  /* PKS_CAN_NMT_* (any value is carried) */
} pks_can_heartbeat_t;

/* Encoders fill *frame completely (unused data bytes zero, timestamp 0). They return
 * PKS_CAN_OK, PKS_CAN_E_ID for a node out of range, PKS_CAN_E_FIELD for an unknown command or
 * state or a counter above 15, PKS_CAN_E_ARG for NULL. */
int pks_can_encode_control(const pks_can_control_t* m, pks_can_frame_t* frame);
int pks_can_encode_velocity(const pks_can_velocity_t* m, pks_can_frame_t* frame);
int pks_can_encode_state(const pks_can_state_t* m, pks_can_frame_t* frame);
int pks_can_encode_heartbeat(const pks_can_heartbeat_t* m, pks_can_frame_t* frame);

/* Decoders check, in this order: identifier (E_ID), frame format (E_FORMAT: extended, RTR,
 * error; an FD frame of the exact length is accepted), length (E_LENGTH), CRC (E_CHECK),
 * fields (E_FIELD). *m is written only on PKS_CAN_OK. */
int pks_can_decode_control(const pks_can_frame_t* frame, pks_can_control_t* m);
int pks_can_decode_velocity(const pks_can_frame_t* frame, pks_can_velocity_t* m);
int pks_can_decode_state(const pks_can_frame_t* frame, pks_can_state_t* m);
int pks_can_decode_heartbeat(const pks_can_frame_t* frame, pks_can_heartbeat_t* m);

/* ---- Integrity -------------------------------------------------------------------------- */

/* CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, xorout 0; "123456789" ->
 * 0x29B1) and CRC-8/AUTOSAR (poly 0x2F, init 0xFF, xorout 0xFF; "123456789" -> 0xDF). Both
 * detect every error of up to 3 bits in their frames (tested exhaustively); SAE-J1850's CRC-8
 * (0x1D) does not at STATE's 88 bits. Cost: 8 shift steps per byte. */
uint16_t pks_can_crc16(const uint8_t* bytes, uint32_t n);
uint8_t pks_can_crc8(const uint8_t* bytes, uint32_t n);

/* ---- Sequence tracking (receiver side) -------------------------------------------------- */

/* Serial-number arithmetic on the 16-bit counter (RFC 1982): a counter 1..32767 ahead of the
 * last accepted one is new (gaps are losses), 0 ahead is a repetition, further is old (a
 * replay or a reordering). The first counter after reset is accepted as is. */
typedef struct pks_can_seq_rx_t {
  uint16_t last;
  uint8_t valid; /* 0 after reset: the next counter is accepted */
  uint8_t reserved;
} pks_can_seq_rx_t;

#define PKS_CAN_SEQ_FIRST 0   /* accepted, first after reset */
#define PKS_CAN_SEQ_NEXT 1    /* accepted, the expected counter */
#define PKS_CAN_SEQ_GAP 2     /* accepted, *lost counters were skipped */
#define PKS_CAN_SEQ_REPEAT (-1) /* rejected: the same counter again */
#define PKS_CAN_SEQ_OLD (-2)    /* rejected: behind the last accepted counter */

void pks_can_seq_reset(pks_can_seq_rx_t* s);
/* Classifies `seq`; on acceptance (>= 0) it becomes the last one. *lost (may be NULL) gets the
 * number of skipped counters (0 unless GAP). */
int pks_can_seq_check(pks_can_seq_rx_t* s, uint16_t seq, uint32_t* lost);
/* The same for STATE's 4-bit counter: 1..7 ahead is new, 0 a repetition, 8..15 old. */
int pks_can_counter4_check(pks_can_seq_rx_t* s, uint8_t counter, uint32_t* lost);

/* ---- Scaling ---------------------------------------------------------------------------- */

/* The value of one count of each integer field. Configurable per installation (both ends
 * must agree); defaults: 1e-6 rad/s, 1e-6 rad, 1e-3 rad/s. */
typedef struct pks_can_scale_t {
  double command_velocity_rad_s; /* VELOCITY.velocity */
  double position_rad;           /* STATE.position */
  double state_velocity_rad_s;   /* STATE.velocity */
} pks_can_scale_t;

#define PKS_CAN_DEFAULT_COMMAND_VELOCITY_SCALE 1e-6
#define PKS_CAN_DEFAULT_POSITION_SCALE 1e-6
#define PKS_CAN_DEFAULT_STATE_VELOCITY_SCALE 1e-3

void pks_can_scale_default(pks_can_scale_t* s);
/* 1 when every scale is finite and > 0. */
int pks_can_scale_valid(const pks_can_scale_t* s);

/* value / scale rounded to the nearest integer (halves away from zero), saturated to the
 * type's range. Returns 0 when within range, 1 when saturated, PKS_CAN_E_ARG (and *out = 0) for
 * a NaN value or an invalid scale. */
int pks_can_to_counts32(double value, double scale, int32_t* out);
int pks_can_to_counts16(double value, double scale, int16_t* out);

#ifdef __cplusplus
}
#endif

#endif /* PKS_CAN_PROTOCOL_H */
