#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fails when a static library has writable data (.data, .bss and their thread-local kinds):
# the library keeps no state outside the caller's memory, so several controllers can coexist
# and nothing needs a lock. Read-only data (.rodata, .data.rel.ro) is fine. Usage: LIB.a...
set -euo pipefail
status=0
for lib in "$@"; do
  [[ -f "$lib" ]] || { echo "check_no_globals: no such file: $lib" >&2; exit 2; }
  # size -A prints, per member object, "section size addr"; "(ex lib.a)" names the member.
  hits=$(size -A "$lib" | awk '
    /\(ex / { obj = $1 }
    $1 ~ /^\.(data|bss|tdata|tbss)(\.|$)/ && $1 !~ /^\.data\.rel\.ro/ && $2 > 0 { print obj " " $1 " " $2 }')
  if [[ -n "$hits" ]]; then
    echo "FAIL $lib has writable data:" >&2
    echo "$hits" | sed 's/^/    /' >&2
    status=1
  else
    echo "ok   $lib: no writable data"
  fi
done
exit $status
