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

    profile_lanes.py BENCH OUTDIR [VARIANT ...] [--count PKS_COUNT_INSNS]
        (default: every variant this CPU runs; with --count, only the widest is counted)

Writes OUTDIR/profile-VARIANT.txt (the table) and prints it. With --count, also counts the
instructions of each variant's steady-state search (`pks-bench-core OUT --count VARIANT` under
pks-count-insns, which single-steps it: exact, no hardware counters needed, a few minutes per
variant), files them under the same parts, and with the core's clock (dependent additions)
estimates instructions per cycle, per part and in all: OUTDIR/insns-VARIANT-table.txt. Timing
is reported, never asserted."""
import collections
import os
import re
import subprocess
import sys

# (substring of an inlined function's name, part); the first match from the innermost frame out.
PARTS = [
    ("fk_jacobian_lanes", "FK + J (fk_jacobian_lanes)"),
    ("gram6<", "J J^T (gram6)"),
    ("ldl6<", "LDL^T (ldl6)"),
    ("::factor(double const*", "J J^T + LDL^T glue (LaneOps::factor)"),
    ("store_factor", "J J^T + LDL^T glue (LaneOps::factor)"),
    ("joints_step_closed", "plant (LaneOps::plant)"),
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
    ("normals_from_rng", "normals (LaneOps::normals)"),
    ("normal_of", "normals (LaneOps::normals)"),
    ("next_u64", "rng draws (next_u64, RngJump, Rng::advance in lanes)"),
    ("Rng::advance", "rng draws (next_u64, RngJump, Rng::advance in lanes)"),
    ("RngJump", "rng draws (next_u64, RngJump, Rng::advance in lanes)"),
    ("draw_normals", "rng draws (next_u64, RngJump, Rng::advance in lanes)"),
    ("broadcast", "batch start (begin, broadcast, factor at q0)"),
    ("::begin(pks::LaneSetup", "batch start (begin, broadcast, factor at q0)"),
    ("sample_goal", "batch start: goals (sample_goal)"),
    ("start_lanes", "batch start: the rest"),
    ("::out(int, int, int", "lane results into the arm (out)"),
    ("lanes_out", "lane results into the arm (out)"),
    ("in_cell", "Voronoi (in_cell, dist2)"),
    ("dist2", "Voronoi (in_cell, dist2)"),
    ("voo_unit", "VOO draw (voo_unit, voo_draw_unit: live, guessed, replayed)"),
    ("voo_draw_unit", "VOO draw (voo_unit, voo_draw_unit: live, guessed, replayed)"),
    ("voo_replay_unit", "VOO draw (voo_unit, voo_draw_unit: live, guessed, replayed)"),
    ("next_target", "VOO draw (voo_unit, voo_draw_unit: live, guessed, replayed)"),
    ("take_ahead", "lane results into the arm (out)"),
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


def classify(exe, counts):
    """Files each address's count under its part (PARTS); returns (parts, unknown outermost)."""
    addrs = sorted(counts)
    chains = {}
    # addr2line -i prints, per address, its function and line, then one pair per inlining caller.
    text = run(["addr2line", "-e", exe, "-f", "-i", "-C", "-a"] + [hex(a) for a in addrs]) if addrs else ""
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
    for a, n in counts.items():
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
    return parts, unknown


# Instruction kinds by mnemonic (objdump's AT&T names), the first match; "fp" are the IEEE
# operations that a flop count counts (add, sub, mul, div, sqrt; min and max; fused multiply-add
# twice).
KINDS = [
    ("fp", re.compile(r"^v?(add|sub|mul|div|sqrt|min|max)[ps][sd]$|^vfn?m(add|sub)")),
    ("compare, mask", re.compile(r"^v?p?cmp|^k|^vpmov[qd]2m|^vpmovm2|^v?movmsk|^v?u?comis|^vptest|^vfpclass")),
    ("select (blend)", re.compile(r"^v(p?blend|pternlog)")),
    ("conversion, rounding", re.compile(r"^v?cvt|^v?round|^vrndscale|^vgetexp|^vgetmant|^vscalef")),
    ("broadcast, shuffle", re.compile(r"^v(p?broadcast|perm|shuf|unpck|insert|extract|p?align|movddup)")),
    ("vector logic, integer", re.compile(r"^v(p|andn?p|orp|xorp)")),
    ("load, store, move", re.compile(r"^v?mov|^lea|^push|^pop|^xchg")),
    ("branch, call", re.compile(r"^(j|call|ret|jmp)")),
    ("scalar integer", re.compile(r"^(add|sub|inc|dec|imul|mul|shl|shr|sar|rol|ror|and|or|xor|not|neg|cmp|test|set|cmov|bt|tzcnt|lzcnt|popcnt|sbb|adc|cdq|cqo|movabs|rorx|shlx|shrx|sarx|andn|blsr)")),
]


def width(mnemonic, operands):
    """Doubles per instruction of an "fp" mnemonic: 8, 4, 2 or 1."""
    if mnemonic.endswith(("sd", "ss")) and "zmm" not in operands and "ymm" not in operands:
        return 1
    return 8 if "zmm" in operands else 4 if "ymm" in operands else 2


def kinds(exe, counts):
    """Instructions by kind (KINDS) and the doubles their fp operations compute ("lane flops")."""
    by_kind = collections.Counter()
    flops = 0
    want = set(counts)
    for line in run(["objdump", "-d", "--no-show-raw-insn", exe]).splitlines():
        p = line.split("\t")
        if len(p) < 2 or not p[0].strip().endswith(":"):
            continue
        try:
            a = int(p[0].strip()[:-1], 16)
        except ValueError:
            continue
        if a not in want:
            continue
        ins = p[1].split(None, 1)
        mn = ins[0] if ins else "?"
        ops = ins[1] if len(ins) > 1 else ""
        kind = next((k for k, rx in KINDS if rx.search(mn)), "other")
        by_kind[kind] += counts[a]
        if kind == "fp":
            flops += counts[a] * width(mn, ops) * (2 if mn.startswith("vfm") or mn.startswith("vfnm") else 1)
    return by_kind, flops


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
    parts, unknown = classify(exe, samples)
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
    return parts


def count(bench, counter, out, variant, time_parts):
    """Instructions per arm of VARIANT's steady-state search, per part, by pks-count-insns; with
    the time profile's shares (time_parts) and the core's clock, instructions per cycle."""
    txt = os.path.join(out, f"insns-{variant}.txt")
    cmd = [counter, txt, bench, out, "--count", variant]
    print(f"profile_lanes: $ {' '.join(cmd)}   (single-stepping: a few minutes)", flush=True)
    r = subprocess.run(cmd, stdout=subprocess.PIPE, text=True)
    if r.returncode != 0:
        print(f"profile_lanes: counting {variant} failed (exit {r.returncode})")
        return False
    n = arms = steps = ns_arm = ghz = None
    for line in r.stdout.splitlines():
        w = line.split()
        if line.startswith("instructions "):
            n = int(w[1])
        elif line.startswith("count region:") and w[-1] == "steps":
            arms, steps = int(w[4]), int(w[6])
        elif line.startswith("count region:") and "ns per arm" in line:
            ns_arm = float(w[2])
        elif line.startswith("core clock:"):
            ghz = float(w[2])
    if not (n and arms and ns_arm and ghz):
        print(f"profile_lanes: unexpected output of the count:\n{r.stdout}")
        return False
    counts = collections.Counter()
    with open(txt) as f:
        for line in f:
            a, c = line.split()
            counts[int(a, 16)] += int(c)
    parts, _ = classify(os.path.realpath(bench), counts)
    total = sum(counts.values())
    cycles = ns_arm * ghz
    ttotal = sum(time_parts.values()) if time_parts else 0
    rows = [f"instructions of pks-bench-core --count {variant} (the search's steady state, {arms} arms): "
            f"{n / arms:,.0f} per arm; {ns_arm:,.0f} ns per arm at {ghz:.2f} GHz = {cycles:,.0f} cycles: "
            f"**{n / arms / cycles:.2f} instructions per cycle**", "",
            "| part | instructions per arm | share of instructions | share of time (profile above) | "
            "instructions per cycle (estimate) |", "| --- | ---: | ---: | ---: | ---: |"]
    for name, c in parts.most_common():
        tshare = time_parts.get(name, 0) / ttotal if ttotal else 0.0
        ipc = f"{c / arms / (tshare * cycles):.2f}" if tshare > 0.005 else "-"
        rows.append(f"| {name} | {c / arms:,.0f} | {100.0 * c / total:.1f}% | "
                    f"{100.0 * tshare:.1f}% | {ipc} |")
    by_kind, flops = kinds(os.path.realpath(bench), counts)
    rows += ["", f"by kind (objdump's mnemonics; {steps:,} rollout steps in the region, "
             f"{steps / arms:.0f} per arm): the fp operations compute {flops / steps:,.0f} doubles "
             f"per rollout step (every lane of a vector counted, idle ones too)", "",
             "| kind | instructions per arm | share |", "| --- | ---: | ---: |"]
    for name, c in by_kind.most_common():
        rows.append(f"| {name} | {c / arms:,.0f} | {100.0 * c / total:.1f}% |")
    report = "\n".join(rows) + "\n"
    with open(os.path.join(out, f"insns-{variant}-table.txt"), "w") as f:
        f.write(report)
    print(report, flush=True)
    return True


def main():
    args = sys.argv[1:]
    counter = None
    if "--count" in args:
        i = args.index("--count")
        if i + 1 >= len(args):
            print(__doc__, file=sys.stderr)
            return 2
        counter = args[i + 1]
        del args[i:i + 2]
    if len(args) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    bench, out = args[0], args[1]
    os.makedirs(out, exist_ok=True)
    ok = False
    counted = False
    for v in (args[2:] or ["avx512", "avx2", "baseline"]):
        parts = profile(bench, out, v)
        ok = ok or bool(parts)
        # Without a list of variants, only the widest this CPU runs is counted (the slow part).
        if parts and counter and (args[2:] or not counted):
            ok = count(bench, counter, out, v, parts) and ok
            counted = True
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
