// SPDX-License-Identifier: MIT
// The test firmware: runs the closed-loop scenario (embedded/scenario) on the Cortex-M7 and
// prints its lines through semihosting, plus '#' lines of what only the target can measure:
// the stack depth of every bracketed library call (stack painting) and the memory in use.
// Every bracketed call is surrounded by marker functions that the qemu plugin
// (embedded/qemu/icount.c) uses to count the instructions of the call.
#include <cstddef>
#include <cstdint>

#include "firmware.h"
#include "pks/controller.hpp"
#include "predikcs.h"
#include "scenario.hpp"
#include "semihost.h"

using pks_scenario::Call;

// The controller's memory: the only RAM the library needs besides stack.
alignas(PKS_CONTROLLER_ALIGN) static unsigned char g_controller[PKS_CONTROLLER_SIZE_MCU];

extern "C" {
// Markers for the instruction counter: one instruction each (bx lr), never inlined or merged.
// fw_mark_begin is mark 0; fw_mark_end_<call> is mark 1 + call (the order of pks_scenario::Call).
#define FW_MARK(name) \
  __attribute__((noipa, used)) void name(void) { __asm__ volatile("" ::: "memory"); }
FW_MARK(fw_mark_begin)
FW_MARK(fw_mark_end_config)
FW_MARK(fw_mark_end_init)
FW_MARK(fw_mark_end_goals)
FW_MARK(fw_mark_end_fk)
FW_MARK(fw_mark_end_step)
FW_MARK(fw_mark_end_fast)
FW_MARK(fw_mark_end_unit)
FW_MARK(fw_mark_end_diag)
FW_MARK(fw_mark_end_step_sns)
FW_MARK(fw_mark_end_fast_sns)
FW_MARK(fw_mark_end_unit_sns)
#undef FW_MARK
}

namespace {

constexpr int kCalls = static_cast<int>(Call::kCount);
}  // namespace
extern "C" {
// End marker of each call kind, indexed by pks_scenario::Call (read by fw_end).
extern void (*const fw_end_marks[kCalls])(void);
__attribute__((used)) void (*const fw_end_marks[kCalls])(void) = {
    fw_mark_end_config, fw_mark_end_init, fw_mark_end_goals, fw_mark_end_fk,
    fw_mark_end_step,   fw_mark_end_fast, fw_mark_end_unit,  fw_mark_end_diag,
    fw_mark_end_step_sns, fw_mark_end_fast_sns, fw_mark_end_unit_sns};
}
namespace {

struct Measure {
  std::uintptr_t max_depth[kCalls] = {};
  std::uint32_t calls[kCalls] = {};
};
Measure g_measure;

void emit(void*, const char* text, std::size_t n) { semihost_write(text, n); }

void put(const char* s) {
  std::size_t n = 0;
  while (s[n] != '\0') ++n;  // bound: the string
  semihost_write(s, n);
}
void put_u(std::uint64_t v) {
  char t[21];
  int k = 20;
  t[k] = '\0';
  do {  // bound: 20 digits
    t[--k] = static_cast<char>('0' + static_cast<int>(v % 10u));
    v /= 10u;
  } while (v != 0u);
  put(t + k);
}

}  // namespace

#define FW_STR2(x) #x
#define FW_STR(x) FW_STR2(x)

extern "C" {
// Written by the two hooks below, read by fw_end_c.
__attribute__((used)) std::uintptr_t g_sp_at_call;  // the caller's SP: the call's frames start there
__attribute__((used)) std::uintptr_t g_low_water;    // lowest stack word written by the call

// Hooks::begin, in assembly so that it uses no stack of its own: paints the whole stack below
// the caller's stack pointer, remembers that pointer, then tail-calls the begin marker (which
// returns to the caller). Everything the library call writes below it is then its own.
__attribute__((naked)) void fw_begin(void*, Call) {
  __asm__ volatile(
      "mov r2, sp\n"
      "ldr r3, =g_sp_at_call\n"
      "str r2, [r3]\n"
      "ldr r3, =_sstack\n"
      "ldr r1, =" FW_STR(FW_STACK_PAINT) "\n"
      "1: cmp r3, r2\n"  // bound: the stack's words below sp
      "bhs 2f\n"
      "str r1, [r3], #4\n"
      "b 1b\n"
      "2: b fw_mark_begin\n");
}

// Hooks::end, in assembly up to the measurement: the end marker first (for the instruction
// counter: the call ends here), then the stack's low-water mark, both without touching the
// stack; then the C part (which may use the stack freely).
__attribute__((naked)) void fw_end(void*, Call) {
  __asm__ volatile(
      "mov r12, lr\n"
      "ldr r3, =fw_end_marks\n"
      "ldr r3, [r3, r1, lsl #2]\n"
      "blx r3\n"  // the marker is `bx lr`: clobbers nothing but lr
      "ldr r3, =_sstack\n"
      "ldr r2, =_estack\n"
      "ldr r0, =" FW_STR(FW_STACK_PAINT) "\n"
      "1: cmp r3, r2\n"  // bound: the stack's words
      "bhs 2f\n"
      "ldr lr, [r3]\n"
      "cmp lr, r0\n"
      "bne 2f\n"
      "add r3, r3, #4\n"
      "b 1b\n"
      "2: ldr r0, =g_low_water\n"
      "str r3, [r0]\n"
      "mov lr, r12\n"
      "b fw_end_c\n");
}

__attribute__((used)) void fw_end_c(void*, int i) {
  const std::uintptr_t depth = g_sp_at_call > g_low_water ? g_sp_at_call - g_low_water : 0u;
  if (depth > g_measure.max_depth[i]) g_measure.max_depth[i] = depth;
  ++g_measure.calls[i];
}
}

int main(void) {
  pks_scenario::Settings s;
  const pks_scenario::Hooks h = {nullptr, emit, fw_begin, fw_end};
  const int fails = pks_scenario::run(s, h, g_controller, sizeof g_controller);

  // Platform facts (not compared with the host).
  for (int i = 0; i < kCalls; ++i) {  // bound: kCalls
    if (g_measure.calls[i] == 0) continue;
    put("# stack ");
    put_u(static_cast<std::uint64_t>(i));
    put(" ");
    put(pks_scenario::call_name(static_cast<Call>(i)));
    put(" max_bytes ");
    put_u(g_measure.max_depth[i]);
    put(" calls ");
    put_u(g_measure.calls[i]);
    put("\n");
  }
  put("# stack_reserved_bytes ");
  put_u(fw_stack_size());
  put("\n# controller_memory_bytes ");
  put_u(sizeof g_controller);
  put("\n# sizeof_core_controller_mcu ");
  put_u(sizeof(pks::Controller<pks::ProfileMcu>));
  put("\n# target cortex-m7 fpv5-d16 hard-float, qemu mps2-an500\n");
  return fails == 0 ? 0 : 1;
}
