#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The CAN tests on a real Linux kernel (CTest test can_kernel, `make can-test`, `make can-demo`).
#
# Where this host's kernel has vcan (`ip link add ... type vcan` works) the scenarios run here.
# Where it has not (no CAN in the kernel, no modules: our CI machines), it boots Debian's
# generic kernel under qemu with the project's programs in an initramfs and runs them there:
#   - packages come with `apt-get download` into the cache folder (kept between runs):
#     linux-image-<abi>-amd64 (the generic flavour has CAN; cloud does not), busybox-static,
#     can-utils; the few files the guest needs are taken out of them, nothing is installed;
#   - there is no modules.dep, so /init insmods can, can-raw, can-dev, vcan in that order;
#   - our programs and candump/cansend are dynamically linked: ldd names the libraries to copy;
#   - an isa-debug-exit device carries the guest's exit status to the host (status 2n+1 for
#     n failed scenarios), a second serial port carries the logs and captures back (base64 tar);
#   - no network device (-nic none).
# The host then decodes every candump capture with tests/can/pks_can_decode.py (python-can).
#
#   - the accelerator: KVM only where a probe guest prints its first console line within a few
#     seconds, else TCG (qemu-boot.sh, which says which it used and stops a silent guest early);
#     --accel forces one, --qemu (or PKS_QEMU) names another qemu program (tests use fakes).
#
# Usage: run-can-kernel-tests.sh --build DIR [--source DIR] [--shared DIR] [--cache DIR]
#            [--out DIR] [--mode auto|host|qemu] [--qemu PROGRAM] [--accel auto|kvm|tcg]
#            [--qemu-timeout S (420)] [--scenarios "a b"] [--demo]
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source_dir=$(cd "$here/../.." && pwd)
shared=""
build=""
cache=""
out=""
mode=auto
qemu=${PKS_QEMU:-qemu-system-x86_64}
accel=${PKS_QEMU_ACCEL:-auto}
# The guest's whole run: ~70 s under TCG on an idle 2-core machine, 240 s seen with four
# engineers compiling on it (load average 12); a guest that prints nothing is stopped long
# before (qemu-boot.sh).
qemu_timeout=${PKS_CAN_QEMU_TIMEOUT:-420}
scenarios=""
demo=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build=$(cd "$2" && pwd); shift 2 ;;
    --source) source_dir=$(cd "$2" && pwd); shift 2 ;;
    --shared) shared=$(cd "$2" && pwd); shift 2 ;;
    --cache) cache=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --mode) mode=$2; shift 2 ;;
    --qemu) qemu=$2; shift 2 ;;
    --accel) accel=$2; shift 2 ;;
    --qemu-timeout) qemu_timeout=$2; shift 2 ;;
    --scenarios) scenarios=$2; shift 2 ;;
    --demo) demo=1; shift ;;
    *) echo "usage: $0 --build DIR [--source DIR] [--shared DIR] [--cache DIR] [--out DIR] [--mode auto|host|qemu] [--qemu PROGRAM] [--accel auto|kvm|tcg] [--qemu-timeout S] [--scenarios LIST] [--demo]" >&2; exit 2 ;;
  esac
done
[[ -n "$build" ]] || { echo "run-can-kernel-tests: --build is required" >&2; exit 2; }
: "${shared:=$(cd "$source_dir/.." && pwd)/shared}"
recording="$shared/data/fetch-teleop/sample_bags_baseline.bag"
[[ -r "$recording" ]] || { echo "run-can-kernel-tests: no recording at $recording (--shared)" >&2; exit 2; }
: "${cache:=$build/can-cache}"
: "${out:=$build/can-test}"
if [[ $demo -eq 1 ]]; then scenarios=${scenarios:-demo}; fi
mkdir -p "$cache" "$out"
cache=$(cd "$cache" && pwd)
out=$(cd "$out" && pwd)
rm -rf "${out:?}"/*
t_start=$(date +%s.%N)

programs=("$build/tests/test_socketcan" "$build/bin/pks-can-drive-sim" "$build/bin/pks-can-frame")
[[ -x "$build/bin/pks-can-teleop" ]] && programs+=("$build/bin/pks-can-teleop")
for p in "${programs[@]}"; do
  [[ -x "$p" ]] || { echo "run-can-kernel-tests: missing program $p (build first)" >&2; exit 2; }
done

log() { echo "run-can-kernel-tests: $*"; }

# ---- host vcan? --------------------------------------------------------------------------
host_vcan() {
  [[ $(id -u) -eq 0 ]] || return 1
  command -v ip >/dev/null || return 1
  ip link add dev pkscanprobe0 type vcan 2>/dev/null || return 1
  ip link del dev pkscanprobe0
  return 0
}
if [[ $mode == auto ]]; then
  if host_vcan; then mode=host; else mode=qemu; fi
fi
log "path: $mode ($( [[ $mode == host ]] && echo "this kernel has vcan" || echo "booting a Debian kernel under qemu"))"

# A build for this CPU (PKS_NATIVE, -march=native: AVX-512 here) runs instructions that qemu's
# TCG does not emulate. The guest then gets the same programs from a portable build of the same
# source (PKS_NATIVE=OFF; the results are the same bits, docs/design.md).
if [[ $mode == qemu ]] && grep -q '^PKS_NATIVE:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null; then
  portable="$build/can-portable"
  targets=(test_socketcan pks-can-drive-sim pks-can-frame)
  [[ -x "$build/bin/pks-can-teleop" ]] && targets+=(pks-can-teleop)
  log "guest programs: portable build in $portable (${targets[*]})"
  if ! { cmake -S "$source_dir" -B "$portable" -DCMAKE_BUILD_TYPE=Release -DPKS_NATIVE=OFF \
           -DPKS_BUILD_BENCH=OFF -DPKS_SHARED_DIR="$shared" &&
         cmake --build "$portable" -j"$(nproc)" --target "${targets[@]}"; } > "$out/portable-build.log" 2>&1; then
    log "portable build failed: $out/portable-build.log"; tail -20 "$out/portable-build.log"; exit 1
  fi
  programs=("$portable/tests/test_socketcan" "$portable/bin/pks-can-drive-sim" "$portable/bin/pks-can-frame")
  [[ -x "$build/bin/pks-can-teleop" ]] && programs+=("$portable/bin/pks-can-teleop")
fi

run_checks() {
  # Decodes every capture the scenarios left, with the checks they asked for (*.check files:
  # one line of pks_can_decode.py check options).
  local rc=0
  for chk in "$out"/*.check; do
    [[ -e "$chk" ]] || continue
    local cap="${chk%.check}.candump"
    log "decoding $(basename "$cap") with python-can: $(cat "$chk")"
    # shellcheck disable=SC2046
    if ! /usr/bin/python3 "$here/pks_can_decode.py" check "$cap" --dbc "$source_dir/port/predikcs.dbc" \
           --json "${chk%.check}.json" $(cat "$chk"); then
      rc=1
    fi
  done
  return $rc
}

if [[ $mode == host ]]; then
  a="pkscan$$"
  b="pkscandn$$"
  cleanup() { ip link del dev "$a" 2>/dev/null || true; ip link del dev "$b" 2>/dev/null || true; }
  trap cleanup EXIT
  ip link add dev "$a" type vcan
  ip link set "$a" mtu 72 up
  ip link add dev "$b" type vcan
  bin="$out/bin"
  mkdir -p "$bin"
  cp "${programs[@]}" "$bin/"
  [[ -n "$scenarios" ]] && export SCENARIOS="$scenarios"
  set +e
  BIN="$bin" IFACE="$a" IFACE_DOWN="$b" OUT="$out" CANDUMP=$(command -v candump) CANSEND=$(command -v cansend) \
    REC="$recording" sh "$here/can-scenarios.sh"
  guest_rc=$?
  set -e
else
  # ---- qemu ------------------------------------------------------------------------------
  command -v "$qemu" >/dev/null || { echo "run-can-kernel-tests: $qemu missing (tools/deps.sh can)" >&2; exit 2; }
  fetch() {  # fetch PACKAGE: the .deb in the cache (downloads once)
    local pkg=$1 deb
    deb=$(ls "$cache"/"${pkg}"_*.deb 2>/dev/null | head -n 1 || true)
    if [[ -z "$deb" ]]; then
      (cd "$cache" && apt-get download "$pkg" >/dev/null 2>&1) ||
        { apt-get update -qq >/dev/null 2>&1 || true; (cd "$cache" && apt-get download "$pkg" >/dev/null); }
      deb=$(ls "$cache"/"${pkg}"_*.deb | head -n 1)
    fi
    echo "$deb"
  }
  kdeb=$(ls "$cache"/linux-image-*-amd64_*.deb 2>/dev/null | grep -v -e cloud -e '-rt-' -e dbg | head -n 1 || true)
  if [[ -z "$kdeb" ]]; then
    # The ABI package the generic metapackage points at today, e.g. linux-image-6.1.0-58-amd64.
    kpkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
    if [[ -z "$kpkg" ]]; then
      apt-get update -qq >/dev/null 2>&1 || true
      kpkg=$(apt-cache depends linux-image-amd64 | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
    fi
    [[ -n "$kpkg" ]] || { echo "run-can-kernel-tests: cannot resolve linux-image-amd64" >&2; exit 2; }
    log "downloading $kpkg"
    kdeb=$(fetch "$kpkg")
  fi
  bdeb=$(fetch busybox-static)
  cdeb=$(fetch can-utils)
  x="$cache/extracted"
  stamp="$x/.from-$(basename "$kdeb")-$(basename "$bdeb")-$(basename "$cdeb")"
  if [[ ! -e "$stamp" ]]; then
    rm -rf "$x"
    mkdir -p "$x"
    # Only the files the guest needs (the whole kernel package unpacks to 400 MB).
    dpkg-deb --fsys-tarfile "$kdeb" | tar -xf - -C "$x" --wildcards './boot/vmlinuz-*' \
      './lib/modules/*/kernel/net/can/can.ko' './lib/modules/*/kernel/net/can/can-raw.ko' \
      './lib/modules/*/kernel/drivers/net/can/dev/can-dev.ko' './lib/modules/*/kernel/drivers/net/can/vcan.ko'
    dpkg-deb --fsys-tarfile "$bdeb" | tar -xf - -C "$x" ./bin/busybox
    dpkg-deb --fsys-tarfile "$cdeb" | tar -xf - -C "$x" ./usr/bin/candump ./usr/bin/cansend
    touch "$stamp"
  fi
  vmlinuz=$(ls "$x"/boot/vmlinuz-* | head -n 1)
  kver=${vmlinuz##*/vmlinuz-}
  kmod="$x/lib/modules/$kver/kernel"
  log "kernel $kver ($(basename "$kdeb")), $(basename "$bdeb"), $(basename "$cdeb")"

  # ---- initramfs ---------------------------------------------------------------------------
  root="$out/initramfs"
  rm -rf "$root"
  mkdir -p "$root"/{bin,dev,proc,sys,tmp,out,mods,pks}
  cp "$x/bin/busybox" "$root/bin/busybox"
  for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
    cp "$kmod/$m" "$root/mods/"
  done
  cp "$x/usr/bin/candump" "$x/usr/bin/cansend" "$root/bin/"
  cp "${programs[@]}" "$root/pks/"
  cp "$here/can-scenarios.sh" "$root/pks/"
  cp "$recording" "$root/pks/recording.bag"  # into the build's initramfs only, never the repo
  # Shared libraries of every dynamically linked program, at the paths ldd names.
  for p in "$root"/pks/* "$root/bin/candump" "$root/bin/cansend"; do
    [[ -x "$p" && ! "$p" == *.sh && ! "$p" == *.bag ]] || continue
    ldd "$p" 2>/dev/null | awk '/=>/ {print $3} /^\t\/[^ ]+ \(/ {print $1}' | while read -r lib; do
      [[ -n "$lib" && -e "$lib" ]] || continue
      mkdir -p "$root$(dirname "$lib")"
      [[ -e "$root$lib" ]] || cp -L "$lib" "$root$lib"
    done
  done
  scen_line=""
  [[ -n "$scenarios" ]] && scen_line="SCENARIOS='$scenarios'"
  cat > "$root/init" <<EOF
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
mount -t tmpfs tmp /tmp
for m in can can-raw can-dev vcan; do insmod /mods/\$m.ko || echo "can-test: insmod \$m failed"; done
sysctl -q -w net.core.rmem_max=8388608
ip link add dev vcan0 type vcan && ip link set vcan0 mtu 72 up
ip link add dev vcan1 type vcan
echo "can-test: guest up, kernel \$(uname -r), \$(nproc) cpus"
BIN=/pks IFACE=vcan0 IFACE_DOWN=vcan1 OUT=/out CANDUMP=/bin/candump CANSEND=/bin/cansend REC=/pks/recording.bag \
  $scen_line sh /pks/can-scenarios.sh
rc=\$?
stty -F /dev/ttyS1 raw -echo 2>/dev/null
(cd /out && tar -cf - .) | gzip -c | base64 > /dev/ttyS1
echo "====" > /dev/ttyS1
sync
[ \$rc -gt 100 ] && rc=100
printf "\\\\\$(printf %o \$rc)" | dd of=/dev/port bs=1 seek=244 count=1 2>/dev/null
poweroff -f
EOF
  chmod +x "$root/init"
  (cd "$root" && find . | "$x/bin/busybox" cpio -o -H newc 2>/dev/null) > "$out/initramfs.cpio"
  rm -rf "$root"
  log "initramfs $(du -h "$out/initramfs.cpio" | cut -f1)"

  # qemu-boot.sh picks the accelerator (KVM only where a probe guest prints within a few
  # seconds: KVM inside some virtual machines runs nothing) and stops a guest that prints
  # nothing long before the timeout. With earlyprintk the kernel prints its first lines early
  # in its boot (19 s after the start under TCG on the loaded machine); without it the first
  # line was /init's, after 61 s.
  set +e
  "$here/qemu-boot.sh" --qemu "$qemu" --accel "$accel" --kernel "$vmlinuz" --initrd "$out/initramfs.cpio" \
    --append "console=ttyS0 earlyprintk=serial,ttyS0,115200 quiet loglevel=3 panic=-1 oops=panic" \
    --console "$out/console.log" \
    --timeout "$qemu_timeout" -- -m 768 -smp 2 -device isa-debug-exit,iobase=0xf4,iosize=0x04 \
    -serial "file:$out/serial1.txt"
  qrc=$?
  set -e
  if [[ $qrc -eq 124 ]]; then
    log "qemu timed out"; guest_rc=99
  elif [[ $qrc -eq 120 ]]; then
    log "the guest printed nothing: stopped (see the accelerator line above; --accel tcg forces TCG)"; guest_rc=97
  elif (( qrc % 2 == 1 )); then
    guest_rc=$(( (qrc - 1) / 2 ))
    # qemu's own errors (a bad option, a kernel it cannot load, a broken accelerator) also exit
    # with 1, which reads as "0 failed": the guest's status counts only with the guest's own
    # summary line, for at least one scenario, that says the same.
    summary=$(tr -d '\r' < "$out/console.log" 2>/dev/null | sed -n 's/^can-test: \([0-9]*\) passed, \([0-9]*\) failed$/\1 \2/p' | tail -1)
    if [[ -z "$summary" ]]; then
      log "qemu exited with $qrc, but the guest printed no summary (qemu's own error?)"; guest_rc=96
    elif [[ "${summary#* }" != "$guest_rc" || $(( ${summary% *} + ${summary#* } )) -lt 1 ]]; then
      log "qemu's status says $guest_rc failed, the guest's summary '$summary' (passed failed)"; guest_rc=95
    fi
  else
    log "qemu exited with $qrc without the guest's status (kernel panic?)"; guest_rc=98
  fi
  # The captures come back on the second serial port; without them the python-can checks below
  # would find nothing to check and pass, so a failed unpack fails the run.
  if ! { [[ -s "$out/serial1.txt" ]] &&
         sed -n '/^====/q;p' "$out/serial1.txt" | tr -d '\r' | base64 -d | gzip -dc | tar -C "$out" -xf -; }; then
    log "could not unpack the guest's files (logs and captures)"; unpack_failed=1
  fi
fi

set +e
if [[ $demo -eq 1 ]]; then
  for cap in "$out"/*.candump; do
    [[ -e "$cap" ]] || continue
    for start in 0 12; do
      log "$(basename "$cap"), decoded by python-can: 42 frames from ${start} s after the first VELOCITY frame"
      /usr/bin/python3 "$here/pks_can_decode.py" show "$cap" --dbc "$source_dir/port/predikcs.dbc" \
        --start "$start" --limit 42
    done
    log "$(basename "$cap"), every frame checked:"
    /usr/bin/python3 "$here/pks_can_decode.py" check "$cap" --dbc "$source_dir/port/predikcs.dbc" $(cat "${cap%.candump}.check" 2>/dev/null)
  done
  checks_rc=0
else
  run_checks
  checks_rc=$?
  [[ ${unpack_failed:-0} -eq 0 ]] || checks_rc=1
fi
set -e
t_end=$(date +%s.%N)
log "$(awk -v a="$t_start" -v b="$t_end" 'BEGIN{printf "%.1f", b - a}') s; guest scenarios failed: $guest_rc; capture checks: $([[ $checks_rc -eq 0 ]] && echo ok || echo FAILED)"
if [[ $guest_rc -ne 0 || $checks_rc -ne 0 ]]; then
  echo "run-can-kernel-tests: FAILED (logs in $out)"
  exit 1
fi
echo "run-can-kernel-tests: all passed"
