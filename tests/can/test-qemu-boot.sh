#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The accelerator probe and the silent-guest stop of qemu-boot.sh, with fake qemus (CTest
# test can_qemu_boot, ~5 s, no kernel and no KVM needed): shell scripts that take qemu's
# arguments and hang without a word, or print a console line and exit as a guest would.
#   1. KVM device there but KVM runs nothing (the fake hangs under -accel kvm, after a message
#      of its own on stderr): the probe fails within its timeout and the guest boots under TCG;
#   2. KVM works: chosen;
#   3. no KVM device: TCG, no probe;
#   4. a guest that prints nothing at all: stopped after the first-line timeout (exit 120) with
#      a clear message, long before the whole timeout;
#   5. KVM forced and silent: stopped, then booted under TCG.
# Each case checks the exit status, the accelerator line, the time taken, and that no fake
# qemu is left running.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0

cat > "$work/fake-qemu" <<'FAKE'
#!/bin/sh
# FAKE_MODE: kvm-hangs (silent under -accel kvm, a guest under tcg), kvm-works, silent.
echo $$ >> "$FAKE_PIDS"
accel=tcg
for a in "$@"; do [ "$a" = kvm ] && accel=kvm; done
case "$FAKE_MODE/$accel" in
  # qemu's own message on stderr is not the guest's output: it must not pass the probe.
  kvm-hangs/kvm) echo "qemu-system-x86_64: warning: a message of qemu's own" >&2; sleep 300; exit 0 ;;
  silent/*) sleep 300; exit 0 ;;
esac
echo "Linux version fake ($accel)"
echo "can-test: guest up"
exit 1  # isa-debug-exit: 2 * 0 + 1, the guest passed
FAKE
chmod +x "$work/fake-qemu"
: > "$work/kernel"
: > "$work/kvm"  # a KVM device that is readable and writable

# check NAME MODE KVM_DEVICE WANT_RC WANT_PATTERN MAX_S [qemu-boot options]
check() {
  local name=$1 mode=$2 dev=$3 want_rc=$4 want=$5 max_s=$6
  shift 6
  local t0 t1 rc out left
  : > "$work/pids"
  t0=$(date +%s%N)
  out=$(FAKE_MODE=$mode FAKE_PIDS="$work/pids" "$here/qemu-boot.sh" --qemu "$work/fake-qemu" \
          --kernel "$work/kernel" --console "$work/console.$name" --kvm-device "$dev" \
          --probe-timeout 1 --first-line-timeout 1 --timeout 60 "$@" 2>&1)
  rc=$?
  t1=$(date +%s%N)
  local ms=$(( (t1 - t0) / 1000000 ))
  local ok=1
  [[ $rc -eq $want_rc ]] || { echo "  status $rc, expected $want_rc"; ok=0; }
  grep -qE "$want" <<< "$out" || { echo "  no line matching: $want"; ok=0; }
  [[ $ms -le $(( max_s * 1000 )) ]] || { echo "  took $ms ms, expected at most $max_s s"; ok=0; }
  left=""
  sleep 0.2
  while read -r p; do
    [[ -n "$p" ]] && kill -0 "$p" 2>/dev/null && left="$left $p"
  done < "$work/pids"
  [[ -z "$left" ]] || { echo "  fake qemu still running:$left"; kill $left 2>/dev/null; ok=0; }
  if [[ $ok -eq 1 ]]; then
    echo "test-qemu-boot: PASS $name ($ms ms)"
  else
    echo "test-qemu-boot: FAIL $name ($ms ms); its output:"; sed 's/^/  | /' <<< "$out"
    fails=$((fails + 1))
  fi
}

check kvm-hangs kvm-hangs "$work/kvm" 1 \
  'accelerator: tcg \(.*KVM probe guest printed nothing in 1 s' 6
grep -q "can-test: guest up" "$work/console.kvm-hangs" ||
  { echo "test-qemu-boot: FAIL kvm-hangs: the TCG guest's console is not in the console file"; fails=$((fails + 1)); }
check kvm-works kvm-works "$work/kvm" 1 'accelerator: kvm \(the KVM probe guest printed' 6
check no-kvm-device kvm-hangs "$work/no-such-kvm" 1 "accelerator: tcg \(no $work/no-such-kvm\)" 4
check silent silent "$work/no-such-kvm" 120 'the guest printed nothing in 1 s under tcg: stopped' 5
check kvm-forced-silent kvm-hangs "$work/kvm" 1 'accelerator: tcg \(this guest said nothing under KVM\)' 8 --accel kvm

if [[ $fails -ne 0 ]]; then echo "test-qemu-boot: $fails case(s) FAILED"; exit 1; fi
echo "test-qemu-boot: all passed"
