#!/usr/bin/env bash
# Installs the Debian packages a make target needs, only those that are missing.
# Usage: tools/deps.sh GROUP...   (groups: build test bench demo)
# Checks each with `dpkg -s`; runs one `apt-get update` before the first install; uses sudo only
# when not root. Never touches a package that is already installed.
set -euo pipefail

declare -A PKGS
PKGS[build]="cmake make g++ gcc libeigen3-dev libcmocka-dev libbz2-dev python3 libbenchmark-dev \
liborocos-kdl-dev libkdl-parser-dev liburdfdom-dev libtinyxml2-dev"
PKGS[test]=""
PKGS[bench]="python3-numpy python3-matplotlib"
PKGS[demo]="python3-numpy python3-scipy python3-matplotlib"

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
