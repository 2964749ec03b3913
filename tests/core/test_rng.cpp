// SPDX-License-Identifier: MIT
// The generator: reproducible streams, and normal() is a faithful standard normal (each draw is
// the normal quantile of its uniform to 1.2e-9 relative, checked by a Newton step on erfc; and
// the sample moments match).
#include <cmath>
#include <cstdio>

#include "pks/rng.hpp"

#include "pks_cmocka.h"

static void test_reproducible(void** s) {
  (void)s;
  pks::Rng a(42), b(42), c(43);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.normal(), y = b.normal(), z = c.normal();
    assert_true(x == y);
    differ += x != z;
  }
  assert_true(differ > 990);
}

static void test_normal_accuracy(void** s) {
  (void)s;
  // Invert the draw: Phi(x) must give back the uniform the generator used. Reproduce the
  // uniform from a twin generator.
  pks::Rng g(7), twin(7);
  double worst = 0.0;
  for (int i = 0; i < 1000000; ++i) {
    const double x = g.normal();
    const double u = (static_cast<double>(twin.next_u64() >> 11) + 0.5) * 0x1.0p-53;
    // One Newton step toward the exact quantile: dx = (Phi(x) - u) / pdf(x), with the tail
    // probability taken on the small side so that it keeps its digits.
    const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * 3.14159265358979323846);
    const double tail = 0.5 * std::erfc(std::fabs(x) / std::sqrt(2.0));  // P(X > |x|)
    const double small_u = u < 0.5 ? u : 1.0 - u;
    const double dx = (tail - small_u) / pdf;  // sign irrelevant: we bound |dx|
    worst = std::fmax(worst, std::fabs(dx) / std::fmax(std::fabs(x), 1e-300));
  }
  std::printf("normal(): worst relative quantile error %.3g over 1e6 draws\n", worst);
  assert_true(worst < 1.2e-9);
  // Moments.
  pks::Rng m(9);
  double s1 = 0, s2 = 0, s4 = 0;
  const int n = 2000000;
  for (int i = 0; i < n; ++i) {
    const double x = m.normal();
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
  }
  s1 /= n; s2 /= n; s4 /= n;
  std::printf("mean %.4f, variance %.4f, 4th moment %.4f\n", s1, s2, s4);
  assert_true(std::fabs(s1) < 0.005 && std::fabs(s2 - 1.0) < 0.005 && std::fabs(s4 - 3.0) < 0.03);
}

// RngJump leaves the state that n next_u64() calls leave, bit for bit, for every n the rollout
// lanes use (6 steps x 1 .. 24) and a few others, from many states; and it is what the scalar
// stream would draw next.
static void test_jump(void** s) {
  (void)s;
  static pks::RngJump jump;  // 32 KiB: not on the test's stack
  const int ns[] = {0, 1, 2, 5, 6, 17, 64, 90, 144, 1000};
  int checked = 0;
  for (int n : ns) {
    jump.build(n);
    pks::Rng seeds(1234 + n);
    for (int t = 0; t < 200; ++t) {
      pks::Rng a(seeds.next_u64()), b = a;
      for (int i = 0; i < n; ++i) a.next_u64();
      jump.apply(&b);
      assert_true(a.same_state(b));
      assert_true(a.next_u64() == b.next_u64());
      ++checked;
    }
  }
  for (int steps = 1; steps <= 24; ++steps) {
    jump.build(6 * steps);
    pks::Rng a(99 + steps), b = a;
    for (int i = 0; i < 6 * steps; ++i) a.next_u64();
    jump.apply(&b);
    assert_true(a.same_state(b));
    ++checked;
  }
  assert_int_equal(checked, 10 * 200 + 24);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_reproducible),
      cmocka_unit_test(test_jump),
      cmocka_unit_test(test_normal_accuracy),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
