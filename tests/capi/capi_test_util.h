/* SPDX-License-Identifier: MIT */
/* Helpers of the C API tests (C99, header-only): controller memory from the heap, aligned by
 * hand (the library never allocates; where its state lives is the caller's choice), a valid
 * input, and a small deterministic generator. */
#ifndef PKS_TESTS_CAPI_UTIL_H
#define PKS_TESTS_CAPI_UTIL_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "predikcs.h"

/* A block of `size` bytes at an address that is a multiple of PKS_CONTROLLER_ALIGN. */
typedef struct pks_block_t {
  void* raw;
  void* mem;
  size_t size;
} pks_block_t;

static inline int pks_block_alloc(pks_block_t* b, size_t size) {
  uintptr_t p;
  b->raw = malloc(size + PKS_CONTROLLER_ALIGN);
  if (b->raw == NULL) return -1;
  p = ((uintptr_t)b->raw + PKS_CONTROLLER_ALIGN - 1) & ~(uintptr_t)(PKS_CONTROLLER_ALIGN - 1);
  b->mem = (void*)p;
  b->size = size;
  return 0;
}

static inline void pks_block_free(pks_block_t* b) {
  free(b->raw);
  b->raw = b->mem = NULL;
}

/* The Fetch arm's test posture (tests/core uses the same): bent elbow, well-conditioned. */
static const double kPksHomeQ[PKS_MAX_DOF] = {0.0, -1.0, 0.0, 0.95, 0.0, 1.06, 0.0};

/* A valid input at time `now_s` with a fresh twist. */
static inline pks_input_t pks_input_at(const double* q, double vx, double now_s) {
  pks_input_t in;
  memset(&in, 0, sizeof(in));
  in.dof = PKS_MAX_DOF;
  memcpy(in.q_rad, q, sizeof(in.q_rad));
  in.twist_lin_m_s[0] = vx;
  in.twist_time_s = now_s;
  in.now_s = now_s;
  return in;
}

/* splitmix64: the tests' only source of randomness (seeded, printed). */
typedef struct pks_rng_t {
  uint64_t s;
} pks_rng_t;

static inline uint64_t pks_rng_u64(pks_rng_t* r) {
  uint64_t z = (r->s += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
/* Uniform in [0, 1). */
static inline double pks_rng_uniform(pks_rng_t* r) {
  return (double)(pks_rng_u64(r) >> 11) * (1.0 / 9007199254740992.0);
}
static inline double pks_rng_range(pks_rng_t* r, double lo, double hi) {
  return lo + (hi - lo) * pks_rng_uniform(r);
}
static inline int pks_rng_int(pks_rng_t* r, int n) { return (int)(pks_rng_u64(r) % (uint64_t)n); }

#endif
