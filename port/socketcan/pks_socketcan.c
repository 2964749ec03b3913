/* SPDX-License-Identifier: MIT */
/* The Linux SocketCAN port (pks_socketcan.h). */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE /* ppoll */
#endif
#include "pks_socketcan.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#ifndef CAN_ERR_CRTL_ACTIVE
#define CAN_ERR_CRTL_ACTIVE 0x40 /* linux >= 5.13; older headers lack it */
#endif
#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40
#endif

static int64_t ts_ns(const struct timespec* t) {
  return (int64_t)t->tv_sec * 1000000000 + (int64_t)t->tv_nsec;
}

static int64_t clock_ns(clockid_t c) {
  struct timespec t;
  clock_gettime(c, &t);
  return ts_ns(&t);
}

int64_t pks_socketcan_now_ns(void* ctx) {
  (void)ctx;
  return clock_ns(CLOCK_MONOTONIC);
}

uint32_t pks_socketcan_error_bits(uint32_t can_id, const uint8_t* d) {
  uint32_t b = 0;
  if (can_id & CAN_ERR_TX_TIMEOUT) b |= PKS_CAN_ERR_TX_TIMEOUT;
  if (can_id & CAN_ERR_LOSTARB) b |= PKS_CAN_ERR_LOST_ARB;
  if (can_id & CAN_ERR_CRTL) {
    const uint8_t c = d[1];
    if (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) b |= PKS_CAN_ERR_OVERFLOW;
    if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) b |= PKS_CAN_ERR_WARNING;
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) b |= PKS_CAN_ERR_PASSIVE;
    if (c & CAN_ERR_CRTL_ACTIVE) b |= PKS_CAN_ERR_ACTIVE;
  }
  if (can_id & CAN_ERR_PROT) b |= PKS_CAN_ERR_PROTOCOL;
  if (can_id & CAN_ERR_TRX) b |= PKS_CAN_ERR_TRANSCEIVER;
  if (can_id & CAN_ERR_ACK) b |= PKS_CAN_ERR_NO_ACK;
  if (can_id & CAN_ERR_BUSOFF) b |= PKS_CAN_ERR_BUS_OFF;
  if (can_id & CAN_ERR_BUSERROR) b |= PKS_CAN_ERR_BUS_ERROR;
  if (can_id & CAN_ERR_RESTARTED) b |= PKS_CAN_ERR_RESTARTED;
  return b;
}

int pks_socketcan_open(pks_socketcan_t* s, const char* ifname, const pks_socketcan_filter_t* filters,
                       int n_filters, unsigned options) {
  memset(s, 0, sizeof *s);
  s->fd = -1;
  if (!ifname || strlen(ifname) >= sizeof s->name || n_filters < 0 ||
      n_filters > PKS_SOCKETCAN_MAX_FILTERS || (n_filters > 0 && !filters))
    return -EINVAL;
  strcpy(s->name, ifname);
  s->options = options;
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return -errno;
  int err = 0;
  const unsigned idx = if_nametoindex(ifname);
  if (idx == 0) err = errno ? errno : ENODEV;
  if (!err && n_filters > 0) {
    struct can_filter f[PKS_SOCKETCAN_MAX_FILTERS];
    for (int i = 0; i < n_filters; ++i) { /* bound: 16 */
      const int ext = (filters[i].flags & PKS_CAN_FLAG_EXTENDED) != 0;
      f[i].can_id = (filters[i].id & (ext ? CAN_EFF_MASK : CAN_SFF_MASK)) | (ext ? CAN_EFF_FLAG : 0);
      /* Match the frame format too, and never pass remote requests. */
      f[i].can_mask = (filters[i].mask & (ext ? CAN_EFF_MASK : CAN_SFF_MASK)) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, f, (socklen_t)(sizeof f[0] * (unsigned)n_filters)) < 0)
      err = errno;
  }
  if (!err && !(options & PKS_SOCKETCAN_NO_ERRORS)) {
    const can_err_mask_t m = CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL | CAN_ERR_PROT |
                             CAN_ERR_TRX | CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR |
                             CAN_ERR_RESTARTED;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &m, sizeof m) < 0) err = errno;
  }
  const int one = 1;
  if (!err && (options & PKS_SOCKETCAN_FD) &&
      setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one) < 0)
    err = errno;
  if (!err && (options & PKS_SOCKETCAN_RECV_OWN) &&
      setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &one, sizeof one) < 0)
    err = errno;
  if (!err && setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) < 0) err = errno;
  if (!err && setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) < 0) err = errno;
  if (!err) {
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)idx;
    if (bind(fd, (struct sockaddr*)&addr, sizeof addr) < 0) err = errno;
  }
  if (err) {
    close(fd);
    return -err;
  }
  s->fd = fd;
  s->ifindex = (int)idx;
  return 0;
}

void pks_socketcan_close(pks_socketcan_t* s) {
  if (s && s->fd >= 0) {
    close(s->fd);
    s->fd = -1;
  }
}

void pks_socketcan_log(void* ctx, int level, const char* message) {
  static const char* const names[] = {"error", "warning", "info", "debug"};
  const pks_socketcan_t* s = (const pks_socketcan_t*)ctx;
  fprintf(stderr, "[%s %s] %s\n", s ? s->name : "can", names[level & 3], message);
}

void pks_socketcan_port(pks_socketcan_t* s, pks_can_port_t* port) {
  port->ctx = s;
  port->now_ns = pks_socketcan_now_ns;
  port->can_tx = pks_socketcan_tx;
  port->can_rx = pks_socketcan_rx;
  port->log = pks_socketcan_log;
}

static int fd_len_ok(uint8_t len) {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 ||
         len == 64;
}

int pks_socketcan_tx(void* ctx, const pks_can_frame_t* f) {
  pks_socketcan_t* s = (pks_socketcan_t*)ctx;
  if (!s || !f || s->fd < 0) return PKS_PORT_E_ARG;
  const int fd_frame = (f->flags & PKS_CAN_FLAG_FD) != 0;
  const int ext = (f->flags & PKS_CAN_FLAG_EXTENDED) != 0;
  if ((f->flags & PKS_CAN_FLAG_ERROR) || (fd_frame && !(s->options & PKS_SOCKETCAN_FD)) ||
      (fd_frame ? !fd_len_ok(f->len) : f->len > CAN_MAX_DLEN) ||
      f->id > (ext ? CAN_EFF_MASK : CAN_SFF_MASK) || (fd_frame && (f->flags & PKS_CAN_FLAG_RTR)))
    return PKS_PORT_E_ARG;
  struct canfd_frame cf;
  memset(&cf, 0, sizeof cf);
  cf.can_id = f->id | (ext ? CAN_EFF_FLAG : 0u) | ((f->flags & PKS_CAN_FLAG_RTR) ? CAN_RTR_FLAG : 0u);
  cf.len = f->len;
  if (fd_frame && (f->flags & PKS_CAN_FLAG_BRS)) cf.flags = CANFD_BRS;
  memcpy(cf.data, f->data, f->len);
  const size_t size = fd_frame ? CANFD_MTU : CAN_MTU;
  const ssize_t n = send(s->fd, &cf, size, MSG_DONTWAIT);
  if (n == (ssize_t)size) return PKS_PORT_OK;
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK)) {
    s->tx_full++;
    return PKS_PORT_TX_FULL;
  }
  s->tx_errno++;
  s->last_errno = n < 0 ? errno : EIO;
  return (n < 0 && (errno == ENETDOWN || errno == ENXIO)) ? PKS_PORT_E_DOWN : PKS_PORT_E_IO;
}

int pks_socketcan_rx(void* ctx, pks_can_frame_t* f) {
  pks_socketcan_t* s = (pks_socketcan_t*)ctx;
  if (!s || !f || s->fd < 0) return PKS_PORT_E_ARG;
  struct canfd_frame cf;
  struct iovec iov;
  iov.iov_base = &cf;
  iov.iov_len = sizeof cf;
  struct msghdr msg;
  memset(&msg, 0, sizeof msg);
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = s->cmsg_buf;
  msg.msg_controllen = sizeof s->cmsg_buf;
  const ssize_t n = recvmsg(s->fd, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return PKS_PORT_EMPTY;
    s->rx_errno++;
    s->last_errno = errno;
    return errno == ENETDOWN ? PKS_PORT_E_DOWN : PKS_PORT_E_IO;
  }
  if (n != (ssize_t)CAN_MTU && n != (ssize_t)CANFD_MTU) {
    s->rx_errno++;
    s->last_errno = EPROTO;
    return PKS_PORT_E_IO;
  }
  int64_t stamp_real = 0;
  for (struct cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) { /* bound: 2 */
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMPNS) {
      struct timespec t;
      memcpy(&t, CMSG_DATA(c), sizeof t);
      stamp_real = ts_ns(&t);
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      uint32_t v;
      memcpy(&v, CMSG_DATA(c), sizeof v);
      s->dropped_rx += (uint32_t)(v - s->ovfl_last);
      s->ovfl_last = v;
    }
  }
  memset(f, 0, sizeof *f);
  /* The kernel stamps with CLOCK_REALTIME; the age it measures moves onto CLOCK_MONOTONIC. */
  if (stamp_real != 0) {
    const int64_t real_now = clock_ns(CLOCK_REALTIME);
    const int64_t mono_now = clock_ns(CLOCK_MONOTONIC);
    int64_t age = real_now - stamp_real;
    if (age < 0) age = 0;
    f->timestamp_ns = mono_now - age;
  }
  if (cf.can_id & CAN_ERR_FLAG) {
    f->flags = PKS_CAN_FLAG_ERROR;
    f->id = pks_socketcan_error_bits(cf.can_id, cf.data);
    f->len = CAN_ERR_DLC;
    memcpy(f->data, cf.data, CAN_ERR_DLC);
    return PKS_PORT_OK;
  }
  const int ext = (cf.can_id & CAN_EFF_FLAG) != 0;
  f->id = cf.can_id & (ext ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (ext) f->flags |= PKS_CAN_FLAG_EXTENDED;
  if (cf.can_id & CAN_RTR_FLAG) f->flags |= PKS_CAN_FLAG_RTR;
  uint8_t len = cf.len;
  if (n == (ssize_t)CANFD_MTU) {
    f->flags |= PKS_CAN_FLAG_FD;
    if (cf.flags & CANFD_BRS) f->flags |= PKS_CAN_FLAG_BRS;
    if (len > CANFD_MAX_DLEN) len = CANFD_MAX_DLEN;
  } else if (len > CAN_MAX_DLEN) {
    len = CAN_MAX_DLEN;
  }
  f->len = len;
  memcpy(f->data, cf.data, len);
  return PKS_PORT_OK;
}

int pks_socketcan_wait(pks_socketcan_t* s, int64_t deadline_ns) {
  int64_t left = deadline_ns - clock_ns(CLOCK_MONOTONIC);
  if (left < 0) left = 0;
  struct timespec t;
  t.tv_sec = (time_t)(left / 1000000000);
  t.tv_nsec = (long)(left % 1000000000);
  struct pollfd p;
  p.fd = s->fd;
  p.events = POLLIN;
  p.revents = 0;
  const int rc = ppoll(&p, 1, &t, NULL);
  if (rc < 0) return errno == EINTR ? 0 : -errno;
  return rc > 0 ? 1 : 0;
}

void pks_socketcan_sleep_until(int64_t deadline_ns) {
  struct timespec t;
  t.tv_sec = (time_t)(deadline_ns / 1000000000);
  t.tv_nsec = (long)(deadline_ns % 1000000000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, NULL) == EINTR) { /* bound: signals */
  }
}
