#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fails when a CPU variant's object (capi/CMakeLists.txt, PKS_CPU_VARIANTS) defines any global
# code symbol, or lacks its table: every function compiled for AVX2 or AVX-512 must be local to
# that object, or the linker could pick it for a baseline caller (SIGILL on an older CPU); any
# other global (a constant) would clash with the baseline's copy.
# Usage: check_variant_symbols.sh OBJECT TABLE_SYMBOL
set -euo pipefail
obj=$1 table=$2
[[ -f "$obj" ]] || { echo "check_variant_symbols: no such file: $obj" >&2; exit 2; }
code=$(nm -g --defined-only "$obj" | awk -v t="$table" '$3 != t { print }')
if [[ -n "$code" ]]; then
  echo "FAIL $obj defines global code or data:" >&2
  echo "$code" | sed 's/^/    /' >&2
  exit 1
fi
if ! nm -g --defined-only "$obj" | awk -v t="$table" '$3 == t { found = 1 } END { exit !found }'; then
  echo "FAIL $obj does not define $table" >&2
  exit 1
fi
echo "ok   $obj: only $table is global ($(nm "$obj" | grep -c ' [tT] ') functions, all local)"
