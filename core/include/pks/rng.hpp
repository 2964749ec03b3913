// SPDX-License-Identifier: MIT
// The one source of randomness in the core: xoshiro256** (Blackman & Vigna), seeded through
// splitmix64, held by value in the controller state. No global state, no clock seeding: the
// same seed and the same sequence of calls give the same numbers on every build.
#pragma once

#include <cmath>
#include <cstdint>

#include "pks/math.hpp"


namespace pks {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0x5eed5eedULL) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (int i = 0; i < 4; ++i) s_[i] = splitmix64(&x);  // bound: 4 words
  }

  // Whether o is at the same point of the same sequence (its next draws are this one's).
  bool same_state(const Rng& o) const {
    return s_[0] == o.s_[0] && s_[1] == o.s_[1] && s_[2] == o.s_[2] && s_[3] == o.s_[3];
  }

  std::uint64_t next_u64() { return advance(s_); }

  // xoshiro256**'s step for U a 64-bit word or a vector of them (one generator per lane: the
  // rollout lanes draw their words side by side, pks/rollout_lanes.hpp): the output of state
  // s, and s advanced. The one definition of the generator.
  template <class U>
  [[gnu::always_inline]] static U advance(U* s) {
    const U result = rotl(s[1] * 5, 7) * 9;
    const U t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
  }
  // The state's four words (for RngJump and for generators in lanes).
  std::uint64_t word(int i) const { return s_[i]; }
  void set_words(const std::uint64_t* w) {
    for (int i = 0; i < 4; ++i) s_[i] = w[i];  // bound: 4 words
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n >= 1 (Lemire's multiply-shift; the bias is below 2^-32 for
  // the n this library uses, which are all under 2^16).
  int below(int n) {
    const std::uint64_t r = next_u64() >> 32;
    return static_cast<int>((r * static_cast<std::uint64_t>(n)) >> 32);
  }

  // Standard normal by inversion of the normal CDF with Acklam's rational approximation
  // (relative error below 1.2e-9 over the whole range): one uniform, a degree-5/5 rational
  // function, and a log and sqrt only in the 4.85% of draws in the tails. Bounded cost, no
  // rejection loop, no cached state; several times cheaper than Box-Muller's log + sincos.
  double normal() { return normal_from_bits(next_u64()); }

  // The normal() of one 64-bit draw. The rollout lanes (pks/rollout_lanes.hpp) take the draws
  // in the same order and compute the central branch side by side (NormalCoefficients), the
  // tails with this function.
  struct NormalCoefficients {
    static constexpr double a1 = -3.969683028665376e+01, a2 = 2.209460984245205e+02,
                            a3 = -2.759285104469687e+02, a4 = 1.383577518672690e+02,
                            a5 = -3.066479806614716e+01, a6 = 2.506628277459239e+00;
    static constexpr double b1 = -5.447609879822406e+01, b2 = 1.615858368580409e+02,
                            b3 = -1.556989798598866e+02, b4 = 6.680131188771972e+01,
                            b5 = -1.328068155288572e+01;
    static constexpr double c1 = -7.784894002430293e-03, c2 = -3.223964580411365e-01,
                            c3 = -2.400758277161838e+00, c4 = -2.549732539343734e+00,
                            c5 = 4.374664141464968e+00, c6 = 2.938163982698783e+00;
    static constexpr double d1 = 7.784695709041462e-03, d2 = 3.224671290700398e-01,
                            d3 = 2.445134137142996e+00, d4 = 3.754408661907416e+00;
    static constexpr double p_low = 0.02425;
    // The tails' rational function of t = sqrt(-2 log(min(u, 1 - u))), before the sign.
    template <class T>
    static T tail(T t) {
      return (((((c1 * t + c2) * t + c3) * t + c4) * t + c5) * t + c6) /
             ((((d1 * t + d2) * t + d3) * t + d4) * t + 1.0);
    }
    // The central branch (p_low <= u <= 1 - p_low).
    template <class T>
    static T central(T u) {
      const T q = u - 0.5;
      const T r = q * q;
      return (((((a1 * r + a2) * r + a3) * r + a4) * r + a5) * r + a6) * q /
             (((((b1 * r + b2) * r + b3) * r + b4) * r + b5) * r + 1.0);
    }
  };
  static double uniform_open(std::uint64_t bits) {
    // (0, 1) exclusive: the tails take log(u) and log(1 - u). The top word 2^53 - 1 rounds
    // to 1.0 (2^53 - 0.5 is halfway, ties to even); it becomes the largest double below 1, or
    // its normal would be inf / inf (found by tests/core/test_lanes.cpp).
    const double u = (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53;
    return u < 1.0 ? u : kBelowOne;
  }
  static constexpr double kBelowOne = 0x1.fffffffffffffp-1;
  static double normal_from_bits(std::uint64_t bits) {
    using C = NormalCoefficients;
    const double u = uniform_open(bits);
    if (u < C::p_low || u > 1.0 - C::p_low) {
      const double t = std::sqrt(-2.0 * math::log(u < C::p_low ? u : 1.0 - u));
      const double x = C::tail(t);
      return u < C::p_low ? x : -x;
    }
    return C::central(u);
  }

 private:
  template <class U>
  [[gnu::always_inline]] static U rotl(U x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t* x) {
    std::uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t s_[4] = {0, 0, 0, 0};
};

// An Rng advanced by a fixed number of words n at once: xoshiro256**'s step is linear over
// GF(2) on its 256 state bits, so n steps are one 256 x 256 bit matrix, applied here as 64
// lookups of 4 state bits each (a 32 KiB table; a lookup is the XOR of the matrix's columns
// for those bits). The result is the state n next_u64() calls would leave, bit for bit
// (tests/core/test_rng.cpp). The rollout lanes use it to find each lane's start without drawing
// the lanes before it one word at a time. Cost: build() n x 256 steps; apply() 64 lookups.
class RngJump {
 public:
  void build(int n) {
    for (int p = 0; p < 64; ++p) {  // bound: 64 nibbles
      for (int w = 0; w < 4; ++w) t_[p][0][w] = 0;  // bound: 4 words
      for (int b = 0; b < 4; ++b) {  // bound: 4 bits: the columns of the nibble's bits
        std::uint64_t s[4] = {0, 0, 0, 0};
        const int bit = 4 * p + b;
        s[bit / 64] = std::uint64_t{1} << (bit % 64);
        for (int i = 0; i < n; ++i) Rng::advance(s);  // bound: n words
        for (int w = 0; w < 4; ++w) t_[p][1 << b][w] = s[w];  // bound: 4 words
      }
      for (int v = 3; v < 16; ++v) {  // bound: 16 values: v's lowest bit's column and the rest's
        const int low = v & -v;
        if (low == v) continue;
        for (int w = 0; w < 4; ++w) t_[p][v][w] = t_[p][low][w] ^ t_[p][v ^ low][w];  // bound: 4
      }
    }
  }
  void apply(Rng* r) const {
    // The XORs in four independent sums (one per state word read), so that they overlap; a
    // sum is the four words of a state, one vector where the target has one.
    S acc[4];
    for (int w = 0; w < 4; ++w) {  // bound: 4 words
      std::uint64_t x = r->word(w);
      S a = {0, 0, 0, 0};
      for (int q = 0; q < 16; ++q, x >>= 4) {  // bound: 16 nibbles of a word
        S c;
        __builtin_memcpy(&c, t_[16 * w + q][x & 15], sizeof c);
        a ^= c;
      }
      acc[w] = a;
    }
    const S out = (acc[0] ^ acc[1]) ^ (acc[2] ^ acc[3]);
    std::uint64_t o[4];
    __builtin_memcpy(o, &out, sizeof o);
    r->set_words(o);
  }

 private:
  typedef std::uint64_t S __attribute__((vector_size(32)));  // a state's four words
  alignas(32) std::uint64_t t_[64][16][4] = {};
};

}  // namespace pks
