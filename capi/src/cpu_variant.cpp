// SPDX-License-Identifier: MIT
// CPU detection and the choice of a variant (cpu_variant.hpp). Compiled in the baseline build
// only: the other variants never choose.
#include "cpu_variant.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <cpuid.h>  // the compiler's own header (no OS, no library)
#define PKS_CPU_X86 1
#else
#define PKS_CPU_X86 0
#endif

namespace pks_cpu {
namespace {

#if PKS_CPU_X86
struct Regs {
  unsigned a, b, c, d;
};
Regs cpuid(unsigned leaf, unsigned sub) {
  Regs r = {0, 0, 0, 0};
  // (GCC's cpuid.h returns unsigned, clang's int)
  if (static_cast<unsigned>(__get_cpuid_max(leaf & 0x80000000u, nullptr)) < leaf) return r;
  __cpuid_count(leaf, sub, r.a, r.b, r.c, r.d);
  return r;
}
bool bit(unsigned reg, int b) { return ((reg >> b) & 1u) != 0; }

// XCR0: which register states the operating system saves on a context switch.
std::uint64_t xcr0() {
  unsigned lo = 0, hi = 0;
  __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
  return (static_cast<std::uint64_t>(hi) << 32) | lo;
}

bool runs_v3() {
  const Regs l1 = cpuid(1, 0);
  const Regs l7 = cpuid(7, 0);
  const Regs e1 = cpuid(0x80000001u, 0);
  const bool v2 = bit(l1.c, 0) && bit(l1.c, 9) && bit(l1.c, 13) && bit(l1.c, 19) &&
                  bit(l1.c, 20) && bit(l1.c, 23) && bit(e1.c, 0);  // SSE3 .. POPCNT, LAHF
  if (!v2 || !bit(l1.c, 27)) return false;                         // OSXSAVE: xgetbv exists
  if ((xcr0() & 0x6u) != 0x6u) return false;                       // SSE and AVX state saved
  return bit(l1.c, 28) && bit(l1.c, 12) && bit(l1.c, 29) && bit(l1.c, 22) &&  // AVX FMA F16C MOVBE
         bit(l7.b, 5) && bit(l7.b, 3) && bit(l7.b, 8) && bit(e1.c, 5);      // AVX2 BMI1 BMI2 LZCNT
}
bool runs_v4() {
  if (!runs_v3()) return false;
  if ((xcr0() & 0xe0u) != 0xe0u) return false;  // opmask, ZMM_Hi256, Hi16_ZMM state saved
  const Regs l7 = cpuid(7, 0);
  return bit(l7.b, 16) && bit(l7.b, 17) && bit(l7.b, 28) && bit(l7.b, 30) &&
         bit(l7.b, 31);  // AVX-512 F DQ CD BW VL
}
#endif

}  // namespace

const pks_variant_api_t* table(std::int32_t variant) {
#if defined(PKS_HAVE_AVX2)
  if (variant == PKS_CPU_AVX2) return &pks_variant_avx2;
#endif
#if defined(PKS_HAVE_AVX512)
  if (variant == PKS_CPU_AVX512) return &pks_variant_avx512;
#endif
  (void)variant;
  return nullptr;
}

bool runs(std::int32_t variant) {
  switch (variant) {
    case PKS_CPU_BASELINE:
      return true;
#if PKS_CPU_X86
    case PKS_CPU_AVX2:
      return table(variant) != nullptr && runs_v3();
    case PKS_CPU_AVX512:
      return table(variant) != nullptr && runs_v4();
#endif
    default:
      return false;
  }
}

std::int32_t resolve(std::int32_t requested) {
  if (requested == PKS_CPU_AUTO) {
    if (runs(PKS_CPU_AVX512)) return PKS_CPU_AVX512;
    if (runs(PKS_CPU_AVX2)) return PKS_CPU_AVX2;
    return PKS_CPU_BASELINE;
  }
  return runs(requested) ? requested : -1;
}

}  // namespace pks_cpu

extern "C" {

int32_t pks_cpu_variant_supported(pks_cpu_variant_t v) {
  return v == PKS_CPU_AUTO || pks_cpu::runs(v) ? 1 : 0;
}

pks_cpu_variant_t pks_cpu_variant_auto(void) { return pks_cpu::resolve(PKS_CPU_AUTO); }

const char* pks_cpu_variant_name(pks_cpu_variant_t v) {
  switch (v) {
    case PKS_CPU_AUTO:
      return "auto";
    case PKS_CPU_BASELINE:
      return "baseline";
    case PKS_CPU_AVX2:
      return "avx2";
    case PKS_CPU_AVX512:
      return "avx512";
    default:
      return nullptr;
  }
}

}  // extern "C"
