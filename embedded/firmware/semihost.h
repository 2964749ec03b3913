/* SPDX-License-Identifier: MIT */
/* Arm semihosting (the debugger-call convention qemu implements with -semihosting): the
 * firmware's only way to the outside world, so that it needs no UART driver and no C library
 * I/O (newlib's printf would bring malloc). */
#ifndef PKS_FW_SEMIHOST_H
#define PKS_FW_SEMIHOST_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Writes n bytes to the host's stdout (SYS_WRITE on the ":tt" handle). */
void semihost_write(const char* s, size_t n);
/* Ends the emulation; qemu exits with `code` (SYS_EXIT_EXTENDED). Never returns. */
void semihost_exit(int code) __attribute__((noreturn));

#ifdef __cplusplus
}
#endif

#endif
