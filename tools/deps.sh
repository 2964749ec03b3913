#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian packages a make target needs, only those that are missing.
# Usage: tools/deps.sh GROUP...   (groups: build test bench profile demo study embedded can ros
#        bench-original)
# Checks each with `dpkg -s`; runs one `apt-get update` before the first install; uses sudo only
# when not root. Never touches a package that is already installed.
set -euo pipefail

declare -A PKGS
PKGS[build]="cmake make g++ gcc libeigen3-dev libcmocka-dev libbz2-dev python3 libbenchmark-dev \
liborocos-kdl-dev libkdl-parser-dev liburdfdom-dev libtinyxml2-dev"
# make test also builds the fuzzers (clang with libFuzzer's runtime), the install test uses
# pkg-config, and the AArch64 bit-identity test (tests/arch) a cross compiler and qemu-user.
PKGS[test]="clang libclang-rt-dev pkg-config g++-aarch64-linux-gnu qemu-user"
PKGS[bench]="python3-numpy python3-matplotlib"
PKGS[profile]="linux-perf binutils"
# tools/bench-original (the authors' PrediKCS search built alone, measured beside ours): what
# their sources include and link beyond the build group's KDL and urdfdom.
PKGS[bench-original]="libboost-dev liburdf-dev libtinyxml-dev"
# make can-test / can-demo: qemu boots a Debian kernel with vcan where this kernel has none
# (tests/can/run-can-kernel-tests.sh fetches that kernel, busybox-static and can-utils with
# apt-get download for the guest), can-utils on this host, python-can to decode the captures.
PKGS[can]="qemu-system-x86 can-utils python3-can"
PKGS[demo]="python3-numpy python3-scipy python3-matplotlib"
# tools/study (pks-study, pks-replay, tests/study): Ceres for the IK-target baseline and the IK
# reachability check (never linked into core/ or capi/), and the analysis's numpy/scipy/matplotlib.
PKGS[study]="libceres-dev python3-numpy python3-scipy python3-matplotlib"
# make embedded: the Cortex-M cross compiler and its C library (libstdc++ headers only: the
# firmware links no C++ runtime) and the emulator that runs the firmware.
PKGS[embedded]="gcc-arm-none-eabi binutils-arm-none-eabi libnewlib-arm-none-eabi \
libstdc++-arm-none-eabi-dev qemu-system-arm"
# predikcs_node and its tests (tools/ros, tests/ros, make ros-demo): Debian's ROS 1 (roscore comes
# with python3-roslaunch; rosbag/rostopic/rosparam command-line tools and their Python modules).
PKGS[ros]="ros-core libroscpp-dev libsensor-msgs-dev libgeometry-msgs-dev \
libstd-msgs-dev libdiagnostic-msgs-dev python3-rospy python3-rosbag python3-rostopic python3-roslaunch \
python3-rosparam python3-sensor-msgs python3-geometry-msgs python3-std-msgs python3-diagnostic-msgs"

want=()
for g in "$@"; do
  [[ -n "${PKGS[$g]+x}" ]] || { echo "deps.sh: unknown group '$g'" >&2; exit 2; }
  for p in ${PKGS[$g]}; do want+=("$p"); done
done

missing=()
for p in "${want[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "deps.sh: installing missing Debian packages: ${missing[*]}"
sudo=""
[[ $(id -u) -eq 0 ]] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
