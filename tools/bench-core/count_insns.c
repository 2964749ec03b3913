// SPDX-License-Identifier: MIT
// pks-count-insns: counts the instructions a program executes between its first two SIGUSR1,
// per instruction address, by single-stepping it under ptrace (docs/benchmarks.md, "Instructions
// per arm"). For machines without hardware counters (VMs, where perf has only software events);
// exact and deterministic, and slow: ~45,000 instructions per second in this workplace's VM.
//
//   pks-count-insns OUT.txt PROGRAM [ARGS...]
//
// The program runs at full speed until it raises SIGUSR1 (which it should ignore: SIG_IGN
// still reaches a tracer), is single-stepped until the next SIGUSR1, then runs on to its end;
// its other signals are passed through. Prints "instructions N" and writes OUT.txt: one line
// "ADDRESS COUNT" (hex, decimal) per distinct instruction address in the region. Linux, x86-64
// or AArch64. Exit status: the program's, or 1 if the region never started or ended.
#define _GNU_SOURCE
#include <elf.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/ptrace.h>
#include <sys/uio.h>
#include <sys/user.h>
#include <sys/wait.h>
#include <unistd.h>

// Open addressing, 2^20 slots: far more than the distinct addresses of any region we count.
#define SLOTS (1u << 20)
static uint64_t slot_addr[SLOTS];
static uint64_t slot_count[SLOTS];
static long distinct;

static int add(uint64_t a) {
  uint32_t h = (uint32_t)((a * 0x9E3779B97F4A7C15ull) >> 44);
  while (slot_addr[h] != 0 && slot_addr[h] != a) h = (h + 1) & (SLOTS - 1);
  if (slot_addr[h] == 0) {
    if (++distinct > (long)(SLOTS / 2)) return -1;
    slot_addr[h] = a;
  }
  ++slot_count[h];
  return 0;
}

static int pc_of(pid_t p, uint64_t* pc) {
#if defined(__x86_64__)
  struct user_regs_struct r;
#elif defined(__aarch64__)
  struct user_pt_regs r;
#else
#error "pks-count-insns: x86-64 or AArch64 only"
#endif
  struct iovec io = {&r, sizeof r};
  if (ptrace(PTRACE_GETREGSET, p, (void*)NT_PRSTATUS, &io) != 0) return -1;
#if defined(__x86_64__)
  *pc = r.rip;
#else
  *pc = r.pc;
#endif
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: pks-count-insns OUT.txt PROGRAM [ARGS...]\n");
    return 2;
  }
  const pid_t p = fork();
  if (p < 0) {
    perror("pks-count-insns: fork");
    return 1;
  }
  if (p == 0) {
    ptrace(PTRACE_TRACEME, 0, 0, 0);
    execv(argv[2], argv + 2);
    perror("pks-count-insns: exec");
    _exit(127);
  }
  int st = 0;
  if (waitpid(p, &st, 0) < 0 || !WIFSTOPPED(st)) return 1;  // the stop at exec
  ptrace(PTRACE_CONT, p, 0, 0);
  int marks = 0;  // SIGUSR1 seen: 1 inside the region
  long n = 0;
  for (;;) {  // bound: the traced program's signals and, in the region, its instructions
    if (waitpid(p, &st, 0) < 0) break;
    if (WIFEXITED(st) || WIFSIGNALED(st)) break;
    const int sig = WSTOPSIG(st);
    int deliver = 0;
    if (sig == SIGUSR1 && marks < 2) {
      ++marks;  // swallowed
    } else if (sig == SIGTRAP && marks == 1) {
      uint64_t pc = 0;
      if (pc_of(p, &pc) != 0 || add(pc) != 0) {
        fprintf(stderr, "pks-count-insns: cannot read the pc, or too many addresses\n");
        kill(p, SIGKILL);
        return 1;
      }
      if ((++n & ((1L << 22) - 1)) == 0) fprintf(stderr, "pks-count-insns: %ld M instructions\n", n >> 20);
    } else if (sig != SIGTRAP) {
      deliver = sig;
    }
    ptrace(marks == 1 ? PTRACE_SINGLESTEP : PTRACE_CONT, p, 0, deliver);
  }
  if (marks < 2) {
    fprintf(stderr, "pks-count-insns: the program did not raise SIGUSR1 twice (%d)\n", marks);
    return 1;
  }
  FILE* f = fopen(argv[1], "w");
  if (f == NULL) {
    perror("pks-count-insns: cannot write the counts");
    return 1;
  }
  for (uint32_t i = 0; i < SLOTS; ++i)  // bound: SLOTS
    if (slot_addr[i] != 0)
      fprintf(f, "%llx %llu\n", (unsigned long long)slot_addr[i], (unsigned long long)slot_count[i]);
  fclose(f);
  printf("instructions %ld\n", n);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 1;
}
