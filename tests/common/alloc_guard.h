/* SPDX-License-Identifier: MIT */
/* Runtime half of the no-allocation rule: a test binary that links alloc_guard.c replaces
 * malloc/calloc/realloc/free (and, in C++, operator new/delete forward to malloc), and counts
 * every allocation made while the guard is armed. Not usable under ASan, which owns malloc:
 * tests that link it carry the CTest label no-asan. */
#ifndef PKS_TESTS_ALLOC_GUARD_H
#define PKS_TESTS_ALLOC_GUARD_H
#include <stddef.h>
#ifdef __cplusplus
extern "C" {
#endif
void pks_alloc_guard_arm(void);
/* Disarms and returns how many allocations happened while armed. */
size_t pks_alloc_guard_disarm(void);
#ifdef __cplusplus
}
#endif
#endif
