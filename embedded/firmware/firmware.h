/* SPDX-License-Identifier: MIT */
/* What the firmware's start-up code offers the test program: stack painting (the test program's
 * hooks measure the high-water mark of each call against FW_STACK_PAINT). */
#ifndef PKS_FW_FIRMWARE_H
#define PKS_FW_FIRMWARE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FW_STACK_PAINT 0xA5C3E1F0

void fw_stack_paint(uintptr_t below);
uintptr_t fw_stack_size(void);

static inline uintptr_t fw_sp(void) {
  uintptr_t sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

#ifdef __cplusplus
}
#endif

#endif
