#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fails when a static library of the no-allocation code (core/, capi/, generated robots)
# references the heap, exceptions or RTTI. Usage: check_symbols.sh LIB.a...
# This is the mechanical half of the rule; tests/core/test_no_malloc is the runtime half.
set -euo pipefail
bad='^(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|memalign|_Znwm|_Znam|_ZdlPv|_ZdaPv|_ZnwmSt11align_val_t|_ZdlPvm|_ZdlPvSt11align_val_t|__cxa_allocate_exception|__cxa_throw|__cxa_begin_catch|__cxa_rethrow|__gxx_personality_v0|__cxa_bad_cast|__cxa_bad_typeid|__dynamic_cast|_ZTVN10__cxxabiv1.*|_Unwind_Resume)$'
status=0
for lib in "$@"; do
  [[ -f "$lib" ]] || { echo "check_symbols: no such file: $lib" >&2; exit 2; }
  # nm on its own, so that a file it cannot read fails the check instead of passing as clean.
  syms=$(nm -u --format=just-symbols "$lib") || { echo "check_symbols: nm cannot read $lib" >&2; exit 2; }
  hits=$(printf '%s\n' "$syms" | sed 's/@.*//' | grep -E "$bad" | sort -u || true)
  if [[ -n "$hits" ]]; then
    echo "FAIL $lib references forbidden symbols:" >&2
    echo "$hits" | sed 's/^/    /' >&2
    status=1
  else
    echo "ok   $lib: no heap, exception or RTTI symbols"
  fi
done
exit $status
