// SPDX-License-Identifier: MIT
// The SocketCAN port (port/socketcan) on a real kernel's virtual CAN interface. Not a CTest test
// of its own: it needs vcan, so tests/can/run-can-kernel-tests.sh runs it where vcan exists (the
// host, or a Debian kernel under qemu) with the interface names in PKS_CAN_IFACE (an up vcan
// with MTU 72, for CAN FD) and PKS_CAN_IFACE_DOWN (a vcan that is down).
//
// Checked: frames go through unchanged, receive never blocks, kernel filters, kernel receive
// stamps on the monotonic clock, error frames mapped to the port's error classes (and a
// controller link faulting on them), an interface that is down, CAN FD, a receive queue
// overflow accounted for frame by frame, and no allocation on the cyclic path.
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include "alloc_guard.h"
#include "can_link.h"
#include "pks_socketcan.h"

#include "pks_cmocka.h"

namespace {

const char* g_iface = "vcan0";
const char* g_down = "vcan1";

pks_can_frame_t frame(std::uint32_t id, std::uint8_t len, std::uint8_t fill) {
  pks_can_frame_t f;
  std::memset(&f, 0, sizeof f);
  f.id = id;
  f.len = len;
  for (int i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(fill + i);
  return f;
}

void open_or_fail(pks_socketcan_t* s, const pks_socketcan_filter_t* flt, int n, unsigned opt,
                  const char* iface = nullptr) {
  const int rc = pks_socketcan_open(s, iface ? iface : g_iface, flt, n, opt);
  if (rc != 0) std::printf("open %s: %s\n", iface ? iface : g_iface, std::strerror(-rc));
  assert_int_equal(rc, 0);
}

// Receives one frame, waiting up to 1 s for it (a vcan delivers at once; the wait only covers
// scheduling).
int rx_wait(pks_socketcan_t* s, pks_can_frame_t* f) {
  const std::int64_t deadline = pks_socketcan_now_ns(nullptr) + 1000000000;
  for (;;) {
    const int rc = pks_socketcan_rx(s, f);
    if (rc != PKS_PORT_EMPTY) return rc;
    if (pks_socketcan_wait(s, deadline) <= 0) return PKS_PORT_EMPTY;
  }
}

// Writes a kernel error frame onto the vcan with a plain raw socket (what a CAN controller's
// driver would report).
void write_error_frame(std::uint32_t err_class, std::uint8_t d1) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  assert_true(fd >= 0);
  struct sockaddr_can a;
  std::memset(&a, 0, sizeof a);
  a.can_family = AF_CAN;
  a.can_ifindex = static_cast<int>(if_nametoindex(g_iface));
  assert_int_equal(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  struct can_frame cf;
  std::memset(&cf, 0, sizeof cf);
  cf.can_id = CAN_ERR_FLAG | err_class;
  cf.len = CAN_ERR_DLC;
  cf.data[1] = d1;
  assert_int_equal(write(fd, &cf, sizeof cf), static_cast<long>(sizeof cf));
  close(fd);
}

void test_frames_pass_unchanged_and_rx_never_blocks(void**) {
  pks_socketcan_t a, b;
  open_or_fail(&a, nullptr, 0, 0);
  open_or_fail(&b, nullptr, 0, 0);
  pks_can_frame_t f;
  assert_int_equal(pks_socketcan_rx(&b, &f), PKS_PORT_EMPTY);
  const pks_can_frame_t sent[] = {frame(0x211, 8, 1), frame(0x7FF, 0, 0), frame(0x1ABCDE01, 5, 9)};
  pks_can_frame_t ext = sent[2];
  ext.flags = PKS_CAN_FLAG_EXTENDED;
  pks_can_frame_t rtr = frame(0x123, 0, 0);
  rtr.flags = PKS_CAN_FLAG_RTR;
  const std::int64_t before = pks_socketcan_now_ns(nullptr);
  assert_int_equal(pks_socketcan_tx(&a, &sent[0]), PKS_PORT_OK);
  assert_int_equal(pks_socketcan_tx(&a, &sent[1]), PKS_PORT_OK);
  assert_int_equal(pks_socketcan_tx(&a, &ext), PKS_PORT_OK);
  assert_int_equal(pks_socketcan_tx(&a, &rtr), PKS_PORT_OK);
  for (const pks_can_frame_t& want : {sent[0], sent[1], ext, rtr}) {
    assert_int_equal(rx_wait(&b, &f), PKS_PORT_OK);
    const std::int64_t after = pks_socketcan_now_ns(nullptr);
    assert_int_equal(f.id, want.id);
    assert_int_equal(f.len, want.len);
    assert_int_equal(f.flags, want.flags);
    assert_memory_equal(f.data, want.data, want.len);
    // The kernel's stamp, moved onto CLOCK_MONOTONIC, lies between sending and reading (the
    // 1 ms covers the two clock reads of the conversion).
    assert_true(f.timestamp_ns >= before - 1000000 && f.timestamp_ns <= after + 1000000);
  }
  // A socket does not receive its own frames unless asked to.
  assert_int_equal(pks_socketcan_rx(&a, &f), PKS_PORT_EMPTY);
  assert_int_equal(pks_socketcan_rx(&b, &f), PKS_PORT_EMPTY);
  // Frames the port cannot carry are refused before the kernel sees them.
  pks_can_frame_t bad = frame(0x800, 1, 0);  // 11-bit identifier out of range
  assert_int_equal(pks_socketcan_tx(&a, &bad), PKS_PORT_E_ARG);
  bad = frame(0x100, 9, 0);  // 9 bytes on classic CAN
  assert_int_equal(pks_socketcan_tx(&a, &bad), PKS_PORT_E_ARG);
  bad = frame(0x100, 8, 0);
  bad.flags = PKS_CAN_FLAG_ERROR;
  assert_int_equal(pks_socketcan_tx(&a, &bad), PKS_PORT_E_ARG);
  pks_socketcan_close(&a);
  pks_socketcan_close(&b);
  pks_socketcan_close(&b);  // idempotent
}

void test_kernel_filters(void**) {
  pks_socketcan_t a, b;
  open_or_fail(&a, nullptr, 0, 0);
  const pks_socketcan_filter_t flt[] = {{0x180, 0x780, 0}, {0x701, 0x7FF, 0}};
  open_or_fail(&b, flt, 2, 0);
  for (std::uint32_t id : {0x181u, 0x211u, 0x123u, 0x1FFu, 0x701u, 0x702u, 0x010u}) {
    pks_can_frame_t f = frame(id, 2, 0);
    assert_int_equal(pks_socketcan_tx(&a, &f), PKS_PORT_OK);
  }
  pks_can_frame_t ext = frame(0x181, 1, 0);  // an extended frame with a matching number
  ext.flags = PKS_CAN_FLAG_EXTENDED;
  assert_int_equal(pks_socketcan_tx(&a, &ext), PKS_PORT_OK);
  pks_can_frame_t end = frame(0x182, 1, 0);
  assert_int_equal(pks_socketcan_tx(&a, &end), PKS_PORT_OK);
  pks_can_frame_t f;
  std::uint32_t got[8];
  int n = 0;
  while (n < 8 && rx_wait(&b, &f) == PKS_PORT_OK) {
    got[n++] = f.id;
    if (f.id == 0x182) break;
  }
  assert_int_equal(n, 4);
  assert_int_equal(got[0], 0x181);
  assert_int_equal(got[1], 0x1FF);
  assert_int_equal(got[2], 0x701);
  assert_int_equal(got[3], 0x182);
  pks_socketcan_close(&a);
  pks_socketcan_close(&b);
}

void test_error_frames_and_link_fault(void**) {
  const pks_socketcan_filter_t flt[] = {{0x180, 0x780, 0}};
  pks_socketcan_t b, quiet;
  open_or_fail(&b, flt, 1, 0);
  open_or_fail(&quiet, flt, 1, PKS_SOCKETCAN_NO_ERRORS);
  write_error_frame(CAN_ERR_BUSOFF, 0);
  write_error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE);
  write_error_frame(CAN_ERR_CRTL | CAN_ERR_PROT, CAN_ERR_CRTL_RX_WARNING);
  write_error_frame(CAN_ERR_RESTARTED, 0);
  pks_can_frame_t f;
  const std::uint32_t want[] = {PKS_CAN_ERR_BUS_OFF, PKS_CAN_ERR_PASSIVE,
                                PKS_CAN_ERR_WARNING | PKS_CAN_ERR_PROTOCOL, PKS_CAN_ERR_RESTARTED};
  for (std::uint32_t w : want) {
    assert_int_equal(rx_wait(&b, &f), PKS_PORT_OK);
    assert_int_equal(f.flags, PKS_CAN_FLAG_ERROR);
    assert_int_equal(f.id, w);
  }
  assert_int_equal(pks_socketcan_rx(&quiet, &f), PKS_PORT_EMPTY);  // not subscribed
  // The mapping, class by class.
  std::uint8_t d[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  assert_int_equal(pks_socketcan_error_bits(CAN_ERR_FLAG | CAN_ERR_ACK, d), PKS_CAN_ERR_NO_ACK);
  assert_int_equal(pks_socketcan_error_bits(CAN_ERR_FLAG | CAN_ERR_TX_TIMEOUT, d), PKS_CAN_ERR_TX_TIMEOUT);
  assert_int_equal(pks_socketcan_error_bits(CAN_ERR_FLAG | CAN_ERR_LOSTARB, d), PKS_CAN_ERR_LOST_ARB);
  assert_int_equal(pks_socketcan_error_bits(CAN_ERR_FLAG | CAN_ERR_TRX, d), PKS_CAN_ERR_TRANSCEIVER);
  assert_int_equal(pks_socketcan_error_bits(CAN_ERR_FLAG | CAN_ERR_BUSERROR, d), PKS_CAN_ERR_BUS_ERROR);
  d[1] = CAN_ERR_CRTL_RX_OVERFLOW;
  assert_int_equal(pks_socketcan_error_bits(CAN_ERR_FLAG | CAN_ERR_CRTL, d), PKS_CAN_ERR_OVERFLOW);
  d[1] = CAN_ERR_CRTL_RX_PASSIVE;
  assert_int_equal(pks_socketcan_error_bits(CAN_ERR_FLAG | CAN_ERR_CRTL, d), PKS_CAN_ERR_PASSIVE);
  d[1] = 0x40;  // CAN_ERR_CRTL_ACTIVE
  assert_int_equal(pks_socketcan_error_bits(CAN_ERR_FLAG | CAN_ERR_CRTL, d), PKS_CAN_ERR_ACTIVE);

  // The controller's link on the real port: an error-passive report from the kernel is a
  // fault, and the next cycle commands rest.
  pks_can_port_t port;
  pks_socketcan_port(&b, &port);
  pks_can_link_config_t cfg;
  pks_can_link_config_default(&cfg, 7);
  pks_can_link_t link;
  assert_int_equal(pks_can_link_init(&link, &cfg, &port, 0), PKS_CAN_LINK_OK);
  write_error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE);
  const std::int64_t deadline = pks_socketcan_now_ns(nullptr) + 1000000000;
  while (link.count.error_events == 0 && pks_socketcan_wait(&b, deadline) > 0) pks_can_link_poll(&link);
  assert_true(link.fault & PKS_CAN_FAULT_ERROR_PASSIVE);
  const double qd[7] = {1, 1, 1, 1, 1, 1, 1};
  assert_int_equal(pks_can_link_send_velocity(&link, qd), PKS_CAN_LINK_FAULTED);
  write_error_frame(CAN_ERR_BUSOFF, 0);
  const std::int64_t deadline2 = pks_socketcan_now_ns(nullptr) + 1000000000;
  while (link.count.bus_off == 0 && pks_socketcan_wait(&b, deadline2) > 0) pks_can_link_poll(&link);
  assert_true(link.fault & PKS_CAN_FAULT_BUS_OFF);
  assert_int_equal(link.bus_state, PKS_CAN_BUS_OFF);
  pks_socketcan_close(&b);
  pks_socketcan_close(&quiet);
}

void test_interface_down(void**) {
  pks_socketcan_t s;
  open_or_fail(&s, nullptr, 0, 0, g_down);
  pks_can_frame_t f = frame(0x211, 8, 0);
  assert_int_equal(pks_socketcan_tx(&s, &f), PKS_PORT_E_DOWN);
  assert_int_equal(s.last_errno, ENETDOWN);
  pks_socketcan_close(&s);
  pks_socketcan_t none;
  assert_int_equal(pks_socketcan_open(&none, "pksnosuch0", nullptr, 0, 0), -ENODEV);
  assert_int_equal(none.fd, -1);
}

void test_can_fd(void**) {
  pks_socketcan_t a, b, classic;
  open_or_fail(&a, nullptr, 0, PKS_SOCKETCAN_FD);
  open_or_fail(&b, nullptr, 0, PKS_SOCKETCAN_FD);
  open_or_fail(&classic, nullptr, 0, 0);
  pks_can_frame_t f = frame(0x220, 64, 3);
  f.flags = PKS_CAN_FLAG_FD | PKS_CAN_FLAG_BRS;
  assert_int_equal(pks_socketcan_tx(&classic, &f), PKS_PORT_E_ARG);  // not opened for FD
  assert_int_equal(pks_socketcan_tx(&a, &f), PKS_PORT_OK);
  pks_can_frame_t g;
  assert_int_equal(rx_wait(&b, &g), PKS_PORT_OK);
  assert_int_equal(g.len, 64);
  assert_int_equal(g.flags, PKS_CAN_FLAG_FD | PKS_CAN_FLAG_BRS);
  assert_memory_equal(g.data, f.data, 64);
  assert_int_equal(pks_socketcan_rx(&classic, &g), PKS_PORT_EMPTY);  // FD frames not for it
  f.len = 13;  // not an FD length
  assert_int_equal(pks_socketcan_tx(&a, &f), PKS_PORT_E_ARG);
  pks_socketcan_close(&a);
  pks_socketcan_close(&b);
  pks_socketcan_close(&classic);
}

// A burst far beyond the receiver's queue: every frame the sender got out is either received or
// counted by the kernel as dropped (SO_RXQ_OVFL); the sender never blocks (a full transmit
// queue is PKS_PORT_TX_FULL).
void test_overflow_accounted(void**) {
  pks_socketcan_t a, b;
  open_or_fail(&a, nullptr, 0, 0);
  open_or_fail(&b, nullptr, 0, 0);
  const int burst = 20000;
  int sent = 0, full = 0;
  for (int i = 0; i < burst; ++i) {
    pks_can_frame_t f = frame(0x300, 8, static_cast<std::uint8_t>(i));
    const int rc = pks_socketcan_tx(&a, &f);
    if (rc == PKS_PORT_OK) ++sent;
    else if (rc == PKS_PORT_TX_FULL) ++full;
    else fail();
  }
  pks_can_frame_t f;
  long received = 0;
  while (pks_socketcan_rx(&b, &f) == PKS_PORT_OK) ++received;
  // One more frame carries the kernel's final drop count.
  pks_can_frame_t last = frame(0x301, 1, 0);
  while (pks_socketcan_tx(&a, &last) == PKS_PORT_TX_FULL) pks_socketcan_sleep_until(pks_socketcan_now_ns(nullptr) + 1000000);
  assert_int_equal(rx_wait(&b, &f), PKS_PORT_OK);
  assert_int_equal(f.id, 0x301);
  std::printf("burst %d: sent %d, queue full %d, received %ld, dropped by the kernel %llu\n", burst,
              sent, full, received, static_cast<unsigned long long>(b.dropped_rx));
  assert_int_equal(sent + full, burst);
  assert_true(b.dropped_rx > 0);  // the burst did overflow the receiver
  assert_int_equal(received + static_cast<long>(b.dropped_rx), sent);
  assert_int_equal(a.tx_full, static_cast<std::uint64_t>(full));
  pks_socketcan_close(&a);
  pks_socketcan_close(&b);
}

void test_cyclic_path_does_not_allocate(void**) {
  static pks_socketcan_t a, b;
  open_or_fail(&a, nullptr, 0, 0);
  open_or_fail(&b, nullptr, 0, 0);
  pks_can_port_t pa, pb;
  pks_socketcan_port(&a, &pa);
  pks_socketcan_port(&b, &pb);
  pks_can_link_config_t cfg;
  pks_can_link_config_default(&cfg, 7);
  static pks_can_link_t link;
  assert_int_equal(pks_can_link_init(&link, &cfg, &pb, 0), PKS_CAN_LINK_OK);
  const double qd[7] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  pks_alloc_guard_arm();
  for (int cycle = 0; cycle < 2000; ++cycle) {
    for (int j = 0; j < 7; ++j) {
      pks_can_state_t m{cfg.node[j], cycle, 0, PKS_CAN_DRIVE_ENABLED, static_cast<std::uint8_t>(cycle & 15)};
      pks_can_frame_t f;
      pks_can_encode_state(&m, &f);
      pa.can_tx(pa.ctx, &f);
    }
    pks_can_link_poll(&link);
    double q[7];
    pks_can_link_feedback(&link, pb.now_ns(pb.ctx), q, nullptr, nullptr);
    pks_can_link_send_velocity(&link, qd);
    pks_can_frame_t f;
    while (pa.can_rx(pa.ctx, &f) == PKS_PORT_OK) {
    }
  }
  const std::size_t allocs = pks_alloc_guard_disarm();
  assert_int_equal(allocs, 0);
  std::printf("2000 cycles: %llu STATE frames taken, %llu frames sent\n",
              static_cast<unsigned long long>(link.count.rx_state),
              static_cast<unsigned long long>(link.count.tx_frames));
  assert_true(link.count.rx_state > 0);
  pks_socketcan_close(&a);
  pks_socketcan_close(&b);
}

}  // namespace

int main() {
  if (const char* e = std::getenv("PKS_CAN_IFACE")) g_iface = e;
  if (const char* e = std::getenv("PKS_CAN_IFACE_DOWN")) g_down = e;
  std::printf("interfaces: %s (up), %s (down)\n", g_iface, g_down);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_frames_pass_unchanged_and_rx_never_blocks),
      cmocka_unit_test(test_kernel_filters),
      cmocka_unit_test(test_error_frames_and_link_fault),
      cmocka_unit_test(test_interface_down),
      cmocka_unit_test(test_can_fd),
      cmocka_unit_test(test_overflow_accounted),
      cmocka_unit_test(test_cyclic_path_does_not_allocate),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
