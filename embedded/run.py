#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The embedded check: builds the Cortex-M7 firmware, runs it in qemu, compares it with the host.

Steps (each failure ends the run with a non-zero status):
  1. configure and build embedded/ with cmake/arm-none-eabi.cmake into --build (the library's
     core/, robots and capi/ with -fno-exceptions -fno-rtti -Werror -Wconversion
     -Wdouble-promotion; the build itself refuses a firmware with allocation symbols);
  2. prove that symbol check can fail (it must refuse the pks-fixture-malloc firmware);
  3. run the firmware in qemu-system-arm -M mps2-an500 with the instruction-counting plugin;
  4. run the host twins (--host-bin) and compare: the firmware's lines must equal
     pks-embedded-host-scalar's bit for bit; pks-embedded-host (the normal host build) is
     compared too and its agreement reported;
  5. measure: flash and RAM from the linker map, stack from gcc's -fstack-usage/-fcallgraph-info
     and from stack painting on the target, instructions per call from the plugin;
  6. --check-goals: fail when a goal of the issue is missed; --report FILE: write the report.
Python standard library only (/usr/bin/python3).
"""
import argparse
import bisect
import collections
import os
import re
import shutil
import statistics
import struct
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# The marker functions of firmware/main.cpp, in the plugin's mark order (0 = begin, then one end
# marker per pks_scenario::Call).
CALLS = ["pks_config_default", "pks_init", "pks_set_goals", "pks_fk", "pks_step(budget)",
         "pks_step(fast path)", "pks_search(1 unit)", "pks_get_diagnostics",
         "pks_step(budget, sns)", "pks_step(fast path, sns)", "pks_search(1 unit, sns)"]
MARKS = ["fw_mark_begin", "fw_mark_end_config", "fw_mark_end_init", "fw_mark_end_goals",
         "fw_mark_end_fk", "fw_mark_end_step", "fw_mark_end_fast", "fw_mark_end_unit",
         "fw_mark_end_diag", "fw_mark_end_step_sns", "fw_mark_end_fast_sns",
         "fw_mark_end_unit_sns"]
FAST, UNIT, STEP = 5, 6, 4  # indexes into CALLS
# The same calls in the runs of the recommended preset (PKS_PRESET_PREDIKCS: the executor on).
STEP_SNS, FAST_SNS, UNIT_SNS = 8, 9, 10
SNS_CALLS = (STEP_SNS, FAST_SNS, UNIT_SNS)

GOALS = {
    "ram": 128 * 1024,      # bytes: controller memory + stack of the mcu controller
    "flash": 128 * 1024,    # bytes: the library's code and constants (with what it pulls in)
    "stack": 4 * 1024,      # bytes: deepest public call
    "fast": 10000,          # instructions: one fast-path pks_step (the executor off)
    "fast_sns": 12000,      # instructions: one fast-path pks_step, recommended preset (executor on)
}
UNIT_KINDS = {"R": "rollout step", "C": "rollout step that completes an arm (and scores it)",
              "E": "re-evaluation of a stored arm", "O": "VOO draw of a new arm, or a skipped slot"}


def fail(msg):
    print("embedded: FAIL " + msg, file=sys.stderr)
    sys.exit(1)


def run(cmd, **kw):
    print("embedded: $ " + " ".join(cmd), flush=True)
    return subprocess.run(cmd, **kw)


def tool(name):
    path = shutil.which(name)
    if path is None:
        fail(f"{name} not found: run tools/deps.sh embedded (make embedded installs it)")
    return path


# ------------------------------------------------------------------------------------------
# 1-3: build and run

def build(args):
    tool("arm-none-eabi-gcc")
    if not os.path.exists(os.path.join(args.build, "CMakeCache.txt")):
        r = run(["cmake", "-S", HERE, "-B", args.build, "-DCMAKE_BUILD_TYPE=Release",
                 "-DCMAKE_TOOLCHAIN_FILE=" + os.path.join(ROOT, "cmake", "arm-none-eabi.cmake")])
        if r.returncode != 0:
            fail("configuring the firmware build")
    r = run(["cmake", "--build", args.build, "-j", str(args.jobs)])
    if r.returncode != 0:
        fail("building the firmware (a -Werror warning, or the symbol check)")


def check_fixture(args):
    # The build ran the check after linking; a failed check may leave the firmware behind, so
    # it is run again here on what is about to be tested.
    r = subprocess.run([os.path.join(HERE, "check_elf_symbols.sh"), tool("arm-none-eabi-nm"),
                        os.path.join(args.build, "pks-firmware.elf")], capture_output=True, text=True)
    if r.returncode != 0:
        fail(r.stdout + r.stderr)
    print("embedded: " + r.stdout.strip())
    fixture = os.path.join(args.build, "pks-fixture-malloc.elf")
    r = subprocess.run([os.path.join(HERE, "check_elf_symbols.sh"), tool("arm-none-eabi-nm"),
                        fixture], capture_output=True, text=True)
    if r.returncode != 1 or not re.search(r"^\s+malloc$", r.stderr, re.M):
        fail("check_elf_symbols.sh did not refuse the firmware that calls malloc:\n" + r.stdout + r.stderr)
    print("embedded: ok   the symbol check refuses a firmware that calls malloc")


def symbols(elf):
    """name -> (address without the Thumb bit, size, type) of the defined symbols."""
    out = subprocess.run([tool("arm-none-eabi-nm"), "-S", "--defined-only", elf],
                         capture_output=True, text=True, check=True).stdout
    syms = {}
    for line in out.splitlines():
        p = line.split()
        if len(p) == 4:
            syms[p[3]] = (int(p[0], 16) & ~1, int(p[1], 16), p[2])
        elif len(p) == 3:
            syms[p[2]] = (int(p[0], 16) & ~1, 0, p[1])
    return syms


def run_firmware(args):
    elf = os.path.join(args.build, "pks-firmware.elf")
    syms = symbols(elf)
    marks = []
    for m in MARKS:
        if m not in syms:
            fail(f"marker {m} missing from the firmware")
        marks.append("mark=%#x" % syms[m][0])
    icount = os.path.join(args.build, "icount.txt")
    profile = os.path.join(args.build, "profile.txt")
    cmd = [tool("qemu-system-arm"), "-M", "mps2-an500", "-nographic", "-monitor", "none",
           "-serial", "none", "-semihosting-config", "enable=on,target=native"]
    if args.plugin:
        cmd += ["-plugin", ",".join([args.plugin, "out=" + icount, "profile=" + profile] + marks)]
    cmd += ["-kernel", elf]
    path = os.path.join(args.build, "target.txt")
    rc = run_watched(cmd, path, args.first_output_timeout, args.qemu_timeout)
    text = open(path).read()
    if rc != 0:
        fail(f"the firmware exited with {rc} (3: a fault); its output:\n" + text[-3000:])
    return text


def run_watched(cmd, path, first_s, total_s):
    """Runs cmd with its stdout in path; stops it (and fails with a message saying so) when it
    has printed nothing after first_s seconds, or is still running after total_s. qemu's TCG
    runs anywhere, but its speed does not: a firmware that hangs before its first line (a fault
    loop, a semihosting call qemu does not answer) is stopped early, not after the whole
    timeout."""
    print("embedded: $ " + " ".join(cmd), flush=True)
    t0 = time.monotonic()
    with open(path, "w") as out:
        p = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        try:
            while True:
                try:
                    return p.wait(timeout=0.2)
                except subprocess.TimeoutExpired:
                    pass
                dt = time.monotonic() - t0
                if dt >= first_s and os.path.getsize(path) == 0:
                    stop(p)
                    fail(f"the firmware printed nothing in {first_s:.0f} s under qemu "
                         f"(--first-output-timeout): stopped; {path} is empty")
                if dt >= total_s:
                    stop(p)
                    fail(f"the firmware still ran after {total_s:.0f} s (--qemu-timeout): stopped; "
                         f"the last of its output:\n" + open(path).read()[-3000:])
        finally:
            if p.poll() is None:
                stop(p)


def stop(p):
    p.terminate()
    try:
        p.wait(timeout=5)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()


def run_host(args, name):
    exe = os.path.join(args.host_bin, name)
    if not os.path.exists(exe):
        fail(f"{exe} missing: build the host build first (cmake --build BUILD --target {name})")
    try:
        r = run([exe], capture_output=True, text=True, timeout=600)
    except subprocess.TimeoutExpired:
        fail(f"{name} still ran after 600 s: stopped")
    if r.returncode != 0:
        fail(f"{name} exited with {r.returncode}:\n" + r.stdout[-3000:] + r.stderr)
    with open(os.path.join(args.build, name + ".txt"), "w") as f:
        f.write(r.stdout)
    return r.stdout


# ------------------------------------------------------------------------------------------
# 4: comparison

def compared_lines(text):
    return [l for l in text.splitlines() if not l.startswith("#")]


def hex_double(h):
    return struct.unpack("<d", struct.pack("<Q", int(h, 16)))[0]


def compare(target, host):
    """(identical, lines compared, first differing line index or None, summary of differences)."""
    a, b = compared_lines(target), compared_lines(host)
    first = None
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            first = i
            break
    if first is None and len(a) != len(b):
        first = min(len(a), len(b))
    diff = {"lines": sum(1 for x, y in zip(a, b) if x != y) + abs(len(a) - len(b)),
            "first": None, "max_ulp_first": 0, "max_abs_qd": 0.0, "cycles": 0}
    if first is not None:
        diff["first"] = (a[first] if first < len(a) else "<none>",
                         b[first] if first < len(b) else "<none>")
        # Size of the first difference: ulps between the hex doubles of the first line.
        xa, xb = re.findall(r"[0-9a-f]{16}", diff["first"][0]), re.findall(r"[0-9a-f]{16}", diff["first"][1])
        diff["max_ulp_first"] = max([abs(int(p, 16) - int(q, 16)) for p, q in zip(xa, xb)] or [0])
        # Over the run: the largest joint-velocity difference of the cycle records.
        for x, y in zip(a, b):
            if x != y and " c " in x and " qd " in x and " qd " in y:
                diff["cycles"] += 1
                qa = x.split(" qd ")[1].split()[0].split(",")
                qb = y.split(" qd ")[1].split()[0].split(",")
                for p, q in zip(qa, qb):
                    diff["max_abs_qd"] = max(diff["max_abs_qd"], abs(hex_double(p) - hex_double(q)))
    return first is None, len(a), first, diff


def split_matches_budget(text, budget_tag="B", split_tag="S"):
    """The two runs of the scenario (one pks_step(budget) per cycle, or pks_step + one-unit
    searches) must print the same cycle records and counters; tags "B"/"S" for the long-horizon
    preset, "b"/"s" for the recommended one."""
    b = [l[2:] for l in compared_lines(text)
         if l.startswith(budget_tag + " c ") or l.startswith(budget_tag + " diag")]
    s = [l[2:] for l in compared_lines(text)
         if l.startswith(split_tag + " c ") or l.startswith(split_tag + " diag")]
    return len(b) > 0 and b == s, len(b)


# ------------------------------------------------------------------------------------------
# 5: measurements

def parse_map(path):
    """Bytes per (output section, owner) from the linker map; owner: library, libm, libc,
    libgcc, firmware (start-up, semihosting, main) or scenario."""
    sizes = collections.defaultdict(int)
    members = collections.defaultdict(int)
    text = open(path).read()
    body = text[text.index("Linker script and memory map"):]
    section = None
    pending = None
    for line in body.splitlines():
        m = re.match(r"^(\.[\w.]+)\s", line)
        if m and not line.startswith(" "):
            section = m.group(1)
            continue
        if line.startswith(" .") or line.startswith(" COMMON"):
            p = line.split()
            if len(p) >= 4 and p[1].startswith("0x"):
                pending = None
                entry = p[1:]
            else:
                pending = p[0]
                continue
        elif pending is not None and re.match(r"^\s+0x", line):
            entry = line.split()
            pending = None
        else:
            continue
        if len(entry) < 3 or not entry[1].startswith("0x"):
            continue
        size, obj = int(entry[1], 16), " ".join(entry[2:])
        if size == 0 or section is None:
            continue
        if "libpredikcs_mcu.a" in obj:
            owner = "library"
            members[re.sub(r".*\((.*)\.obj\)", r"\1", obj)] += size if section in (".text", ".data") else 0
        elif "libm.a" in obj:
            owner = "libm"
        elif "libc_nano.a" in obj or "libc.a" in obj:
            owner = "libc"
        elif "libgcc.a" in obj:
            owner = "libgcc"
        elif "scenario" in obj:
            owner = "scenario"
        else:
            owner = "firmware"
        sizes[(section, owner)] += size
    return sizes, members


def demangled_sizes(elf):
    out = subprocess.run([tool("arm-none-eabi-nm"), "-C", "-S", "--defined-only", elf],
                         capture_output=True, text=True, check=True).stdout
    res = []
    for line in out.splitlines():
        p = line.split(None, 3)
        if len(p) == 4 and p[2] in "tTwW":
            res.append((int(p[0], 16) & ~1, int(p[1], 16), p[3]))
    return sorted(res)


def parse_ci(build):
    """Nodes (title -> frame bytes, label) and edges of gcc's -fcallgraph-info=su files."""
    nodes, labels, edges = {}, {}, collections.defaultdict(set)
    for d, _, files in os.walk(os.path.join(build, "CMakeFiles", "predikcs_mcu.dir")):
        for f in files:
            if not f.endswith(".ci"):
                continue
            for line in open(os.path.join(d, f)):
                m = re.match(r'node: \{ title: "([^"]*)" label: "([^"]*)"', line)
                if m:
                    title, label = m.group(1), m.group(2)
                    fm = re.search(r"\\n(\d+) bytes \(([^)]*)\)", label)
                    if fm:
                        if fm.group(2) != "static":
                            fail(f"{title} has a {fm.group(2)} stack frame: the analysis needs static ones")
                        nodes[title] = max(nodes.get(title, 0), int(fm.group(1)))
                        labels[title] = label.split("\\n")[0]
                    else:
                        labels.setdefault(title, label.split("\\n")[0])
                    continue
                m = re.match(r'edge: \{ sourcename: "([^"]*)" targetname: "([^"]*)"', line)
                if m:
                    edges[m.group(1)].add(m.group(2))
    return nodes, labels, edges


def elf_frames(elf):
    """Frame bytes and callees of every function in the firmware, from its disassembly: the
    stack of the C library's functions, which have no .su (push/vpush/sub sp are summed, which
    can only overestimate)."""
    out = subprocess.run([tool("arm-none-eabi-objdump"), "-d", "--no-show-raw-insn", elf],
                         capture_output=True, text=True, check=True).stdout
    frames, callees, cur = {}, collections.defaultdict(set), None
    for line in out.splitlines():
        m = re.match(r"^[0-9a-f]+ <([^>]+)>:$", line)
        if m:
            cur = m.group(1)
            frames[cur] = 0
            continue
        if cur is None or "\t" not in line:
            continue
        ins = line.split("\t", 1)[1].strip()
        m = re.match(r"(push|stmdb\s+sp!,)\s*\{([^}]*)\}", ins) or re.match(r"(push\.w)\s*\{([^}]*)\}", ins)
        if m:
            frames[cur] += 4 * count_regs(m.group(2))
            continue
        m = re.match(r"vpush\s*\{([^}]*)\}", ins)
        if m:
            frames[cur] += 8 * count_regs(m.group(1))
            continue
        m = re.match(r"sub(?:\.w|w)?\s+sp,\s*(?:sp,\s*)?#(\d+)", ins)
        if m:
            frames[cur] += int(m.group(1))
            continue
        m = re.match(r"(?:bl|b\.w|b)\s+[0-9a-f]+ <([^>+]+)>", ins)
        if m and m.group(1) != cur:
            callees[cur].add(m.group(1))
    return frames, callees


def count_regs(spec):
    n = 0
    for part in spec.split(","):
        part = part.strip()
        m = re.match(r"([rds])(\d+)-[rds](\d+)", part)
        n += int(m.group(3)) - int(m.group(2)) + 1 if m else (1 if part else 0)
    return n


def stack_bounds(build, elf, exclude=None):
    """Worst-case stack of every public function (pks_*): its frame plus the deepest callee
    chain, over gcc's call graph; indirect calls resolved to what they can reach (a robot's
    kinematics through the RobotModel pointers, the C layer's clock trampoline, the port's clock
    which is the user's code and not counted); C library functions from the disassembly.
    `exclude` (a regex) drops the nodes a configuration never reaches (e.g. the other profile).
    Returns {public function: (bytes, [deepest path])}, the functions found on a cycle, and how
    many library frames the disassembly reading matched against gcc's."""
    nodes, labels, edges = parse_ci(build)
    eframes, ecallees = elf_frames(elf)
    robots = [t for t in nodes if re.match(r"_ZN3pks6robots\w+?(fk|jacobian|fk_jacobian)E", t)]
    trampoline = [t for t in nodes if "clock_trampoline" in t]
    excluded = (lambda t: re.search(exclude, t) is not None) if exclude else (lambda t: False)
    memo, cyclic, frames = {}, set(), {}
    # Identical code folding (-fipa-icf) leaves an edge to a function whose node is another's:
    # resolve such titles through the firmware's symbol addresses.
    by_addr = collections.defaultdict(set)
    elf_syms = symbols(elf)
    for name, (addr, _, _) in elf_syms.items():
        by_addr[addr].add(name)
    node_by_mangled = {t.split(":")[-1]: t for t in nodes}

    def alias(title):
        sym = elf_syms.get(title.split(":")[-1])
        if sym is None:
            return None
        for other in sorted(by_addr[sym[0]]):
            if other in node_by_mangled:
                return node_by_mangled[other]
        return None

    def callees(title):
        if title not in nodes:
            return sorted(ecallees.get(title, ()))
        out = []
        for c in sorted(edges.get(title, ())):
            if c != "__indirect_call":
                out.append(c)
            elif "run_search" in title:
                out += trampoline
            elif not re.search(r"clock_trampoline|start_timer|stop_timer", title):
                out += robots  # the port's now_ns (user code) is not counted
        return [c for c in out if not excluded(c)]

    def depth(title, stack):
        if title in memo:
            return memo[title]
        if title in stack:
            cyclic.add(title)
            return (0, [])
        if title not in nodes and alias(title) is not None:
            memo[title] = depth(alias(title), stack)
            return memo[title]
        stack.add(title)
        frame = nodes[title] if title in nodes else eframes.get(title, 0)
        frames[title] = frame
        best = (0, [])
        for c in callees(title):
            d = depth(c, stack)
            if d[0] > best[0]:
                best = d
        stack.discard(title)
        memo[title] = (frame + best[0], [title] + best[1])
        return memo[title]

    public = sorted(t for t in nodes if t.startswith("pks_"))
    bounds = {t: depth(t, set()) for t in public}
    # The disassembly reading checked against gcc's own frames where both exist.
    agree = sum(1 for t in nodes if t in eframes and eframes[t] == nodes[t])
    both = sum(1 for t in nodes if t in eframes)
    return bounds, sorted(cyclic), (agree, both), frames


def demangle(names):
    out = subprocess.run([tool("arm-none-eabi-c++filt")], input="\n".join(n.split(":")[-1] for n in names),
                         capture_output=True, text=True).stdout.splitlines()
    return out if len(out) == len(names) else names


def measured_stack(text):
    res = {}
    # A call's name may hold spaces ("pks_step(fast path, sns)"): (\S+) once dropped those.
    for m in re.finditer(r"^# stack (\d+) (.+?) max_bytes (\d+) calls (\d+)$", text, re.M):
        res[int(m.group(1))] = (int(m.group(3)), int(m.group(4)))
    return res


def target_fact(text, key):
    m = re.search(r"^# " + key + r" (\d+)$", text, re.M)
    return int(m.group(1)) if m else None


def instruction_counts(build, text):
    per = collections.defaultdict(list)
    total = None
    path = os.path.join(build, "icount.txt")
    if not os.path.exists(path):
        return None
    for line in open(path):
        p = line.split()
        if p[0] == "total":
            total = int(p[1])
        else:
            per[int(p[0]) - 1].append(int(p[1]))
    # The split runs print one character per search unit: what the unit did.
    res = {"per": per, "total": total}
    for tag, call, key in (("S", UNIT, "units"), ("s", UNIT_SNS, "units_sns")):
        kinds = "".join(l.split()[3] if len(l.split()) > 3 else ""
                        for l in text.splitlines() if l.startswith(tag + " k "))
        units = collections.defaultdict(list)
        for k, n in zip(kinds, per.get(call, [])):
            units[k].append(n)
        if len(kinds) != len(per.get(call, [])):
            fail(f"{len(kinds)} unit records but {len(per.get(call, []))} counted search units ({tag})")
        res[key] = units
    return res


def profile(build, elf, kind, top=12, worst=False):
    """Shares of the instructions by function: over every call of `kind`, or (worst) over its
    single most expensive call; [(function, share)], and the instructions attributed."""
    path = os.path.join(build, "profile.txt")
    if not os.path.exists(path):
        return [], 0
    syms = demangled_sizes(elf)
    starts = [s[0] for s in syms]

    def name(a):
        i = bisect.bisect_right(starts, a) - 1
        if i >= 0 and a < syms[i][0] + max(syms[i][1], 2):
            return syms[i][2]
        return "?"
    c = collections.Counter()
    for line in open(path):
        p = line.split()
        if (p[0] == "w") != worst:
            continue
        m, a, n = p[-3:]
        if int(m) - 1 == kind:
            c[name(int(a, 16))] += int(n)
    tot = sum(c.values())
    return ([(n, v / tot) for n, v in c.most_common(top)] if tot else []), tot


def stats(v):
    v = sorted(v)
    return {"n": len(v), "min": v[0], "mean": statistics.mean(v), "median": statistics.median(v),
            "max": v[-1]}


# ------------------------------------------------------------------------------------------
# 6: goals and report

def short(name, n=90):
    name = re.sub(r"Eigen::Matrix<double, (\d+), (\d+), [^>]*>", r"Matrix<\1,\2>", name)
    name = re.sub(r"\(anonymous namespace\)::", "", name)
    return name if len(name) <= n else name[: n - 3] + "..."


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", required=True, help="firmware build folder (e.g. build/embedded)")
    ap.add_argument("--host-bin", required=True, help="the host build's bin/ (the twins)")
    ap.add_argument("--plugin", help="pks-qemu-icount.so (instruction counts)")
    ap.add_argument("--first-output-timeout", type=float, default=60.0,
                    help="stop qemu when the firmware printed nothing after this many s (60)")
    ap.add_argument("--qemu-timeout", type=float, default=600.0,
                    help="stop qemu after this many s (600)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--check-goals", action="store_true")
    ap.add_argument("--max-fast-insns", type=int, default=GOALS["fast"],
                    help="worst fast-path instructions --check-goals accepts (the goal: 10000)")
    ap.add_argument("--max-fast-sns-insns", type=int, default=GOALS["fast_sns"],
                    help="worst fast-path instructions of the recommended preset (SNS on) "
                         "--check-goals accepts (the goal: 12000)")
    ap.add_argument("--report", help="write the markdown report here (docs/embedded.md)")
    args = ap.parse_args()
    args.build = os.path.abspath(args.build)

    build(args)
    check_fixture(args)
    target = run_firmware(args)
    scalar = run_host(args, "pks-embedded-host-scalar")
    host = run_host(args, "pks-embedded-host")
    elf = os.path.join(args.build, "pks-firmware.elf")

    same, nlines, first, _ = compare(target, scalar)
    if not same:
        a, b = compared_lines(target), compared_lines(scalar)
        fail("the firmware and the scalar host twin differ at line %d:\n  target: %s\n  host:   %s"
             % (first + 1, a[first][:300] if first < len(a) else "<none>",
                b[first][:300] if first < len(b) else "<none>"))
    print(f"embedded: ok   firmware = host (scalar Eigen) bit for bit, {nlines} lines")
    same_host, _, _, hdiff = compare(target, host)
    print("embedded: %s firmware vs the normal host build: %s" %
          ("ok  " if same_host else "note", "identical" if same_host else
           f"{hdiff['lines']} lines differ (Eigen's SSE2 reductions)"))
    split_ok, nrec = split_matches_budget(target)
    if not split_ok:
        fail("the split run (fast path + one-unit searches) differs from the budget run")
    split_ok, nrec_sns = split_matches_budget(target, "b", "s")
    if not split_ok:
        fail("the split run of the recommended preset (executor on) differs from its budget run")
    if "PASS scenario" not in target:
        fail("the scenario's own checks failed")

    # Measurements.
    M = argparse.Namespace()
    M.nlines, M.same_host, M.hdiff, M.nrec, M.nrec_sns = nlines, same_host, hdiff, nrec, nrec_sns
    M.sizes, M.members = parse_map(os.path.join(args.build, "pks-firmware.map"))
    flash_sections = (".isr_vector", ".text", ".ARM.exidx", ".ARM.extab", ".init_array", ".data")
    M.flash = {o: sum(v for (sec, ow), v in M.sizes.items() if ow == o and sec in flash_sections)
               for o in ("library", "libm", "libgcc", "libc", "firmware", "scenario")}
    M.lib_ram = sum(v for (sec, ow), v in M.sizes.items() if ow == "library" and sec in (".data", ".bss"))
    M.lib_flash = M.flash["library"]
    M.runtime_flash = M.flash["libm"] + M.flash["libgcc"] + M.flash["libc"]
    syms = demangled_sizes(elf)
    M.desktop = sum(sz for _, sz, n in syms if re.search(r"ProfileDesktop|OperatorModel<8>", n))
    # Static stack bounds for three readings of the same library: as shipped (both profiles),
    # the mcu profile with any algorithm, and the mcu profile running PrediKCS (the scenario).
    M.configs = [
        ("library as built (both profiles)", None),
        ("mcu profile, any algorithm", r"ProfileDesktop"),
        ("mcu profile, PrediKCS", r"ProfileDesktop|PrediKCT|manipulability_gradient"),
    ]
    M.bounds, M.frames = [], []
    M.cyclic = set()
    for k, (name, excl) in enumerate(M.configs):
        b, cyc, agree, frames = stack_bounds(args.build, elf, excl)
        M.bounds.append(b)
        M.frames.append(frames)
        M.cyclic.update(cyc)  # recursion in any configuration's graph
        if k == 0:
            M.agree = agree  # the library as built: every function the firmware links
    M.cyclic = sorted(M.cyclic)
    # The same without libm's sin/cos, which the core calls only for angles beyond 4e5 rad (its
    # sincos fallback); the C ABI's input bounds keep angles below that.
    M.no_libm = stack_bounds(args.build, elf, M.configs[2][1] + r"|^(sin|cos)$")[0]["pks_step"][0]
    M.meas = measured_stack(target)
    M.ctl_mem = target_fact(target, "controller_memory_bytes")
    M.core_ctl = target_fact(target, "sizeof_core_controller_mcu")
    M.stack_reserved = target_fact(target, "stack_reserved_bytes")
    M.worst_meas = max(v[0] for v in M.meas.values())
    worst = lambda b: max(v[0] for v in b.values())
    M.stack_kcs = max(worst(M.bounds[2]), M.worst_meas)
    M.stack_mcu = max(worst(M.bounds[1]), M.worst_meas)
    # The recommended preset's runs (the executor on): the static bound of the mcu profile with
    # PrediKCS (its call graph includes the executor, on the fast path and in the rollouts) and
    # what those runs' calls measured.
    M.worst_meas_sns = max([v[0] for i, v in M.meas.items() if i in SNS_CALLS] or [0])
    M.stack_sns = max(worst(M.bounds[2]), M.worst_meas_sns)
    M.ic = instruction_counts(args.build, target) if args.plugin else None

    M.checks = [
        ("RAM of the mcu controller (PrediKCS)", M.ctl_mem + M.stack_kcs + M.lib_ram, GOALS["ram"], "bytes"),
        ("RAM of the mcu controller (any algorithm)", M.ctl_mem + M.stack_mcu + M.lib_ram, GOALS["ram"], "bytes"),
        ("library flash", M.lib_flash + M.runtime_flash, GOALS["flash"], "bytes"),
        ("stack, deepest public call (mcu, PrediKCS)", M.stack_kcs, GOALS["stack"], "bytes"),
        ("stack, deepest public call (mcu, any algorithm)", M.stack_mcu, GOALS["stack"], "bytes"),
    ]
    M.checks.append(("stack, deepest public call (mcu, recommended preset, SNS on)", M.stack_sns,
                     GOALS["stack"], "bytes"))
    if M.ic:
        M.checks.append(("fast path (long-horizon preset, SNS off), worst call",
                         max(M.ic["per"][FAST]), GOALS["fast"], "instructions"))
        M.checks.append(("fast path with SNS on (recommended preset), worst call",
                         max(M.ic["per"][FAST_SNS]), GOALS["fast_sns"], "instructions"))
    for name, v, goal, unit in M.checks:
        print(f"embedded: {'ok  ' if v <= goal else 'MISS'} {name}: {v} {unit} (goal {goal})")

    if args.report:
        write_report(args, target, elf, M)
        print(f"embedded: wrote {os.path.relpath(args.report, ROOT)}")

    if args.check_goals:
        # What the scenario's configuration must meet; the fast path against --max-fast-insns.
        limits = {"RAM of the mcu controller (PrediKCS)": GOALS["ram"], "library flash": GOALS["flash"],
                  "RAM of the mcu controller (any algorithm)": GOALS["ram"],
                  "stack, deepest public call (mcu, PrediKCS)": GOALS["stack"],
                  "stack, deepest public call (mcu, any algorithm)": GOALS["stack"],
                  "stack, deepest public call (mcu, recommended preset, SNS on)": GOALS["stack"],
                  "fast path (long-horizon preset, SNS off), worst call": args.max_fast_insns,
                  "fast path with SNS on (recommended preset), worst call": args.max_fast_sns_insns}
        missed = [(n, v, limits[n]) for n, v, _, _ in M.checks if n in limits and v > limits[n]]
        if missed:
            fail("goals missed: " + ", ".join(f"{n} {v} > {lim}" for n, v, lim in missed))
    print("embedded: PASS")


def command_line(args):
    """This run's command, its paths relative to the repository root when inside it."""
    def rel(p):
        r = os.path.relpath(os.path.abspath(p), ROOT)
        return p if r.startswith("..") else r
    out = ["/usr/bin/python3", "embedded/run.py"]
    flags = iter(sys.argv[1:])
    for a in flags:
        if a in ("--build", "--host-bin", "--plugin", "--report"):
            out += [a, rel(next(flags, ""))]
        else:
            out.append(a)
    return " ".join(out)


def write_report(args, target, elf, M):
    gcc = subprocess.run([tool("arm-none-eabi-gcc"), "--version"], capture_output=True,
                         text=True).stdout.splitlines()[0]
    qemu = subprocess.run([tool("qemu-system-arm"), "--version"], capture_output=True,
                          text=True).stdout.splitlines()[0]
    lines = target.splitlines()
    header = lines[0]
    run_line = next(l for l in lines if l.startswith("B run "))
    cycles = int(run_line.split(" cycles ")[1].split()[0])
    units = int(run_line.split(" units ")[1].split()[0])
    diag = next(l for l in lines if l.startswith("B diag "))
    reached = next(l for l in lines if l.startswith("B operator "))
    diag_sns = next(l for l in lines if l.startswith("b diag "))
    reached_sns = next(l for l in lines if l.startswith("b operator "))
    L = []
    w = L.append
    w("<!-- generated by `make embedded` (embedded/run.py); do not edit -->")
    w("# predikcs on a microcontroller (Cortex-M7 under qemu)")
    w("")
    w("Regenerated by `make embedded`, which runs everything below. The firmware build is")
    w("`embedded/` (a separate CMake project, toolchain `cmake/arm-none-eabi.cmake`), the scenario")
    w("`embedded/scenario/`; the host twins (sources in `embedded/host/`) and the CTest test")
    w("`embedded_firmware` are built by `tests/embedded/`.")
    w("")
    w("These figures come from the command `make embedded` runs once the host tree is built")
    w("(paths from the repository root):")
    w("")
    w("    " + command_line(args))
    w("")
    w("## Goals")
    w("")
    w("| goal | measured | limit | |")
    w("| --- | ---: | ---: | --- |")
    for name, v, goal, unit in M.checks:
        w(f"| {name} | {v:,} {unit} | {goal:,} | {'met' if v <= goal else '**missed**'} |")
    w("")
    w("## What runs")
    w("")
    w(f"- Target: {gcc}, `-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -O2`.")
    w("  core/, the generated robots and capi/ with `-fno-exceptions -fno-rtti -Werror -Wall -Wextra")
    w("  -Wshadow -Wpedantic -Wconversion -Wdouble-promotion -ffp-contract=off -fno-math-errno`;")
    w("  newlib-nano; no C++ runtime library (the firmware is linked by the C driver); own start-up")
    w("  code and linker script (`embedded/firmware/`). The build fails if the linked firmware")
    w("  defines or references malloc, free, operator new/delete, `__cxa_*` or unwinding symbols")
    w("  (`embedded/check_elf_symbols.sh`, shown to refuse a firmware that calls malloc).")
    w(f"- Emulator: {qemu}, `-M mps2-an500` (Cortex-M7 with double-precision FPU); semihosting")
    w("  carries the output and the exit status.")
    w(f"- Scenario ({header.split('scenario: ')[1]}): the Fetch arm from")
    w("  [0, -1.0, 0, 0.95, 0, 1.06, 0], four goals set with `pks_set_goals`, a simulated")
    w("  gamepad operator closing the loop on the pose from `pks_fk` (proportional, capped at")
    w("  0.075 m/s and 0.2 rad/s per axis, a gripper event at each goal reached or abandoned), the")
    w("  arm integrated on the target by `pks::plant_step_closed` (core/'s acceleration-limited plant).")
    w(f"  {cycles} control cycles of 0.1 s with {units} search units each, all through `predikcs.h`.")
    w("  It runs twice: with one `pks_step(budget)` per cycle, and with `pks_step` without budget")
    w("  followed by one-unit `pks_search` calls (to measure the fast path and each unit alone);")
    w(f"  both print the same {M.nrec} records.")
    w("- Then the same two runs with the recommended preset, `PKS_PRESET_PREDIKCS` (on the mcu")
    w("  profile as it comes: Saturation in the Null Space in the fast path and in the rollouts,")
    w("  damped least squares with lambda 0.05, the gamepad operator model, the nullspace pull's")
    w("  speed and change limits, commitment to a plan), tagged `b`/`s` in the output; they print")
    w(f"  the same {M.nrec_sns} records, and their calls are measured apart (`..., sns` below).")
    refused = [l.split("refused ")[1] for l in lines if l.startswith("R refused ")]
    w("- The mcu profile holds the long-horizon preset exactly (7 rollouts of 15 steps, 5 stored")
    w("  states); `pks_init` refuses more with `PKS_ERR_CONFIG_EXCEEDS_PROFILE` (-301), checked on")
    w("  the target: " + "; ".join(f"`{r.split(':')[0]}` gives {r.split(': ')[1]}" for r in refused) + ".")
    w(f"- Outcome: operator {reached.split('operator ')[1].split(' belief')[0]};")
    w("  " + diag.split("diag ")[1] + ".")
    w(f"  With the recommended preset: operator {reached_sns.split('operator ')[1].split(' belief')[0]};")
    w("  " + diag_sns.split("diag ")[1] + ".")
    w("")
    w("## Bit-identical to the host")
    w("")
    w(f"The firmware prints {M.nlines} lines; every double is the hex of its bits (joint positions,")
    w("velocities, targets, twists, manipulability, the final belief), with the counters.")
    w("")
    w("- Against `pks-embedded-host-scalar` (the scenario on the host, the library's sources built")
    w("  with `EIGEN_DONT_VECTORIZE`): **identical, bit for bit** (the test fails otherwise).")
    if M.same_host:
        w("- Against `pks-embedded-host` (the normal host build of the library): identical too.")
    else:
        h = M.hdiff
        w("- Against `pks-embedded-host` (the normal host build, whose Eigen uses SSE2): "
          f"{h['lines']} of {M.nlines}")
        w(f"  lines differ, the first by up to {h['max_ulp_first']} ulp; over the run the joint velocities")
        w(f"  differ by up to {h['max_abs_qd']:.3g} rad/s. `-ffp-contract=off` is not enough: Eigen's")
        w("  SSE2 kernels sum the dot products inside small products (`J^T x`, `J z`) and norms in")
        w("  another order than its scalar code, which is what a Cortex-M runs. Building the host")
        w("  library with `EIGEN_DONT_VECTORIZE` makes the two agree, and costs nothing measurable")
        w("  here: the hot loops are hand-written scalar code (measured once on the x86-64")
        w("  development machine: the host scenario with 2000 cycles of 500 units ran in 1.05-1.2 s")
        w("  either way).")
    w("")
    w("## Memory")
    w("")
    w("| | bytes |")
    w("| --- | ---: |")
    w(f"| library code and constants (capi/, core/, robots: `libpredikcs_mcu.a`) | {M.lib_flash:,} |")
    w(f"| of which the desktop profile's instantiations (unused on an MCU, kept by the profile dispatch) | {M.desktop:,} |")
    w(f"| C runtime it pulls in: libm {M.flash['libm']:,} (`lround`, and `sin`/`cos` for angles beyond 4e5 rad, a fallback the C ABI's input bounds never reach), libgcc {M.flash['libgcc']:,}, newlib-nano {M.flash['libc']:,} (`memcpy`, `memset`; shared with the firmware) | {M.runtime_flash:,} |")
    w(f"| **library flash** (the two rows above) | **{M.lib_flash + M.runtime_flash:,}** |")
    w(f"| library static RAM (.data + .bss) | {M.lib_ram:,} |")
    w(f"| controller memory (`PKS_CONTROLLER_SIZE_MCU`, the caller's buffer) | {M.ctl_mem:,} |")
    w(f"| of which `pks::Controller<pks::ProfileMcu>` | {M.core_ctl:,} |")
    w(f"| stack, deepest public call, mcu profile with PrediKCS (below) | {M.stack_kcs:,} |")
    w(f"| **RAM of the mcu controller** (memory + stack + static) | **{M.ctl_mem + M.stack_kcs + M.lib_ram:,}** |")
    w("")
    w("Per library object (code, constants and initialised data after `--gc-sections`):")
    w("")
    w("| object | bytes |")
    w("| --- | ---: |")
    for name, v in sorted(M.members.items(), key=lambda x: -x[1]):
        if v:
            w(f"| {name} | {v:,} |")
    w("")
    w("## Stack")
    w("")
    w("Static bound: gcc's frame sizes (`-fstack-usage`; every frame is static) along the deepest")
    w("path of its call graph (`-fcallgraph-info=su`). Indirect calls are resolved to what they can")
    w("reach: a robot's kinematics through the `RobotModel` pointers, the C layer's clock trampoline")
    w("through the core's budget; the port's `now_ns` (the user's clock) is not included. C library")
    w("functions come from the firmware's disassembly (push, vpush, sub sp), a reading that equals")
    w(f"gcc's frame for {M.agree[0]} of the {M.agree[1]} library functions both see. " +
      ("Recursion: " + ", ".join(M.cyclic) + "." if M.cyclic else "No recursion."))
    w("Measured: the whole stack below the caller's stack pointer painted right before each call,")
    w("its high-water mark read right after (for the calls the scenario makes).")
    w("")
    w("| public function | " + " | ".join(n for n, _ in M.configs) + " | measured max | calls |")
    w("| --- |" + " ---: |" * (len(M.configs) + 2))
    meas_by_fn = {}
    for i, (b, n) in M.meas.items():
        fn = CALLS[i].split("(")[0]
        old = meas_by_fn.get(fn, (0, 0))
        meas_by_fn[fn] = (max(old[0], b), old[1] + n)
    for fn in sorted(M.bounds[0], key=lambda f: -M.bounds[0][f][0]):
        cols = " | ".join(f"{b[fn][0]:,}" for b in M.bounds)
        m = meas_by_fn.get(fn)
        w(f"| `{fn}` | {cols} | " + (f"{m[0]:,} | {m[1]:,} |" if m else " | |"))
    w("")
    for k, (name, _) in enumerate(M.configs):
        bytes_, path = M.bounds[k]["pks_step"]
        names = demangle(path)
        w(f"Deepest `pks_step` path, {name} ({bytes_:,} bytes):")
        w("")
        for t, n in zip(path, names):
            w(f"- `{short(n, 110)}` ({M.frames[k].get(t, 0):,})")
        w("")
    w(f"Without libm's `sin`/`cos` (the core calls them only for angles beyond 4e5 rad, its sincos")
    w("fallback, which the C ABI's input bounds never reach; `__kernel_rem_pio2` alone has a")
    w(f"{M.frames[2].get('__kernel_rem_pio2', 0):,}-byte frame), the `pks_step` bound of the mcu profile with PrediKCS is {M.no_libm:,} bytes.")
    w("")
    w(f"The firmware reserves {M.stack_reserved:,} bytes of stack, so that a deeper use is measured")
    w("rather than a crash.")
    w("")
    ic = M.ic
    if ic:
        w("## Instructions")
        w("")
        w("Counted by `embedded/qemu/icount.c`, a qemu TCG plugin (Debian's qemu has the plugin loader")
        w("but ships neither plugins nor their header): guest instructions retired between marker")
        w("functions around each call, about 4 of them the markers' own. They are instructions, not")
        w("cycles: a Cortex-M7 issues up to two per cycle, while FP divisions and square roots, loads")
        w("and flash wait states cost more; at 216 MHz, 10,000 instructions are roughly 25-50 us.")
        w("")
        w("| call | calls | min | mean | median | max |")
        w("| --- | ---: | ---: | ---: | ---: | ---: |")
        for i, name in enumerate(CALLS):
            v = ic["per"].get(i)
            if v:
                st = stats(v)
                w(f"| `{name}` | {st['n']:,} | {st['min']:,} | {st['mean']:,.0f} | {st['median']:,.0f} | {st['max']:,} |")
        w("")
        w("Search units by what they did (from the counters each one moved):")
        w("")
        w("| unit | count | min | mean | median | max |")
        w("| --- | ---: | ---: | ---: | ---: | ---: |")
        for key, suffix in (("units", ""), ("units_sns", " (recommended preset, SNS on)")):
            for k in "RCEO":
                v = ic[key].get(k)
                if v:
                    st = stats(v)
                    w(f"| {UNIT_KINDS[k]}{suffix} | {st['n']:,} | {st['min']:,} | {st['mean']:,.0f} | {st['median']:,.0f} | {st['max']:,} |")
        w("")
        w(f"The whole run (all four passes, stack painting included): {ic['total']:,} instructions.")
        w("")
        for kind, worst, title in (
                (FAST, False, "the fast path (`pks_step` without search) spends its"),
                (FAST_SNS, False, "the fast path with SNS on (recommended preset) spends its"),
                (FAST_SNS, True, "the worst fast-path call with SNS on (recommended preset) spent its"),
                (UNIT, False, "the search units spend their"),
                (UNIT_SNS, False, "the search units with SNS on (recommended preset) spend their")):
            prof, tot = profile(args.build, elf, kind, worst=worst)
            if not prof:
                continue
            w(f"Where {title} instructions, by function after inlining"
              + (f" ({tot:,} instructions):" if worst else ":"))
            w("")
            w("| function | share |")
            w("| --- | ---: |")
            for n, share in prof:
                w(f"| `{short(n)}` | {100 * share:.1f}% |")
            w("")
    w("## Not done")
    w("")
    w("- A single-precision build for the Cortex-M4F (the issue's optional part): the core")
    w("  computes in `double` throughout (it is not templated on the scalar type), and a")
    w("  single-precision FPU runs every double operation in software.")
    with open(args.report, "w") as f:
        f.write("\n".join(L) + "\n")


if __name__ == "__main__":
    main()
