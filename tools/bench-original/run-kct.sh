#!/bin/sh
# SPDX-License-Identifier: MIT
# The authors' PrediKCT measured on this machine (docs/benchmarks.md, "The original measured on
# this machine"). Their code is not in this repository: give a checkout of
# https://github.com/hri-ironlab/predikct. Builds its five tree sources (-O2 -DNDEBUG, nothing
# of theirs edited; not their driver, whose defect crashes it at start) with this folder's
# harness into a temporary folder, then measures DECISIONS decisions RUNS times on CPU core
# CORE, each run followed by ours on the same core (`pks-bench-core DIR`, whose PrediKCT line
# is the C ABI's decision in the variant it chooses), and prints the medians and the ratio.
#
# usage: tools/bench-original/run-kct.sh PREDIKCT_DIR [DECISIONS=500] [RUNS=3] [CORE=1]
# (make bench-original ORIGINAL_KCT=DIR builds ours first.)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
src=${1:?usage: tools/bench-original/run-kct.sh PREDIKCT_DIR [DECISIONS] [RUNS] [CORE]}
decisions=${2:-500}
runs=${3:-3}
core=${4:-1}
for f in src/motion_candidate_node.cpp src/user_prediction_node.cpp include/predikct/tree_node.h; do
  [ -f "$src/$f" ] || { echo "run-kct.sh: $src/$f not found: not a checkout of hri-ironlab/predikct" >&2; exit 2; }
done
. "$here/common.sh"
flags="$their_flags -I$src/include"
echo "building their tree (g++ -O2 -DNDEBUG) into $out ..."
for f in motion_candidate_node reward_calculator robot_model user_model user_prediction_node; do
  g++ $flags -c "$src/src/$f.cpp" -o "$out/$f.o"
done
g++ $flags -c "$here/bench_original_kct.cpp" -o "$out/bench_original_kct.o"
g++ "$out"/*.o -o "$out/pks-bench-original-kct" $their_libs
i=0
while [ $i -lt "$runs" ]; do
  line=$(taskset -c "$core" "$out/pks-bench-original-kct" "$urdf" "$decisions" 2>/dev/null)
  echo "original: $line"
  echo "original $(echo "$line" | sed -n 's/^decision_ms_median=\([0-9.]*\) .*/\1/p')" >> "$log"
  r=$(taskset -c "$core" "$ours" "$out/ours" 2>&1 |
      sed -n 's/^PrediKCT decision: median \([0-9.]*\) us (\([a-z0-9]*\)).*/\2 \1/p')
  echo "ours: ${r#* } us (${r%% *})"
  echo "${r%% *}-variant $(awk -v u="${r#* }" 'BEGIN {print u / 1000}')" >> "$log"
  i=$((i + 1))
done
medians "ms per decision" 0
