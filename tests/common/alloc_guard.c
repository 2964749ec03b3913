// SPDX-License-Identifier: MIT
#include "alloc_guard.h"

#include <stdio.h>

/* glibc's real allocator entry points. */
extern void* __libc_malloc(size_t);
extern void* __libc_calloc(size_t, size_t);
extern void* __libc_realloc(void*, size_t);
extern void __libc_free(void*);

static volatile int g_armed;
static volatile size_t g_count;

static void note(const char* what, size_t n) {
  if (g_armed) {
    g_count++;
    /* fprintf may allocate; disarm around it so the report itself is not counted forever. */
    g_armed = 0;
    fprintf(stderr, "alloc_guard: %s(%zu) while armed\n", what, n);
    g_armed = 1;
  }
}

void* malloc(size_t n) { note("malloc", n); return __libc_malloc(n); }
void* calloc(size_t a, size_t b) { note("calloc", a * b); return __libc_calloc(a, b); }
void* realloc(void* p, size_t n) { note("realloc", n); return __libc_realloc(p, n); }
void free(void* p) { if (p) note("free", 0); __libc_free(p); }

void pks_alloc_guard_arm(void) { g_count = 0; g_armed = 1; }
size_t pks_alloc_guard_disarm(void) { g_armed = 0; return g_count; }
