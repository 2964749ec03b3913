/* SPDX-License-Identifier: MIT */
/* A qemu TCG plugin that counts guest instructions between marker functions of the firmware.
 *
 * Arguments: out=FILE and mark=ADDR (hex, repeated). The first mark is the "begin" marker, the
 * others are "end" markers; every time an end marker i executes, one line "i N" is appended to
 * FILE, N being the instructions executed since the last begin marker. At exit, "total N".
 * With profile=FILE, the instructions of the bracketed windows are also attributed to the
 * translation blocks they ran in: at exit FILE gets lines "i ADDR N" (end marker i, block start
 * address, instructions), for the report's per-function breakdown, and, for each end marker,
 * lines "w i ADDR N" of its single most expensive window (where the worst call went).
 *
 * Counting: every translation block adds its instruction count to a counter when it starts
 * (an inline add: exact for blocks that run to their end, which is every block here, since the
 * firmware takes no interrupt). The markers are one-instruction functions (bx lr), so the
 * counter read at a marker includes exactly the instructions up to and including the marker.
 * N therefore counts the bracketed call plus about 4 instructions of the marker calls
 * themselves. These are retired instructions, not cycles. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pks_qemu_plugin_api.h"

QEMU_PLUGIN_EXPORT int qemu_plugin_version = PKS_QEMU_PLUGIN_API_VERSION;

enum { kMaxMarks = 32 };
static uint64_t g_insns;
static uint64_t g_begin_at;
static uint64_t g_marks[kMaxMarks];
static size_t g_nmarks;
static FILE* g_out;

/* Profile: instructions per translation block inside the current window, committed to the
 * totals of the end marker that closes it. Code lives in the first kCodeBytes of the address
 * space (the firmware's flash), indexed by halfword. */
enum { kCodeBytes = 1 << 20, kSlots = kCodeBytes / 2 };
static FILE* g_prof;
static uint64_t* g_window;             /* kSlots: this window's instructions per block */
static uint32_t* g_touched;            /* kSlots: blocks touched in this window */
static size_t g_ntouched;
static uint64_t* g_totals[kMaxMarks];  /* kSlots each, allocated on first use */
/* The most expensive window of each end marker: its instructions and its blocks. */
static uint64_t g_worst_n[kMaxMarks];
static size_t g_worst_len[kMaxMarks];
static uint32_t* g_worst_slot[kMaxMarks];
static uint64_t* g_worst_cnt[kMaxMarks];

static void on_block(unsigned int vcpu, void* udata) {
  (void)vcpu;
  const uintptr_t v = (uintptr_t)udata; /* slot << 8 | instructions (blocks are < 256 long) */
  const uint32_t slot = (uint32_t)(v >> 8);
  if (g_window[slot] == 0) g_touched[g_ntouched++] = slot;
  g_window[slot] += v & 0xffu;
}

static void commit_window(size_t mark, uint64_t n) {
  if (g_totals[mark] == NULL) g_totals[mark] = calloc(kSlots, sizeof(uint64_t));
  if (mark != 0 && n > g_worst_n[mark]) {
    uint32_t* ws = realloc(g_worst_slot[mark], (g_ntouched + 1) * sizeof(uint32_t));
    uint64_t* wc = realloc(g_worst_cnt[mark], (g_ntouched + 1) * sizeof(uint64_t));
    if (ws != NULL) g_worst_slot[mark] = ws;
    if (wc != NULL) g_worst_cnt[mark] = wc;
    if (ws != NULL && wc != NULL) {
      for (size_t k = 0; k < g_ntouched; ++k) {  /* bound: blocks touched */
        ws[k] = g_touched[k];
        wc[k] = g_window[g_touched[k]];
      }
      g_worst_len[mark] = g_ntouched;
      g_worst_n[mark] = n;
    }
  }
  for (size_t k = 0; k < g_ntouched; ++k) {  /* bound: blocks touched */
    const uint32_t slot = g_touched[k];
    if (g_totals[mark] != NULL) g_totals[mark][slot] += g_window[slot];
    g_window[slot] = 0;
  }
  g_ntouched = 0;
}

static void on_mark(unsigned int vcpu, void* udata) {
  (void)vcpu;
  const uintptr_t i = (uintptr_t)udata;
  if (i == 0) {
    g_begin_at = g_insns;
    if (g_prof != NULL) commit_window(0, 0); /* instructions outside any window */
  } else {
    fprintf(g_out, "%u %" PRIu64 "\n", (unsigned)i, g_insns - g_begin_at);
    if (g_prof != NULL) commit_window(i, g_insns - g_begin_at);
  }
}

static void on_tb(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  const size_t n = qemu_plugin_tb_n_insns(tb);
  qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &g_insns, n);
  const uint64_t start = qemu_plugin_tb_vaddr(tb);
  if (g_prof != NULL && start < kCodeBytes && n < 256)
    qemu_plugin_register_vcpu_tb_exec_cb(tb, on_block, QEMU_PLUGIN_CB_NO_REGS,
                                         (void*)(uintptr_t)(((start / 2) << 8) | n));
  for (size_t k = 0; k < n; ++k) {  /* bound: instructions of the block */
    struct qemu_plugin_insn* insn = qemu_plugin_tb_get_insn(tb, k);
    const uint64_t pc = qemu_plugin_insn_vaddr(insn);
    for (size_t m = 0; m < g_nmarks; ++m)  /* bound: kMaxMarks */
      if (g_marks[m] == pc)
        qemu_plugin_register_vcpu_insn_exec_cb(insn, on_mark, QEMU_PLUGIN_CB_NO_REGS, (void*)(uintptr_t)m);
  }
}

static void at_exit(qemu_plugin_id_t id, void* udata) {
  (void)id;
  (void)udata;
  fprintf(g_out, "total %" PRIu64 "\n", g_insns);
  fclose(g_out);
  if (g_prof == NULL) return;
  for (size_t m = 1; m < g_nmarks; ++m) {  /* bound: kMaxMarks */
    if (g_totals[m] == NULL) continue;
    for (size_t k = 0; k < kSlots; ++k)  /* bound: kSlots */
      if (g_totals[m][k] != 0)
        fprintf(g_prof, "%u %#" PRIx64 " %" PRIu64 "\n", (unsigned)m, (uint64_t)k * 2, g_totals[m][k]);
    for (size_t k = 0; k < g_worst_len[m]; ++k)  /* bound: blocks of the worst window */
      fprintf(g_prof, "w %u %#" PRIx64 " %" PRIu64 "\n", (unsigned)m,
              (uint64_t)g_worst_slot[m][k] * 2, g_worst_cnt[m][k]);
  }
  fclose(g_prof);
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t* info, int argc,
                                           char** argv) {
  (void)info;
  const char* out = NULL;
  const char* prof = NULL;
  for (int i = 0; i < argc; ++i) {  /* bound: argc */
    if (strncmp(argv[i], "out=", 4) == 0) {
      out = argv[i] + 4;
    } else if (strncmp(argv[i], "profile=", 8) == 0) {
      prof = argv[i] + 8;
    } else if (strncmp(argv[i], "mark=", 5) == 0 && g_nmarks < kMaxMarks) {
      g_marks[g_nmarks++] = strtoull(argv[i] + 5, NULL, 16) & ~(uint64_t)1; /* Thumb bit */
    } else {
      fprintf(stderr, "icount plugin: unknown or excess argument '%s'\n", argv[i]);
      return 1;
    }
  }
  if (out == NULL || g_nmarks < 2) {
    fprintf(stderr, "icount plugin: needs out=FILE and at least two mark=ADDR\n");
    return 1;
  }
  g_out = fopen(out, "w");
  if (g_out == NULL) {
    fprintf(stderr, "icount plugin: cannot write %s\n", out);
    return 1;
  }
  if (prof != NULL) {
    g_prof = fopen(prof, "w");
    g_window = calloc(kSlots, sizeof(uint64_t));
    g_touched = calloc(kSlots, sizeof(uint32_t));
    if (g_prof == NULL || g_window == NULL || g_touched == NULL) {
      fprintf(stderr, "icount plugin: cannot write %s\n", prof);
      return 1;
    }
  }
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_tb);
  qemu_plugin_register_atexit_cb(id, at_exit, NULL);
  return 0;
}
