#!/bin/sh
# SPDX-License-Identifier: MIT
# An upper bound, not a build to ship: how much faster the AVX-512 search would be if the three
# changes left that alter results were all made and cost nothing (docs/benchmarks.md, "What
# this says about the goal"). Two worktrees of HEAD in a temporary folder: `base`, as committed,
# and `levers`, with
#   1. fused multiply-adds wherever g++ finds them (-ffp-contract=fast for every variant: the
#      variants' results would differ, which a shipped build may not do);
#   2. the rollouts' rng words nearly free (no jump past a rollout's words, one word instead; the
#      lanes' words a Weyl sequence from each lane's state: what a counter-based generator per
#      rollout would cost at best);
#   3. the normals' central branch nearly free ((u - 0.5) x 2.5 for the rational function: what
#      a cheaper generator of normals would cost at best; the tails are kept).
# Each is built (Release, pks-bench-core only) and run alternately RUNS times on core CORE
# (`pks-bench-core DIR --search-only`); prints each rate, the medians and the ratio. The edits
# are made by exact text replacement and the script stops if the code they expect has moved.
#
# usage: tools/bench-core/levers.sh [RUNS=5] [CORE=1]   (make bench-levers; ~2 minutes)
set -eu
runs=${1:-5}
core=${2:-1}
top=$(git rev-parse --show-toplevel 2>/dev/null) || { echo "levers.sh: needs a git checkout (it makes worktrees of HEAD)" >&2; exit 2; }
tmp=$(mktemp -d /tmp/pks-levers.XXXXXX)
cleanup() {
  git -C "$top" worktree remove --force "$tmp/base" 2>/dev/null || true
  git -C "$top" worktree remove --force "$tmp/levers" 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT INT TERM
for w in base levers; do git -C "$top" worktree add --detach "$tmp/$w" HEAD >/dev/null; done
/usr/bin/python3 - "$tmp/levers" <<'EOF'
import sys
root = sys.argv[1]
def edit(path, old, new):
    p = root + '/' + path
    s = open(p).read()
    if s.count(old) != 1:
        sys.exit('levers.sh: %s no longer has the line it edits:\n%s' % (path, old))
    open(p, 'w').write(s.replace(old, new))
edit('CMakeLists.txt', 'set(PKS_FP_FLAGS -ffp-contract=off -fno-math-errno)',
     'set(PKS_FP_FLAGS -ffp-contract=fast -fno-math-errno)')
edit('core/include/pks/rollout_lanes.hpp',
     '      const lanes::UMask w = Rng::advance(s);\n',
     '      const lanes::UMask w = (s[0] += 0x9e3779b97f4a7c15ULL);\n')
edit('core/include/pks/rollout_lanes.hpp',
     '    jump_.apply(rng);\n',
     '    rng->next_u64();\n')
edit('core/include/pks/rollout_lanes.hpp',
     '      lanes::store(normal[k], Rng::NormalCoefficients::central(u));\n',
     '      lanes::store(normal[k], (u - 0.5) * 2.5);\n')
EOF
for w in base levers; do
  echo "building $w (Release, pks-bench-core) ..."
  cmake -S "$tmp/$w" -B "$tmp/$w/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$tmp/$w/build" -j 2 --target pks-bench-core >/dev/null
done
mkdir -p "$tmp/out"
i=0
: > "$tmp/rates"
while [ "$i" -lt "$runs" ]; do
  for w in base levers; do
    r=$(taskset -c "$core" "$tmp/$w/build/bin/pks-bench-core" "$tmp/out" --search-only 2>&1 |
        sed -n 's/.*avx512 variant: \([0-9]*\) arms\/s.*/\1/p')
    [ -n "$r" ] || { echo "levers.sh: no avx512 rate (this CPU has no AVX-512?)" >&2; exit 2; }
    echo "run $((i + 1)) $w: $r arms/s"
    echo "$w $r" >> "$tmp/rates"
  done
  i=$((i + 1))
done
/usr/bin/python3 - "$tmp/rates" <<'EOF'
import statistics, sys
rates = {}
for line in open(sys.argv[1]):
    w, r = line.split()
    rates.setdefault(w, []).append(float(r))
b, l = statistics.median(rates['base']), statistics.median(rates['levers'])
pairs = [y / x for x, y in zip(rates['base'], rates['levers'])]
print('median: base %.0f, levers %.0f arms/s: %.3fx (pairs %s)'
      % (b, l, l / b, ', '.join('%.3f' % p for p in pairs)))
print('the median of the pairs: %.3fx' % statistics.median(pairs))
EOF
