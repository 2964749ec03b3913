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

  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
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
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t* x) {
    std::uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t s_[4] = {0, 0, 0, 0};
};

}  // namespace pks
