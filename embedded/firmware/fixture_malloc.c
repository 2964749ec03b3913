/* SPDX-License-Identifier: MIT */
/* A firmware that allocates: embedded/check_elf_symbols.sh must refuse it (make embedded
 * checks that the checker fails here, so that a passing check means something). */
#include <stdlib.h>

#include "semihost.h"

void* _sbrk(int incr);
static char heap[256];
static int used;
/* newlib's malloc asks for memory here; a real one would check the bound. */
void* _sbrk(int incr) {
  void* p = heap + used;
  used += incr;
  return p;
}

int main(void) {
  volatile char* p = malloc(16);
  p[0] = 1;
  free((void*)p);
  return 0;
}
