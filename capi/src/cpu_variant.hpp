// SPDX-License-Identifier: MIT
// CPU variants of the C ABI (predikcs.h, "CPU variants"; docs/design.md).
//
// capi/src/predikcs.cpp, the core and the generated robots are compiled once per instruction
// set: the baseline build defines the public pks_* functions; each other variant (x86-64-v3,
// x86-64-v4) is compiled with -fvisibility=hidden, linked into one relocatable object whose
// symbols are all made local except its table below (capi/CMakeLists.txt), so that no inline
// function or template compiled for AVX-512 can stand in for the baseline's copy at link time.
// A controller records the variant that built it; every call on it runs that variant's code.
//
// Macros (set by capi/CMakeLists.txt):
//   PKS_VARIANT_ID      the variant this translation unit is (PKS_CPU_*); default baseline
//   PKS_VARIANT_TABLE   the name of its table (pks_variant_avx2, pks_variant_avx512)
//   PKS_DISPATCHER      1 in the baseline build that holds the other variants' tables
//   PKS_HAVE_AVX2, PKS_HAVE_AVX512   which tables the dispatcher links
#pragma once

#include <cstdint>

#include "predikcs.h"

// PKS_CPU_BASELINE's value, for the preprocessor (predikcs.h's enum is not a macro).
#define PKS_VARIANT_BASELINE 1
#ifndef PKS_VARIANT_ID
#define PKS_VARIANT_ID PKS_VARIANT_BASELINE
#endif
#ifndef PKS_DISPATCHER
#define PKS_DISPATCHER 0
#endif

// The functions of one variant that act on a controller (the others are the same code in every
// variant and run the baseline's). One member per function, typed from the header's declaration.
struct pks_variant_api_t {
  std::int32_t id;  // PKS_CPU_*
  decltype(&::pks_init) init;
  decltype(&::pks_step) step;
  decltype(&::pks_search) search;
  decltype(&::pks_reset) reset;
  decltype(&::pks_set_goals) set_goals;
  decltype(&::pks_clear_goals) clear_goals;
  decltype(&::pks_reset_belief) reset_belief;
  decltype(&::pks_get_belief) get_belief;
  decltype(&::pks_get_diagnostics) get_diagnostics;
  decltype(&::pks_get_robot_info) get_robot_info;
  decltype(&::pks_fk) fk;
  decltype(&::pks_jacobian) jacobian;
  decltype(&::pks_manipulability) manipulability;
  decltype(&::pks_set_nullspace_target) set_nullspace_target;
  decltype(&::pks_clear_nullspace_target) clear_nullspace_target;
};

extern "C" {
#if defined(PKS_HAVE_AVX2)
extern const pks_variant_api_t pks_variant_avx2;
#endif
#if defined(PKS_HAVE_AVX512)
extern const pks_variant_api_t pks_variant_avx512;
#endif
}

namespace pks_cpu {

// What this CPU and its operating system can run, from cpuid and xgetbv (the OS must save the
// AVX and AVX-512 registers, XCR0). x86-64-v3: AVX, AVX2, BMI1, BMI2, F16C, FMA, LZCNT, MOVBE
// (and v2's POPCNT, SSE4.2, ...); x86-64-v4: v3 and AVX-512 F, CD, BW, DQ, VL. O(1).
bool runs(std::int32_t variant);

// The table of a variant the baseline holds, nullptr for the baseline itself or one not held.
const pks_variant_api_t* table(std::int32_t variant);

// PKS_CPU_AUTO -> the widest variant held and runnable; an explicit variant -> itself when held
// and runnable; else -1.
std::int32_t resolve(std::int32_t requested);

}  // namespace pks_cpu
