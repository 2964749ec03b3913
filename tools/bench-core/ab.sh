#!/bin/sh
# SPDX-License-Identifier: MIT
# Two commits' search throughput alternated on one core, the way docs/benchmarks.md compares a
# change with the tree before it: a shared machine's speed drifts by tens of percent within
# minutes, so only the ratio of runs made back to back means something. Builds each commit
# (Release, pks-bench-core only) in a worktree in a temporary folder, then PAIRS times runs
# `pks-bench-core DIR --profile VARIANT` (10 searches of 7 x 400,000 units) of A, then of B, on
# core CORE, and prints each binary's median of its 10 rates, each pair's ratio B / A, the
# median of the pairs and in how many B was ahead.
#
# usage: tools/bench-core/ab.sh A B [PAIRS=10] [VARIANT=avx512] [CORE=1]
#   A, B: commits (anything git rev-parse takes); VARIANT: baseline, avx2 or avx512
# (~1 minute per 5 pairs after the two builds.)
set -eu
a=${1:?usage: tools/bench-core/ab.sh A B [PAIRS] [VARIANT] [CORE]}
b=${2:?usage: tools/bench-core/ab.sh A B [PAIRS] [VARIANT] [CORE]}
pairs=${3:-10}
variant=${4:-avx512}
core=${5:-1}
top=$(git rev-parse --show-toplevel 2>/dev/null) || { echo "ab.sh: needs a git checkout (it makes worktrees)" >&2; exit 2; }
ra=$(git -C "$top" rev-parse --verify "$a^{commit}") || { echo "ab.sh: '$a' is not a commit" >&2; exit 2; }
rb=$(git -C "$top" rev-parse --verify "$b^{commit}") || { echo "ab.sh: '$b' is not a commit" >&2; exit 2; }
tmp=$(mktemp -d /tmp/pks-ab.XXXXXX)
cleanup() {
  git -C "$top" worktree remove --force "$tmp/a" 2>/dev/null || true
  git -C "$top" worktree remove --force "$tmp/b" 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT INT TERM
git -C "$top" worktree add --detach "$tmp/a" "$ra" >/dev/null
git -C "$top" worktree add --detach "$tmp/b" "$rb" >/dev/null
for w in a b; do
  echo "building $w ($(git -C "$tmp/$w" log -1 --format=%h)) (Release, pks-bench-core) ..."
  cmake -S "$tmp/$w" -B "$tmp/$w/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$tmp/$w/build" -j 2 --target pks-bench-core >/dev/null
done
mkdir -p "$tmp/out"
: > "$tmp/rates"
i=0
while [ "$i" -lt "$pairs" ]; do
  for w in a b; do
    taskset -c "$core" "$tmp/$w/build/bin/pks-bench-core" "$tmp/out" --profile "$variant" > "$tmp/run" 2>&1 ||
      { cat "$tmp/run" >&2; exit 2; }
    sed -n 's/.* variant: \([0-9]*\) arms\/s.*/\1/p' "$tmp/run" | sort -n |
      awk -v w="$w" '{r[NR] = $1} END {if (NR != 10) exit 1; print w, (r[5] + r[6]) / 2}' >> "$tmp/rates" ||
      { echo "ab.sh: $w printed no 10 rates" >&2; exit 2; }
  done
  i=$((i + 1))
  tail -2 "$tmp/rates" | tr '\n' ' ' | awk -v i="$i" '{printf "pair %d: A %.0f, B %.0f arms/s, B/A %.3f\n", i, $2, $4, $4 / $2}'
done
/usr/bin/python3 - "$tmp/rates" "$variant" <<'EOF'
import statistics, sys
rates = {'a': [], 'b': []}
for line in open(sys.argv[1]):
    w, r = line.split()
    rates[w].append(float(r))
pairs = [y / x for x, y in zip(rates['a'], rates['b'])]
ahead = sum(1 for p in pairs if p > 1.0)
print('%s: A median %.0f, B median %.0f arms/s; the median of the %d pairs B/A %.3f, B ahead in %d'
      % (sys.argv[2], statistics.median(rates['a']), statistics.median(rates['b']), len(pairs),
         statistics.median(pairs), ahead))
EOF
