/* SPDX-License-Identifier: MIT */
/* pks_port.h: the port table, the only way predikcs' firmware-side code reaches the outside
 * world (a monotonic clock, a CAN controller, a log). Modelled on libcanard's now/tx/rx vtable:
 * the code that uses it includes no OS header, and a test replaces any entry to inject faults
 * (a clock that jumps, a CAN controller that goes bus-off, a full transmit queue).
 *
 * C99 and C++. Self-contained: it needs only <stdint.h>. Every type, macro and function here
 * carries the pks_ / PKS_ prefix.
 *
 * Implementations: port/socketcan (Linux SocketCAN raw sockets, CLOCK_MONOTONIC). A port for a
 * microcontroller fills the same table from its CAN peripheral driver and a hardware timer. */
#ifndef PKS_PORT_H
#define PKS_PORT_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- CAN frames ------------------------------------------------------------------------- */

#define PKS_CAN_MAX_DATA 64u    /* CAN FD payload; classic CAN uses at most 8 */
#define PKS_CAN_CLASSIC_DATA 8u

/* pks_can_frame_t.flags */
#define PKS_CAN_FLAG_EXTENDED 0x01u /* 29-bit identifier (otherwise 11-bit) */
#define PKS_CAN_FLAG_FD 0x02u       /* CAN FD frame (len may be 12..64) */
#define PKS_CAN_FLAG_BRS 0x04u      /* CAN FD bit-rate switch */
#define PKS_CAN_FLAG_RTR 0x08u      /* classic remote request (no data) */
#define PKS_CAN_FLAG_ERROR 0x10u    /* not a frame on the wire: an error event of the controller
                                       or the bus; id holds PKS_CAN_ERR_* bits */

/* Error classes carried in an error event's id. Port-neutral: the SocketCAN port maps the
 * kernel's CAN_ERR_* error frames onto these, a microcontroller port its status register. */
#define PKS_CAN_ERR_BUS_OFF 0x0001u     /* transmit error counter > 255: the node is off the bus */
#define PKS_CAN_ERR_PASSIVE 0x0002u     /* rx or tx error counter >= 128: error-passive */
#define PKS_CAN_ERR_WARNING 0x0004u     /* rx or tx error counter >= 96 */
#define PKS_CAN_ERR_ACTIVE 0x0008u      /* back to error-active */
#define PKS_CAN_ERR_RESTARTED 0x0010u   /* the controller restarted after bus-off */
#define PKS_CAN_ERR_PROTOCOL 0x0020u    /* bit, stuff, form or CRC violation seen on the bus */
#define PKS_CAN_ERR_NO_ACK 0x0040u      /* a transmitted frame was not acknowledged */
#define PKS_CAN_ERR_TX_TIMEOUT 0x0080u  /* the controller could not transmit in time */
#define PKS_CAN_ERR_OVERFLOW 0x0100u    /* the controller's rx or tx buffer overflowed */
#define PKS_CAN_ERR_LOST_ARB 0x0200u    /* arbitration lost */
#define PKS_CAN_ERR_TRANSCEIVER 0x0400u /* transceiver fault (wiring) */
#define PKS_CAN_ERR_BUS_ERROR 0x0800u   /* generic bus error */

/* One frame, or one error event (PKS_CAN_FLAG_ERROR). Plain data, copied by value. */
typedef struct pks_can_frame_t {
  uint32_t id;          /* 11-bit or 29-bit identifier; PKS_CAN_ERR_* bits for an error event */
  uint8_t len;          /* payload bytes: 0..8 classic, 0..64 FD */
  uint8_t flags;        /* PKS_CAN_FLAG_* */
  uint8_t reserved[2];  /* zero */
  int64_t timestamp_ns; /* receive: when the frame arrived, on the now_ns clock (the SocketCAN
                           port uses the kernel's receive stamp); 0 when unknown. Ignored on
                           transmit. */
  uint8_t data[PKS_CAN_MAX_DATA];
} pks_can_frame_t;

/* ---- Return codes of the table's functions ---------------------------------------------- */

#define PKS_PORT_OK 0        /* done: frame sent, or one frame received */
#define PKS_PORT_EMPTY 1     /* can_rx: nothing pending (never blocks) */
#define PKS_PORT_TX_FULL 2   /* can_tx: transmit queue full, the frame was NOT sent; retrying
                                later is the caller's choice (never blocks) */
#define PKS_PORT_E_IO (-1)   /* the controller or OS reported an error */
#define PKS_PORT_E_ARG (-2)  /* the frame is not valid for this port (length, flags) */
#define PKS_PORT_E_DOWN (-3) /* the interface is down or bus-off: nothing can be sent */

/* Log levels for pks_can_port_t.log. */
#define PKS_LOG_ERROR 0
#define PKS_LOG_WARNING 1
#define PKS_LOG_INFO 2
#define PKS_LOG_DEBUG 3

/* The port table. Every entry receives `ctx`. Its first two members have the order and types
 * of predikcs.h's pks_port_t (the library's clock), so one clock function serves both:
 * `pks_port_t clock = {io.now_ns, io.ctx};`. This header does not include predikcs.h.
 * Thread-safety: none of these is called from more than one thread at a time by predikcs; an
 * implementation may assume that. Real-time contract: no entry blocks, sleeps or allocates;
 * each costs O(1) (one frame). */
typedef struct pks_can_port_t {
  /* Monotonic time in ns: never goes backwards, arbitrary origin. Required. */
  int64_t (*now_ns)(void* ctx);
  void* ctx;
  /* Queues one frame for transmission. Returns PKS_PORT_OK, PKS_PORT_TX_FULL or an error.
   * Required for senders. */
  int (*can_tx)(void* ctx, const pks_can_frame_t* frame);
  /* Takes one pending frame or error event into *frame. Returns PKS_PORT_OK, PKS_PORT_EMPTY or
   * an error. Required for receivers. */
  int (*can_rx)(void* ctx, pks_can_frame_t* frame);
  /* A diagnostic line (no newline). Optional (NULL: nothing is logged). Must not block for
   * long; a real-time port may drop lines. */
  void (*log)(void* ctx, int level, const char* message);
} pks_can_port_t;

#ifdef __cplusplus
}
#endif

#endif /* PKS_PORT_H */
