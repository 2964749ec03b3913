# SPDX-License-Identifier: MIT
# Shared by run.sh and run-kct.sh (sourced): the packages, the compiler flags for their code,
# our bench's path, a temporary folder, and the medians of a log of "KEY VALUE" lines.
"$here/../deps.sh" build bench-original
urdf=${PKS_FETCH_URDF:-$here/../../../shared/robots/fetch/fetch.urdf}
[ -f "$urdf" ] || { echo "$0: no Fetch URDF at $urdf (set PKS_FETCH_URDF)" >&2; exit 2; }
ours=${PKS_BUILD:-$here/../../build}/bin/pks-bench-core
[ -x "$ours" ] || { echo "$0: $ours not built (make bench, or set PKS_BUILD)" >&2; exit 2; }
# -w: their code's warnings are theirs; -include cmath: a header of theirs forgets it.
their_flags="-std=c++17 -O2 -DNDEBUG -w -include cmath -I$here -I/usr/include/eigen3"
their_libs="-lkdl_parser -lurdf -lurdfdom_model -lorocos-kdl -ltinyxml2 -ltinyxml -lpthread"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
log="$out/log"

# medians LABEL_OF_ORIGINAL UNIT: the median of each key in $log, each of ours against the
# original's; HIGHER=1 when more is better (arms/s), 0 when less is (ms per decision).
medians() {
  awk -v unit="$1" -v higher="$2" '{r[$1, ++n[$1]] = $2}
    function median(k,   i, j, t, m) {
      m = n[k]
      for (i = 1; i <= m; ++i) a[i] = r[k, i]
      for (i = 1; i <= m; ++i) for (j = i + 1; j <= m; ++j) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
      return m % 2 ? a[(m + 1) / 2] : (a[m / 2] + a[m / 2 + 1]) / 2
    }
    END {
      o = median("original")
      printf "original: median %g %s over %d runs\n", o, unit, n["original"]
      for (k in n) if (k != "original") {
        m = median(k)
        printf "ours, %s: median %g %s = %.1fx the original on this machine\n", k, m, unit, higher ? m / o : o / m
      }
    }' "$log"
}
