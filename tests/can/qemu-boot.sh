#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Boots a qemu guest with the best accelerator that works here, and never waits out the whole
# timeout for a guest that says nothing (run-can-kernel-tests.sh; tests/can/test-qemu-boot.sh).
#
# Accelerator (--accel auto, the default): KVM where the KVM device is writable *and* a probe
# guest prints its first console line within --probe-timeout seconds, else TCG. The probe boots
# the same kernel with an early serial console and no initramfs (the boot stub's "Probing EDD"
# is its first line, within a second under a working KVM), then is killed. KVM inside some virtual machines opens
# fine and then runs nothing: such a guest printed nothing and was killed only by the test's
# timeout; now the probe fails after a few seconds and the guest boots under TCG. What was
# chosen, and why, is printed ("qemu-boot: accelerator: ...").
#
# The guest itself: its serial console (-serial stdio) goes to --console FILE and to stdout as
# it comes (carriage returns removed). If it has printed nothing after --first-line-timeout
# seconds it is stopped with a message saying so; under KVM it is then booted once more under
# TCG. --timeout bounds the whole boot. Give the guest earlyprintk=serial,ttyS0 in --append:
# the kernel's first lines then come early in its boot, not from /init after it (under TCG on
# the loaded 2-core machine: 19 s instead of 61 s). qemu's own messages (its stderr) are not
# the guest's output; they are printed after it.
#
# Exit status: qemu's (isa-debug-exit makes it odd: 2 * guest status + 1), 124 when --timeout
# ran out, 120 when the guest printed nothing. Everything qemu and its children start is
# stopped on every path (timeout(1) runs each qemu in its own process group).
#
# Usage: qemu-boot.sh --kernel FILE --console FILE [--initrd FILE] [--append ARGS]
#            [--qemu PROGRAM] [--accel auto|kvm|tcg] [--kvm-device PATH] [--timeout S]
#            [--first-line-timeout S] [--probe-timeout S] [-- QEMU ARGS...]
# Environment defaults: PKS_QEMU (qemu-system-x86_64), PKS_QEMU_ACCEL (auto), PKS_KVM_DEVICE
# (/dev/kvm), PKS_QEMU_PROBE_S (8), PKS_QEMU_FIRST_LINE_S (60).
set -euo pipefail

qemu=${PKS_QEMU:-qemu-system-x86_64}
accel=${PKS_QEMU_ACCEL:-auto}
kvm_device=${PKS_KVM_DEVICE:-/dev/kvm}
probe_s=${PKS_QEMU_PROBE_S:-8}
first_s=${PKS_QEMU_FIRST_LINE_S:-60}
timeout_s=170
kernel=""
initrd=""
append="console=ttyS0"
console=""
extra=()
usage() {
  echo "usage: $0 --kernel FILE --console FILE [--initrd FILE] [--append ARGS] [--qemu PROGRAM]" \
       "[--accel auto|kvm|tcg] [--kvm-device PATH] [--timeout S] [--first-line-timeout S]" \
       "[--probe-timeout S] [-- QEMU ARGS...]" >&2
  exit 2
}
while [[ $# -gt 0 ]]; do
  case "$1" in
    --kernel) kernel=$2; shift 2 ;;
    --initrd) initrd=$2; shift 2 ;;
    --append) append=$2; shift 2 ;;
    --console) console=$2; shift 2 ;;
    --qemu) qemu=$2; shift 2 ;;
    --accel) accel=$2; shift 2 ;;
    --kvm-device) kvm_device=$2; shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    --first-line-timeout) first_s=$2; shift 2 ;;
    --probe-timeout) probe_s=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) usage ;;
  esac
done
[[ -n "$kernel" && -n "$console" ]] || usage
case "$accel" in auto|kvm|tcg) ;; *) usage ;; esac
log() { echo "qemu-boot: $*"; }

# now_ms: milliseconds since the epoch (date +%s%N: GNU coreutils).
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }

# boot NAME SECONDS FIRST_LINE_SECONDS FILE QEMU-ARGS...: runs qemu with its console in FILE
# (and streamed to stdout unless NAME is "probe"); sets boot_rc to qemu's status, 124 on the
# timeout, 120 when nothing was printed within FIRST_LINE_SECONDS, and boot_first_ms to the
# time of the first byte (-1 if none).
boot() {
  local name=$1 secs=$2 first=$3 file=$4
  shift 4
  : > "$file"
  local t0 pid tail_pid="" silent=0
  t0=$(now_ms)
  # qemu's own messages (stderr) go elsewhere: only the guest's console counts as its output.
  timeout -k 2 "$secs" "$qemu" "$@" < /dev/null > "$file" 2> "$file.stderr" &
  pid=$!
  if [[ $name != probe ]]; then
    tail -s 0.1 -n +1 -f --pid="$pid" "$file" 2>/dev/null | sed -u 's/\r//g' &
    tail_pid=$!
  fi
  boot_first_ms=-1
  while kill -0 "$pid" 2>/dev/null; do
    if [[ $boot_first_ms -lt 0 && -s "$file" ]]; then
      boot_first_ms=$(( $(now_ms) - t0 ))
      [[ $name == probe ]] && break
    fi
    if [[ $boot_first_ms -lt 0 && $(( $(now_ms) - t0 )) -ge $(( first * 1000 )) ]]; then
      silent=1
      break
    fi
    sleep 0.1
  done
  if [[ $boot_first_ms -lt 0 && -s "$file" ]]; then boot_first_ms=$(( $(now_ms) - t0 )); fi
  if kill -0 "$pid" 2>/dev/null; then
    # The probe has its answer, or the guest is silent: timeout(1) passes the signal on to
    # qemu's whole process group (and kills it 2 s later if it is still there).
    kill -TERM "$pid" 2>/dev/null || true
  fi
  set +e
  wait "$pid"
  boot_rc=$?
  set -e
  if [[ -n "$tail_pid" ]]; then
    wait "$tail_pid" 2>/dev/null || true
    tr -d '\r' < "$file" > "$file.tmp" && mv "$file.tmp" "$file"
  fi
  if [[ -s "$file.stderr" ]]; then sed 's/^/qemu: /' "$file.stderr" >&2; fi
  [[ $silent -eq 1 ]] && boot_rc=120
  return 0
}

common=(-display none -monitor none -nic none -no-reboot)
reason=""
if [[ $accel == auto ]]; then
  if [[ ! -e "$kvm_device" ]]; then
    accel=tcg; reason="no $kvm_device"
  elif [[ ! -w "$kvm_device" || ! -r "$kvm_device" ]]; then
    accel=tcg; reason="$kvm_device is not readable and writable here"
  else
    probe_log="$console.kvm-probe"
    boot probe "$(( probe_s + 5 ))" "$probe_s" "$probe_log" -accel kvm -cpu host -m 256 "${common[@]}" \
      -kernel "$kernel" -append "console=ttyS0 earlyprintk=serial,ttyS0,115200 loglevel=8 panic=-1" \
      -serial stdio
    if [[ $boot_first_ms -ge 0 ]]; then
      accel=kvm; reason="the KVM probe guest printed its first console line after ${boot_first_ms} ms"
    else
      accel=tcg
      reason="$kvm_device is there, but a KVM probe guest printed nothing in ${probe_s} s (status $boot_rc: KVM does not run guests here; $probe_log)"
    fi
  fi
else
  reason="asked for (--accel $accel)"
fi
log "accelerator: $accel ($reason)"

accel_args() {
  if [[ $1 == kvm ]]; then echo "-accel kvm -cpu host"; else echo "-accel tcg"; fi
}
initrd_args=()
[[ -n "$initrd" ]] && initrd_args=(-initrd "$initrd")
t_start=$(now_ms)
# shellcheck disable=SC2046
boot guest "$timeout_s" "$first_s" "$console" $(accel_args "$accel") "${common[@]}" \
  -kernel "$kernel" "${initrd_args[@]}" -append "$append" -serial stdio "${extra[@]}"
if [[ $boot_rc -eq 120 ]]; then
  log "the guest printed nothing in ${first_s} s under $accel: stopped (qemu: $qemu)"
  if [[ $accel == kvm ]]; then
    left=$(( timeout_s - ( $(now_ms) - t_start ) / 1000 ))
    if [[ $left -gt 10 ]]; then
      log "accelerator: tcg (this guest said nothing under KVM)"
      # shellcheck disable=SC2046
      boot guest "$left" "$first_s" "$console" $(accel_args tcg) "${common[@]}" \
        -kernel "$kernel" "${initrd_args[@]}" -append "$append" -serial stdio "${extra[@]}"
      [[ $boot_rc -eq 120 ]] && log "the guest printed nothing in ${first_s} s under tcg either: stopped"
    fi
  fi
fi
[[ $boot_first_ms -ge 0 ]] && log "the guest's first console line came after ${boot_first_ms} ms (qemu status $boot_rc)"
[[ $boot_rc -eq 124 ]] && log "the guest ran out of its ${timeout_s} s (it printed its first line after ${boot_first_ms} ms)"
exit "$boot_rc"
