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
    has_spare_ = false;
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

  // Standard normal by Box-Muller, caching the second value: two uniforms, one log, one
  // sqrt and one sin/cos pair per two normals; no rejection loop, so the cost is bounded.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log stays finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    double sn, cs;
    math::sincos(6.28318530717958647692 * u2, &sn, &cs);
    spare_ = r * sn;
    has_spare_ = true;
    return r * cs;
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
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace pks
