/* SPDX-License-Identifier: MIT */
/* pks_socketcan.h: the Linux port. Fills a pks_can_port_t (pks_port.h) from a SocketCAN raw
 * socket and CLOCK_MONOTONIC.
 *
 * - The socket is non-blocking: can_rx returns PKS_PORT_EMPTY when nothing is pending, can_tx
 *   returns PKS_PORT_TX_FULL when the kernel's queue is full (ENOBUFS/EAGAIN); neither waits.
 * - Receive filters are set in the kernel (CAN_RAW_FILTER), so unrelated traffic never wakes
 *   the process. Error frames are subscribed (CAN_RAW_ERR_FILTER) and come out of can_rx as
 *   error events (PKS_CAN_FLAG_ERROR) with the kernel's CAN_ERR_* classes mapped onto
 *   PKS_CAN_ERR_* bits: bus-off, error-passive, warning, restarted, protocol, ...
 * - Every received frame carries the kernel's receive timestamp (SO_TIMESTAMPNS), moved onto
 *   the CLOCK_MONOTONIC time base of now_ns, so the age of feedback counts the time it waited
 *   in the socket queue.
 * - Frames the kernel dropped because the socket's receive queue was full are counted
 *   (SO_RXQ_OVFL) in dropped_rx.
 * - Nothing allocates after open: rx and tx work in the struct's own buffers.
 *
 * Thread-safety: one thread per pks_socketcan_t. */
#ifndef PKS_SOCKETCAN_H
#define PKS_SOCKETCAN_H

#include <stdint.h>

#include "pks_port.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A kernel receive filter: a frame passes when (frame_id & mask) == (id & mask). Set
 * PKS_CAN_FLAG_EXTENDED in `flags` to match 29-bit identifiers (11-bit otherwise). */
typedef struct pks_socketcan_filter_t {
  uint32_t id;
  uint32_t mask;
  uint8_t flags;
} pks_socketcan_filter_t;

#define PKS_SOCKETCAN_MAX_FILTERS 16

/* Options for pks_socketcan_open. */
#define PKS_SOCKETCAN_FD 0x01u           /* accept and send CAN FD frames (CAN_RAW_FD_FRAMES) */
#define PKS_SOCKETCAN_RECV_OWN 0x02u     /* also receive this socket's own frames (tests) */
#define PKS_SOCKETCAN_NO_ERRORS 0x04u    /* do not subscribe error frames */

typedef struct pks_socketcan_t {
  int fd;
  int ifindex;
  unsigned options;
  uint32_t ovfl_last;     /* the kernel's cumulative drop counter, as last seen */
  uint64_t dropped_rx;    /* frames the kernel dropped for a full receive queue */
  uint64_t rx_errno;      /* recvmsg errors other than EAGAIN */
  uint64_t tx_full;       /* ENOBUFS / EAGAIN on send */
  uint64_t tx_errno;      /* other send errors */
  int last_errno;
  char name[16];
  /* recvmsg's control buffer: room for a timespec and a uint32 (aligned for cmsghdr). */
  uint64_t cmsg_buf[16];
} pks_socketcan_t;

/* Opens a raw CAN socket on interface `ifname` with up to PKS_SOCKETCAN_MAX_FILTERS filters
 * (n_filters 0: receive everything). Returns 0, or -errno (and s->fd = -1). Allocates nothing
 * in user space; may sleep (it is not for the cyclic path). */
int pks_socketcan_open(pks_socketcan_t* s, const char* ifname, const pks_socketcan_filter_t* filters,
                       int n_filters, unsigned options);

/* Closes the socket (idempotent). */
void pks_socketcan_close(pks_socketcan_t* s);

/* Fills a port table whose ctx is s. log writes to stderr (not for the cyclic path). */
void pks_socketcan_port(pks_socketcan_t* s, pks_can_port_t* port);

/* The table's entries, usable alone. */
int64_t pks_socketcan_now_ns(void* ctx);
int pks_socketcan_tx(void* ctx, const pks_can_frame_t* frame);
int pks_socketcan_rx(void* ctx, pks_can_frame_t* frame);
void pks_socketcan_log(void* ctx, int level, const char* message);

/* Waits until a frame is pending or until the monotonic time `deadline_ns` (the programs'
 * idle wait; never inside a cycle). Returns 1 when readable, 0 at the deadline, -errno. */
int pks_socketcan_wait(pks_socketcan_t* s, int64_t deadline_ns);

/* Sleeps until the monotonic time `deadline_ns` (clock_nanosleep, TIMER_ABSTIME). */
void pks_socketcan_sleep_until(int64_t deadline_ns);

/* Maps a kernel error frame (can_id with CAN_ERR_FLAG, its 8 data bytes) onto PKS_CAN_ERR_*
 * bits. Exposed for tests. */
uint32_t pks_socketcan_error_bits(uint32_t can_id, const uint8_t* data8);

#ifdef __cplusplus
}
#endif

#endif /* PKS_SOCKETCAN_H */
