#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Where the PrediKCS search's time goes, per part of a rollout step (docs/benchmarks.md,
"How far from 100x").

Runs `pks-bench-core OUT --profile VARIANT` (the C ABI's search of the long-horizon preset on one
CPU variant) under `perf record -e cpu-clock` (software sampling: no hardware counters needed,
so it works in VMs), maps every sample's address through `addr2line -i` to its chain of inlined
functions, and files it under the first part whose function is on that chain, innermost first
(the lane kernels are inlined into a few large functions, so symbols alone say little).

The bench must be built with debug information and without PIE, so that sample addresses are
the file's addresses (`make profile` does both). Usage:

    profile_lanes.py BENCH OUTDIR [VARIANT ...]   (default: every variant this CPU runs)

Writes OUTDIR/profile-VARIANT.txt (the table) and prints it. Timing is reported, never
asserted."""
import collections
import os
import subprocess
import sys

# (substring of an inlined function's name, part); the first match from the innermost frame out.
PARTS = [
    ("fk_jacobian_lanes", "FK + J (fk_jacobian_lanes)"),
    ("gram6<", "J J^T (gram6)"),
    ("ldl6<", "LDL^T (ldl6)"),
    ("::factor(double const*", "J J^T + LDL^T glue (LaneOps::factor)"),
    ("store_factor", "J J^T + LDL^T glue (LaneOps::factor)"),
    ("joint_step_closed", "plant (LaneOps::plant)"),
    ("plant_step_closed", "plant (LaneOps::plant)"),
    ("::plant(pks::PlantLimits", "plant (LaneOps::plant)"),
    ("twist_toward", "command (twist_toward, goal_model_command)"),
    ("goal_model_command", "command (twist_toward, goal_model_command)"),
    ("::command(", "command (twist_toward, goal_model_command)"),
    ("ldl6_solve_with_nullspace", "eq. 10 (joint_command)"),
    ("joint_command", "eq. 10 (joint_command)"),
    ("jacobian_times", "eq. 10 (joint_command)"),
    ("solve_with_nullspace", "eq. 10 (joint_command)"),
    ("rotation_exp", "reward: rotation_exp"),
    ("rotation_angle", "reward: rotation_angle"),
    ("transition_reward", "reward: the rest"),
    ("apply_twist", "reward: the rest"),
    ("::reward(", "reward: the rest"),
    ("::evaluate(pks::LaneSetup", "evaluate glue (m, damping test)"),
    ("::step(int)", "step glue (loads, stores)"),
    ("normal_of_bits", "normals (LaneOps::normals)"),
    ("Rng::normal", "normals (LaneOps::normals)"),
    ("::normals(unsigned long const*", "normals (LaneOps::normals)"),
    ("words_to_normals", "normals (LaneOps::normals)"),
    ("normal_of", "normals (LaneOps::normals)"),
    ("next_u64", "rng draws (next_u64)"),
    ("draw_normals", "rng draws (next_u64)"),
    ("broadcast", "batch start (begin, broadcast, factor at q0)"),
    ("::begin(pks::LaneSetup", "batch start (begin, broadcast, factor at q0)"),
    ("sample_goal", "batch start: goals (sample_goal)"),
    ("start_lanes", "batch start: the rest"),
    ("::out(int, int, int", "lane results into the arm (out)"),
    ("lanes_out", "lane results into the arm (out)"),
    ("in_cell", "Voronoi (in_cell, dist2)"),
    ("dist2", "Voronoi (in_cell, dist2)"),
    ("voo_unit", "VOO draw (voo_unit)"),
    ("score_arm", "scoring (score_arm)"),
    ("Chain<7>::evaluate", "scalar FK + J + factorization (Chain::evaluate)"),
    ("::fk_jacobian(", "scalar FK + J + factorization (Chain::evaluate)"),
    ("PseudoInverse<", "scalar FK + J + factorization (Chain::evaluate)"),
    ("start_arm", "arm start (start_arm)"),
    ("vatan2", "atan2 called out of line (lanes::vatan2, math::atan2: command or reward)"),
    ("math::atan2", "atan2 called out of line (lanes::vatan2, math::atan2: command or reward)"),
    ("sample_command", "command (twist_toward, goal_model_command)"),
    ("finish_step", "unit state machine"),
    ("rollout_step", "unit state machine"),
    ("run_unit", "unit state machine"),
    ("::search<", "unit state machine"),
    ("pks_search", "unit state machine"),
]


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw).stdout


def profile(bench, out, variant):
    data = os.path.join(out, f"perf-{variant}.data")
    print(f"profile_lanes: $ perf record -e cpu-clock -F 4999 -o {data} -- {bench} {out} --profile {variant}",
          flush=True)
    r = subprocess.run(["perf", "record", "-q", "-e", "cpu-clock", "-F", "4999", "-o", data, "--",
                        bench, out, "--profile", variant])
    if r.returncode != 0:
        print(f"profile_lanes: {variant}: absent on this CPU, or perf failed (exit {r.returncode})")
        return False
    exe = os.path.realpath(bench)
    samples = collections.Counter()
    outside = 0
    for line in run(["perf", "script", "-i", data, "-F", "ip,dso"]).splitlines():
        p = line.split()
        if len(p) < 2:
            continue
        if os.path.realpath(p[1].strip("()")) != exe:
            outside += 1
            continue
        samples[int(p[0], 16)] += 1
    addrs = sorted(samples)
    chains = {}
    # addr2line -i prints, per address, its function and line, then one pair per inlining caller.
    text = run(["addr2line", "-e", exe, "-f", "-i", "-C", "-a"] + [hex(a) for a in addrs])
    cur = None
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("0x"):
            cur = int(lines[i], 16)
            chains[cur] = []
            i += 1
            continue
        chains[cur].append(lines[i])
        i += 2
    parts = collections.Counter()
    unknown = collections.Counter()
    for a, n in samples.items():
        name = None
        for fn in chains.get(a, []):
            for pat, part in PARTS:
                if pat in fn:
                    name = part
                    break
            if name:
                break
        if name is None:
            name = "other"
            unknown[(chains.get(a) or ["?"])[-1][:90]] += n
        parts[name] += n
    total = sum(samples.values())
    rows = [f"profile of pks-bench-core --profile {variant}: {total} samples in the bench, "
            f"{outside} outside it (the kernel, libc)", "", "| part | share of the samples |",
            "| --- | ---: |"]
    for name, n in parts.most_common():
        rows.append(f"| {name} | {100.0 * n / total:.1f}% |")
    rows += ["", "largest 'other' (outermost function):"]
    rows += [f"  {100.0 * n / total:.1f}%  {f}" for f, n in unknown.most_common(6)]
    report = "\n".join(rows) + "\n"
    with open(os.path.join(out, f"profile-{variant}.txt"), "w") as f:
        f.write(report)
    print(report, flush=True)
    return True


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    bench, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    done = [profile(bench, out, v) for v in (sys.argv[3:] or ["avx512", "avx2", "baseline"])]
    return 0 if any(done) else 1


if __name__ == "__main__":
    sys.exit(main())
