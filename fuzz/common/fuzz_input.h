/* SPDX-License-Identifier: MIT */
/* Decoding libFuzzer's bytes into values for the C API harnesses (C99, header-only). A value is
 * drawn in one of a few modes chosen by a byte: mostly inside the documented range (so that
 * the deep paths are reached), sometimes just outside it, sometimes a special value (NaN, Inf,
 * -0, huge, denormal), sometimes raw bits. Reading past the end yields zeros. */
#ifndef PKS_FUZZ_INPUT_H
#define PKS_FUZZ_INPUT_H

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct pks_fuzz_src_t {
  const uint8_t* p;
  size_t n;
} pks_fuzz_src_t;

static inline uint8_t fz_u8(pks_fuzz_src_t* s) {
  uint8_t v = 0;
  if (s->n > 0) {
    v = *s->p++;
    --s->n;
  }
  return v;
}
/* The next n bytes (fewer at the end) as a source of their own: a record of fixed size, so that
 * what one call of a program decodes never shifts the calls after it. */
static inline pks_fuzz_src_t fz_take(pks_fuzz_src_t* s, size_t n) {
  pks_fuzz_src_t r;
  r.p = s->p;
  r.n = n < s->n ? n : s->n;
  s->p += r.n;
  s->n -= r.n;
  return r;
}
static inline uint16_t fz_u16(pks_fuzz_src_t* s) {
  const uint16_t a = fz_u8(s);
  return (uint16_t)(a | (uint16_t)(fz_u8(s) << 8));
}
static inline uint64_t fz_u64(pks_fuzz_src_t* s) {
  uint64_t v = 0;
  int i;
  for (i = 0; i < 8; ++i) v |= (uint64_t)fz_u8(s) << (8 * i);
  return v;
}
static inline double fz_raw(pks_fuzz_src_t* s) {
  const uint64_t bits = fz_u64(s);
  double d;
  memcpy(&d, &bits, sizeof(d));
  return d;
}
static inline double fz_special(pks_fuzz_src_t* s) {
  static const double k[] = {0.0,      -0.0,    1.0,      -1.0, NAN,   INFINITY, -INFINITY, DBL_MAX,
                             -DBL_MAX, DBL_MIN, 4.9e-324, 1e12, -1e12, 1e300,    1e-300,    0.5};
  return k[fz_u8(s) % (sizeof(k) / sizeof(k[0]))];
}
/* A value for a field documented in [lo, hi]. */
static inline double fz_num(pks_fuzz_src_t* s, double lo, double hi) {
  const uint8_t mode = fz_u8(s);
  const double u = fz_u16(s) / 65535.0;
  if (mode < 200) return lo + (hi - lo) * u;
  if (mode < 220)
    return u < 0.5 ? lo - (1.0 + 10.0 * u) * (hi - lo + 1e-9) * 0.01
                   : hi + (1.0 + 10.0 * u) * (hi - lo + 1e-9) * 0.01;
  if (mode < 240) return fz_special(s);
  return fz_raw(s);
}
static inline int fz_int(pks_fuzz_src_t* s, int lo, int hi) {
  const uint8_t mode = fz_u8(s);
  if (mode < 230) return lo + (int)(fz_u16(s) % (unsigned)(hi - lo + 1));
  return (int)(int32_t)(uint32_t)fz_u64(s);
}

/* A failed guarantee: say which, where, and crash so that libFuzzer keeps the input. */
#define PKS_FUZZ_CHECK(cond, what)                                                              \
  do {                                                                                          \
    if (!(cond)) {                                                                              \
      fprintf(stderr, "guarantee failed at %s:%d: %s (%s)\n", __FILE__, __LINE__, what, #cond); \
      abort();                                                                                  \
    }                                                                                           \
  } while (0)

#endif
