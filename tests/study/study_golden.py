#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The study's golden test (CTest test study_golden; `make study-golden` regenerates).

Runs a short pks-study (scenarios/study-fetch-paper.scenario, 2 participants, seed 1: both
tasks, every controller of `make study`'s fetch-paper run, the recommended preset included, 44
trials) and compares, per controller, a SHA-256 of its trials (every column of trials.csv but
wall_s, in order; the column `trajectory` is a hash of the bits of every recorded sample) with
the committed tests/study/golden/study-fetch-paper-2p.txt. Any change of
a trajectory, from a commit or from the CPU it runs on, fails until the golden file is
regenerated on purpose (and docs/study.md with it: make study). Python standard library only.

Usage: study_golden.py --study PKS-STUDY --source DIR --out DIR [--golden FILE] [--update]
       study_golden.py --trials TRIALS.CSV --source DIR [--golden FILE]   (no run: checks a
       trials.csv of the same short run, e.g. from another machine or build)
"""
import argparse
import csv
import hashlib
import os
import subprocess
import sys

PARTICIPANTS = 2
SEED = 1
SCENARIO = "scenarios/study-fetch-paper.scenario"
EXCLUDED = {"wall_s"}  # the only column that depends on the machine's speed


def checksums(trials_csv):
    """[(controller, trials, sha256 of the rows, sha256 of the trajectory column)] in the order
    the controllers first appear. The second tells a change of this controller's trajectories
    from a change of its metrics alone: hea counts errors above a threshold pooled over every
    controller's trials, so one controller's change moves the others' hea too."""
    with open(trials_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "trajectory" not in rows[0]:
        sys.exit(f"study_golden: {trials_csv} has no trials or no trajectory column")
    cols = [c for c in rows[0].keys() if c not in EXCLUDED]
    order, h, ht, n = [], {}, {}, {}
    for r in rows:
        c = r["controller"]
        if c not in h:
            order.append(c)
            h[c] = hashlib.sha256()
            ht[c] = hashlib.sha256()
            n[c] = 0
        h[c].update((",".join(r[k] for k in cols) + "\n").encode())
        ht[c].update((r["trajectory"] + "\n").encode())
        n[c] += 1
    return [(c, n[c], h[c].hexdigest(), ht[c].hexdigest()) for c in order], cols


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", help="the pks-study program")
    ap.add_argument("--source", required=True, help="the source tree (scenarios/)")
    ap.add_argument("--out", help="folder for the run")
    ap.add_argument("--trials", help="check this trials.csv instead of running pks-study")
    ap.add_argument("--golden", help="default: SOURCE/tests/study/golden/study-fetch-paper-2p.txt")
    ap.add_argument("--update", action="store_true", help="write the golden file from this run")
    a = ap.parse_args()
    golden = a.golden or os.path.join(a.source, "tests", "study", "golden", "study-fetch-paper-2p.txt")
    if a.trials:
        if a.update:
            sys.exit("study_golden: --update needs a run (--study, --out), not --trials")
        trials = a.trials
    else:
        if not a.study or not a.out:
            sys.exit("study_golden: --study and --out (or --trials)")
        cmd = [a.study, "--scenario", os.path.join(a.source, SCENARIO), "--participants",
               str(PARTICIPANTS), "--seed", str(SEED), "--jobs", "2", "--no-progress",
               "--no-report", "--out", a.out]
        print("study_golden: $ " + " ".join(cmd), flush=True)
        r = subprocess.run(cmd)
        if r.returncode != 0:
            sys.exit(f"study_golden: pks-study failed ({r.returncode})")
        trials = os.path.join(a.out, "trials.csv")
    got, cols = checksums(trials)
    lines = [f"{c} {n} {d} {t}" for c, n, d, t in got]
    if a.update:
        os.makedirs(os.path.dirname(golden), exist_ok=True)
        with open(golden, "w") as f:
            f.write("# Golden checksums of the study's trials, per controller: trials, SHA-256 of\n")
            f.write("# their trials.csv rows without wall_s (columns: " + ",".join(cols) + "),\n")
            f.write("# SHA-256 of their trajectory column alone.\n")
            f.write(f"# From: pks-study --scenario {SCENARIO} --participants {PARTICIPANTS} "
                    f"--seed {SEED}\n")
            f.write("# Regenerate on purpose, after a change of results: make study-golden "
                    "(then make study for docs/study.md).\n")
            for l in lines:
                f.write(l + "\n")
        print(f"study_golden: wrote {golden}")
        for l in lines:
            print("  " + l)
        return 0
    if not os.path.exists(golden):
        sys.exit(f"study_golden: no golden file {golden} (make study-golden writes it)")
    want = {}
    for l in open(golden):
        if l.strip() and not l.startswith("#"):
            c, n, d, t = l.split()
            want[c] = (int(n), d, t)
    bad = []
    for c, n, d, t in got:
        if c not in want:
            bad.append(f"{c}: not in the golden file")
        elif want[c] != (n, d, t):
            what = ("its trajectories changed" if want[c][2] != t else
                    "same trajectories, other metrics (e.g. hea, whose threshold pools every "
                    "controller's errors)")
            bad.append(f"{c}: {what}: {n} trials, {d[:16]}..., golden {want[c][0]} trials, "
                       f"{want[c][1][:16]}...")
        else:
            print(f"study_golden: ok   {c} ({n} trials)")
    for c in want:
        if c not in {g[0] for g in got}:
            bad.append(f"{c}: in the golden file, not in this run")
    if bad:
        for b in bad:
            print("study_golden: DIFFERS " + b)
        print("study_golden: FAILED: the study's trajectories are not the golden ones "
              f"({trials} against {golden}).\n"
              "  A bug, or a CPU or build whose results are not the same bits, must be fixed.\n"
              "  If the change of results is intended: `make study-golden` (tests/study/"
              "study_golden.py --update) rewrites the golden file, and `make study` the figures "
              "for docs/study.md's tables; commit both.")
        return 1
    print(f"study_golden: all {len(got)} controllers match the golden file")
    return 0


if __name__ == "__main__":
    sys.exit(main())
