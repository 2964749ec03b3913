#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fails when a linked firmware defines or references heap, exception or RTTI symbols: malloc and
# friends, operator new/delete (the 32-bit manglings), the C++ ABI runtime (__cxa_*), unwinding.
# Usage: check_elf_symbols.sh NM FIRMWARE.elf
set -euo pipefail
nm=$1
elf=$2
[[ -f "$elf" ]] || { echo "check_elf_symbols: no such file: $elf" >&2; exit 2; }
bad='^(malloc|calloc|realloc|free|_malloc_r|_calloc_r|_realloc_r|_free_r|aligned_alloc|memalign|posix_memalign|_sbrk|_sbrk_r|_Znwj|_Znaj|_ZnwjSt11align_val_t|_ZnajSt11align_val_t|_ZdlPv|_ZdaPv|_ZdlPvj|_ZdaPvj|_ZdlPvSt11align_val_t|__cxa_.*|__gxx_personality_v0|_Unwind_.*|__aeabi_unwind_cpp_pr.*|_ZTVN10__cxxabiv1.*|__dynamic_cast)$'
hits=$("$nm" --format=just-symbols "$elf" | grep -E "$bad" | sort -u || true)
if [[ -n "$hits" ]]; then
  echo "FAIL $elf defines or references forbidden symbols:" >&2
  echo "$hits" | sed 's/^/    /' >&2
  exit 1
fi
echo "ok   $(basename "$elf"): no heap, exception or RTTI symbols (defined or undefined)"
