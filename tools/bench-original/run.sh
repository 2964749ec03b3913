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
# (tools/deps.sh build bench-original).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
"$here/../deps.sh" build bench-original
src=${1:?usage: tools/bench-original/run.sh ROS_PREDIKCS_DIR [SECONDS] [RUNS] [CORE]}
seconds=${2:-3}
runs=${3:-5}
core=${4:-1}
urdf=${PKS_FETCH_URDF:-$here/../../../shared/robots/fetch/fetch.urdf}
for f in src/search/voo_bandit.cpp src/states/config_sample.cpp include/predikcs/search/voo_bandit.h; do
  [ -f "$src/$f" ] || { echo "run.sh: $src/$f not found: not a checkout of hri-ironlab/ros-predikcs" >&2; exit 2; }
done
[ -f "$urdf" ] || { echo "run.sh: no Fetch URDF at $urdf (set PKS_FETCH_URDF)" >&2; exit 2; }
ours=${PKS_BUILD:-$here/../../build}/bin/pks-bench-core
[ -x "$ours" ] || { echo "run.sh: $ours not built (make bench, or set PKS_BUILD)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
flags="-std=c++17 -O2 -DNDEBUG -w -include cmath -I$here -I$src/include -I/usr/include/eigen3"
echo "building their search (g++ -O2 -DNDEBUG) into $out ..."
for f in search/reward_calculator search/voo_bandit states/robot_model user_models/user_model \
         user_models/goal_classifier_user_model; do
  g++ $flags -c "$src/src/$f.cpp" -o "$out/$(basename $f).o"
done
g++ $flags -include "$here/sync_thread.hpp" -c "$src/src/states/config_sample.cpp" -o "$out/config_sample.o"
g++ $flags -c "$here/bench_original.cpp" -o "$out/bench_original.o"
g++ "$out"/*.o -o "$out/pks-bench-original" -lkdl_parser -lurdf -lurdfdom_model -lorocos-kdl \
  -ltinyxml2 -ltinyxml -lpthread
log="$out/rates"
i=0
while [ $i -lt "$runs" ]; do
  line=$(taskset -c "$core" "$out/pks-bench-original" "$urdf" "$seconds" 2>/dev/null)
  echo "original: $line"
  echo "original $(echo "$line" | sed -n 's/^arms_per_s=\([0-9.]*\) .*/\1/p')" >> "$log"
  taskset -c "$core" "$ours" "$out/ours" --search-only 2>&1 |
    sed -n 's/^PrediKCS search, \([a-z0-9]*\) variant[^:]*: \([0-9]*\) arms.*/\1 \2/p' |
    while read -r v r; do echo "ours $v: $r arms/s"; echo "$v $r" >> "$log"; done
  i=$((i + 1))
done
awk '{r[$1, ++n[$1]] = $2}
  function median(k,   i, j, t, m) {
    m = n[k]
    for (i = 1; i <= m; ++i) a[i] = r[k, i]
    for (i = 1; i <= m; ++i) for (j = i + 1; j <= m; ++j) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
    return m % 2 ? a[(m + 1) / 2] : (a[m / 2] + a[m / 2 + 1]) / 2
  }
  END {
    o = median("original")
    printf "original: median %.0f arms/s per core over %d runs\n", o, n["original"]
    split("baseline avx2 avx512", vs, " ")
    for (i = 1; i <= 3; ++i) if (n[vs[i]] > 0) {
      m = median(vs[i])
      printf "ours, %s variant: median %.0f arms/s = %.1fx the original on this machine\n", vs[i], m, m / o
    }
  }' "$log"
