#!/bin/sh
# SPDX-License-Identifier: MIT
# The authors' PrediKCS search measured on this machine (docs/benchmarks.md, "The original
# measured on this machine"). Their code is not in this repository: give a checkout of
# https://github.com/hri-ironlab/ros-predikcs. Builds its six search sources as the notes'
# strongest build (-O2 -DNDEBUG, one thread per rollout made a plain loop by sync_thread.hpp,
# nothing of theirs edited) with this folder's harness into a temporary folder, then runs it
# RUNS times for SECONDS each on CPU core CORE, each run followed by ours on the same core
# (`pks-bench-core DIR --search-only` of the build in PKS_BUILD, default build: make bench
# builds it), and prints every rate, the medians and the ratios. Alternated, because a shared
# machine's speed drifts by tens of percent within minutes.
#
# usage: tools/bench-original/run.sh ROS_PREDIKCS_DIR [SECONDS=3] [RUNS=5] [CORE=1]
# (make bench-original ORIGINAL=DIR builds ours first.) Installs the Debian packages it misses
# (tools/deps.sh build bench-original). PrediKCT: run-kct.sh.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
src=${1:?usage: tools/bench-original/run.sh ROS_PREDIKCS_DIR [SECONDS] [RUNS] [CORE]}
seconds=${2:-3}
runs=${3:-5}
core=${4:-1}
for f in src/search/voo_bandit.cpp src/states/config_sample.cpp include/predikcs/search/voo_bandit.h; do
  [ -f "$src/$f" ] || { echo "run.sh: $src/$f not found: not a checkout of hri-ironlab/ros-predikcs" >&2; exit 2; }
done
. "$here/common.sh"
flags="$their_flags -I$src/include"
echo "building their search (g++ -O2 -DNDEBUG) into $out ..."
for f in search/reward_calculator search/voo_bandit states/robot_model user_models/user_model \
         user_models/goal_classifier_user_model; do
  g++ $flags -c "$src/src/$f.cpp" -o "$out/$(basename $f).o"
done
g++ $flags -include "$here/sync_thread.hpp" -c "$src/src/states/config_sample.cpp" -o "$out/config_sample.o"
g++ $flags -c "$here/bench_original.cpp" -o "$out/bench_original.o"
g++ "$out"/*.o -o "$out/pks-bench-original" $their_libs
i=0
while [ $i -lt "$runs" ]; do
  line=$(taskset -c "$core" "$out/pks-bench-original" "$urdf" "$seconds" 2>/dev/null)
  echo "original: $line"
  echo "original $(echo "$line" | sed -n 's/^arms_per_s=\([0-9.]*\) .*/\1/p')" >> "$log"
  taskset -c "$core" "$ours" "$out/ours" --search-only 2>&1 |
    sed -n 's/^PrediKCS search, \([a-z0-9]*\) variant[^:]*: \([0-9]*\) arms.*/\1 \2/p' |
    while read -r v r; do echo "ours $v: $r arms/s"; echo "$v-variant $r" >> "$log"; done
  i=$((i + 1))
done
medians arms/s 1
