// SPDX-License-Identifier: MIT
// pks_reward_parse: the reward weights file (docs/tuning.md, "The weights file") read from a
// caller's buffer into a pks_reward_t. No allocation, no libc I/O, no locale, every loop bounded
// by the text's length; the output is written only when the whole text is valid.
//
// Numbers are converted exactly (correctly rounded, as strtod would) when their digits form an
// integer mantissa of at most 15 digits whose power of ten (the written exponent less the digits
// after the point) is within +-22: one exact integer and one exact power of ten, one IEEE
// division or multiplication (e.g. 1.5e-21 is 15e-22: exact; 1.5e-22 is 15e-23: not). Longer numbers are accepted with a few ulp of
// error; pks-tune writes 4 significant digits, so its files always take the exact path.
#include <cstddef>
#include <cstdint>

#include "predikcs.h"

namespace {

constexpr size_t kTextMax = PKS_REWARD_TEXT_MAX;
constexpr size_t kTokenMax = 64;
constexpr int kKeys = 5;
// The keys, in pks_reward_t order of meaning; the last one is optional (default 0).
constexpr const char* kKeyName[kKeys] = {"distance", "manipulability", "joint_limit",
                                         "limit_zone", "acceleration"};
constexpr bool kKeyRequired[kKeys] = {true, true, true, true, false};

constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                               1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                               1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

struct Token {
  const char* p;
  size_t n;
};

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

bool equals(const Token& t, const char* s) {
  size_t i = 0;
  for (; i < t.n; ++i)  // bound: token length
    if (s[i] == '\0' || s[i] != t.p[i]) return false;
  return s[i] == '\0';
}

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

bool equals_nocase(const char* p, size_t n, const char* s) {
  size_t i = 0;
  for (; i < n; ++i)  // bound: n
    if (s[i] == '\0' || lower(p[i]) != s[i]) return false;
  return s[i] == '\0';
}

// A decimal number: [+-] digits [. digits] [e [+-] digits], or [+-] nan|inf|infinity.
pks_status_t parse_number(const Token& t, double* out) {
  size_t i = 0;
  bool neg = false;
  if (i < t.n && (t.p[i] == '+' || t.p[i] == '-')) {
    neg = t.p[i] == '-';
    ++i;
  }
  if (equals_nocase(t.p + i, t.n - i, "nan") || equals_nocase(t.p + i, t.n - i, "inf") ||
      equals_nocase(t.p + i, t.n - i, "infinity"))
    return PKS_ERR_NOT_FINITE;
  std::uint64_t mant = 0;
  int sig = 0;      // significant digits kept in mant (at most 19)
  long exp10 = 0;   // decimal exponent of mant
  int digits = 0;   // digits seen in the mantissa
  for (; i < t.n && t.p[i] >= '0' && t.p[i] <= '9'; ++i) {  // bound: token length
    ++digits;
    if (sig < 19) {
      if (mant != 0 || t.p[i] != '0') {
        mant = mant * 10u + static_cast<std::uint64_t>(t.p[i] - '0');
        ++sig;
      }
    } else {
      ++exp10;  // a digit beyond the kept ones: the value's magnitude grows
    }
  }
  if (i < t.n && t.p[i] == '.') {
    ++i;
    for (; i < t.n && t.p[i] >= '0' && t.p[i] <= '9'; ++i) {  // bound: token length
      ++digits;
      if (sig < 19) {
        if (mant != 0 || t.p[i] != '0') {
          mant = mant * 10u + static_cast<std::uint64_t>(t.p[i] - '0');
          ++sig;
        }
        --exp10;
      }
    }
  }
  if (digits == 0) return PKS_ERR_TEXT_FORMAT;
  if (i < t.n && (t.p[i] == 'e' || t.p[i] == 'E')) {
    ++i;
    bool eneg = false;
    if (i < t.n && (t.p[i] == '+' || t.p[i] == '-')) {
      eneg = t.p[i] == '-';
      ++i;
    }
    long e = 0;
    int edigits = 0;
    for (; i < t.n && t.p[i] >= '0' && t.p[i] <= '9'; ++i) {  // bound: token length
      ++edigits;
      if (e < 100000) e = e * 10 + static_cast<long>(t.p[i] - '0');
    }
    if (edigits == 0) return PKS_ERR_TEXT_FORMAT;
    exp10 += eneg ? -e : e;
  }
  if (i != t.n) return PKS_ERR_TEXT_FORMAT;
  double v = 0.0;
  if (mant != 0) {
    if (exp10 > 400) return PKS_ERR_OUT_OF_RANGE;  // >= 1e400: beyond every range
    if (exp10 < -400) {
      v = 0.0;  // below 1e-381: zero
    } else if (mant <= (std::uint64_t{1} << 53) && exp10 >= -22 && exp10 <= 22) {
      const double m = static_cast<double>(mant);  // exact
      v = exp10 >= 0 ? m * kPow10[exp10] : m / kPow10[-exp10];  // one rounding
    } else {
      v = static_cast<double>(mant);
      long e = exp10;
      for (int k = 0; k < 40 && e > 0; ++k) {  // bound: |exp10| <= 400 in steps of up to 22
        const long s = e > 22 ? 22 : e;
        v *= kPow10[s];
        e -= s;
      }
      for (int k = 0; k < 40 && e < 0; ++k) {  // bound: as above
        const long s = -e > 22 ? 22 : -e;
        v /= kPow10[s];
        e += s;
      }
    }
  }
  *out = neg ? -v : v;
  return PKS_OK;
}

// Splits one line (comment removed) into at most 3 tokens; *count = 3 means "more than 2".
pks_status_t split(const char* p, size_t n, Token tok[3], int* count) {
  *count = 0;
  size_t i = 0;
  while (i < n) {  // bound: n, i grows every iteration
    if (is_blank(p[i])) {
      ++i;
      continue;
    }
    const size_t s = i;
    while (i < n && !is_blank(p[i])) ++i;  // bound: n
    if (i - s > kTokenMax) return PKS_ERR_TEXT_FORMAT;
    if (*count < 3) tok[*count] = Token{p + s, i - s};
    if (*count < 3) ++*count;
  }
  return PKS_OK;
}

bool value_in_range(int key, double v) {
  if (key == 3) return v >= 0.0 && v <= 10.0;  // limit_zone, rad
  return v >= -1e6 && v <= 1e6;
}

}  // namespace

extern "C" pks_status_t pks_reward_parse(const char* text, size_t len, pks_reward_t* out) {
  if (text == nullptr || out == nullptr) return PKS_ERR_NULL;
  if (len > kTextMax) return PKS_ERR_SIZE;
  double val[kKeys] = {0.0, 0.0, 0.0, 0.0, 0.0};
  bool seen[kKeys] = {false, false, false, false, false};
  bool header = false;
  size_t pos = 0;
  while (pos < len) {  // bound: len, pos grows by at least one per line
    size_t end = pos;
    while (end < len && text[end] != '\n') ++end;  // bound: len
    size_t stop = pos;  // the comment starts at '#'
    while (stop < end && text[stop] != '#') ++stop;  // bound: the line
    for (size_t i = pos; i < end; ++i) {  // bound: the line; no control character but blanks
      const unsigned char c = static_cast<unsigned char>(text[i]);
      if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) return PKS_ERR_TEXT_FORMAT;
    }
    Token tok[3];
    int count = 0;
    const pks_status_t st = split(text + pos, stop - pos, tok, &count);
    if (st != PKS_OK) return st;
    pos = end + 1;
    if (count == 0) continue;
    if (count != 2) return PKS_ERR_TEXT_FORMAT;
    if (!header) {
      if (!equals(tok[0], "pks-reward") || !equals(tok[1], "1")) return PKS_ERR_TEXT_FORMAT;
      header = true;
      continue;
    }
    int key = -1;
    for (int k = 0; k < kKeys; ++k)  // bound: kKeys
      if (equals(tok[0], kKeyName[k])) key = k;
    if (key < 0 || seen[key]) return PKS_ERR_TEXT_KEY;
    double v = 0.0;
    const pks_status_t ns = parse_number(tok[1], &v);
    if (ns != PKS_OK) return ns;
    if (!value_in_range(key, v)) return PKS_ERR_OUT_OF_RANGE;
    val[key] = v;
    seen[key] = true;
  }
  if (!header) return PKS_ERR_TEXT_FORMAT;
  for (int k = 0; k < kKeys; ++k)  // bound: kKeys
    if (kKeyRequired[k] && !seen[k]) return PKS_ERR_TEXT_MISSING;
  out->distance = val[0];
  out->manipulability = val[1];
  out->joint_limit = val[2];
  out->limit_zone_rad = val[3];
  out->acceleration = val[4];
  return PKS_OK;
}
