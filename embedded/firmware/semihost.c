/* SPDX-License-Identifier: MIT */
/* Arm semihosting calls: r0 = operation, r1 = parameter block, `bkpt 0xab` on M-profile. */
#include "semihost.h"

#include <stdint.h>

enum {
  kSysOpen = 0x01,
  kSysWrite = 0x05,
  kSysExitExtended = 0x20,
  kAdpStoppedApplicationExit = 0x20026,
  kOpenModeW = 4, /* "w" */
};

static int32_t semihost_call(int32_t op, const void* arg) {
  register int32_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void semihost_write(const char* s, size_t n) {
  /* The handle is opened on first use; the firmware runs one thread and no interrupt writes. */
  static int32_t handle = -1;
  if (handle < 0) {
    const uint32_t open_args[3] = {(uint32_t)(uintptr_t)":tt", kOpenModeW, 3};
    handle = semihost_call(kSysOpen, open_args);
  }
  const uint32_t write_args[3] = {(uint32_t)handle, (uint32_t)(uintptr_t)s, (uint32_t)n};
  (void)semihost_call(kSysWrite, write_args);
}

void semihost_exit(int code) {
  const uint32_t args[2] = {kAdpStoppedApplicationExit, (uint32_t)code};
  (void)semihost_call(kSysExitExtended, args);
  for (;;) {
  }
}
