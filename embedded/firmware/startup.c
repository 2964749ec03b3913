/* SPDX-License-Identifier: MIT */
/* Start-up code for the MPS2 AN500 (Cortex-M7) under qemu: vector table, FPU enable, .data and
 * .bss set-up, stack painting (for the measured stack depth), then main(). newlib's crt0 is not
 * used: rdimon's has no vector table for these boards. */
#include <stdint.h>

#include "firmware.h"
#include "semihost.h"

extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[];
extern uint32_t _sstack[], _estack[];
extern void (*__init_array_start[])(void);
extern void (*__init_array_end[])(void);

int main(void);
void Reset_Handler(void);
void Fault_Handler(void);

/* Any fault ends the run with exit code 3, so that a crash fails the test instead of hanging
 * qemu. */
void Fault_Handler(void) {
  static const char msg[] = "FAULT: the firmware took an exception\n";
  semihost_write(msg, sizeof msg - 1);
  semihost_exit(3);
}

__attribute__((section(".isr_vector"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)_estack, /* initial stack pointer */
    Reset_Handler, Fault_Handler /* NMI */, Fault_Handler /* HardFault */,
    Fault_Handler /* MemManage */, Fault_Handler /* BusFault */, Fault_Handler /* UsageFault */,
    0, 0, 0, 0, Fault_Handler /* SVCall */, Fault_Handler /* DebugMon */, 0,
    Fault_Handler /* PendSV */, Fault_Handler /* SysTick */,
};

/* Fills [_sstack, below) with the paint pattern; `below` is rounded down to a word. */
void fw_stack_paint(uintptr_t below) {
  for (uint32_t* p = _sstack; (uintptr_t)p < (below & ~(uintptr_t)3); ++p)  /* bound: stack words */
    *p = FW_STACK_PAINT;
}

uintptr_t fw_stack_size(void) { return (uintptr_t)_estack - (uintptr_t)_sstack; }

__attribute__((noreturn, used)) static void reset_c(void) {
  for (uint32_t *s = _sidata, *d = _sdata; d < _edata;) *d++ = *s++;  /* bound: .data words */
  for (uint32_t* d = _sbss; d < _ebss;) *d++ = 0;                       /* bound: .bss words */
  fw_stack_paint(fw_sp() - 64u);
  for (void (**f)(void) = __init_array_start; f < __init_array_end; ++f) (*f)();  /* bound: ctors */
  semihost_exit(main());
}

/* The FPU (CP10, CP11 full access in CPACR) must be on before the first floating-point
 * instruction, so this runs before any C code. */
__attribute__((naked, noreturn)) void Reset_Handler(void) {
  __asm__ volatile(
      "ldr r0, =0xE000ED88\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b reset_c\n");
}
