#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Compiles the translation units whose code depends on the target CPU (the C ABI with the whole
core inlined, the core's own and the generated robots') for one compiler and one -march, with
the build's own flags (compile_commands.json) and -Werror, compile only. A warning that only
GCC 12 under -march=sapphirerapids raises fails here, on any machine, before a user meets it.

Usage: march_matrix.py BUILD_DIR COMPILER MARCH [MARCH ...]
"""
import json
import os
import shlex
import subprocess
import sys
import time

# The sources whose generated code depends on -march (lanes, vectorised loops); relative to the
# source tree. capi/src/predikcs.cpp instantiates every controller of both profiles.
SOURCES = [
    "capi/src/predikcs.cpp",
    "capi/src/cpu_variant.cpp",  # cpuid: x86 code, compiler-dependent headers
    "core/src/kinematics.cpp",
    "robots/generated/fetch_gripper.cpp",
    "robots/generated/fetch_wrist.cpp",
    "robots/generated/kinova_gen3.cpp",
]


# What -march=native gives on these CPUs with a compiler that predates the name (GCC 12 has no
# znver4: on a Zen 4 it detects znver3 plus the AVX-512 family), so that the matrix still
# compiles what such a user's build compiles.
FALLBACK = {
    "znver4": ["-march=znver3", "-mavx512f", "-mavx512cd", "-mavx512bw", "-mavx512dq",
               "-mavx512vl", "-mavx512ifma", "-mavx512vbmi", "-mavx512vbmi2", "-mavx512vnni",
               "-mavx512bitalg", "-mavx512vpopcntdq", "-mavx512bf16", "-mgfni", "-mvaes",
               "-mvpclmulqdq"],
}


def march_flags(compiler, march):
    """-march=MARCH, or its FALLBACK where the compiler does not know the name."""
    r = subprocess.run([compiler, "-march=" + march, "-x", "c++", "-E", "-", "-o", os.devnull],
                       input="", stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode == 0:
        return ["-march=" + march]
    if march in FALLBACK:
        print("note %s has no -march=%s: %s" % (compiler, march, " ".join(FALLBACK[march])))
        return FALLBACK[march]
    raise SystemExit("march_matrix: %s does not know -march=%s" % (compiler, march))


def flags_for(entries, src_dir, rel):
    path = os.path.join(src_dir, rel)
    for e in entries:
        # The build's own translation unit, not a CPU variant's copy of it (capi/CMakeLists.txt).
        text = e.get("command", " ".join(e.get("arguments", [])))
        if "PKS_VARIANT_ID" in text:
            continue
        if os.path.realpath(e["file"]) == os.path.realpath(path):
            if "arguments" in e:
                args = list(e["arguments"])
            else:
                args = shlex.split(e["command"])
            return e["directory"], args
    raise SystemExit("march_matrix: %s is not in compile_commands.json" % rel)


def main(argv):
    if len(argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    build, compiler, marches = argv[1], argv[2], argv[3:]
    with open(os.path.join(build, "compile_commands.json")) as f:
        entries = json.load(f)
    src_dir = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    is_clang = "clang" in os.path.basename(compiler)
    failed = []
    for march in marches:
        mflags = march_flags(compiler, march)
        for rel in SOURCES:
            cwd, args = flags_for(entries, src_dir, rel)
            out = []
            skip = False
            for a in args[1:]:  # drop the build's compiler
                if skip:
                    skip = False
                    continue
                if a == "-o":
                    skip = True
                    continue
                if a.startswith("-march=") or a in ("-c",):
                    continue
                out.append(a)
            cmd = [compiler] + out + mflags + ["-Werror", "-c", "-o", os.devnull]
            if is_clang:
                cmd.append("-Wno-c99-extensions")  # as CMakeLists.txt gives clang (Eigen's Half.h)
            t0 = time.time()
            r = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               text=True)
            dt = time.time() - t0
            if r.returncode != 0:
                failed.append((march, rel))
                print("FAIL %s -march=%s %s (%.0f s):\n%s" % (compiler, march, rel, dt,
                                                              r.stdout[-6000:]))
            else:
                print("ok   %s -march=%s %s (%.0f s)" % (os.path.basename(compiler), march, rel, dt))
            sys.stdout.flush()
    if failed:
        print("march_matrix: %d of %d compilations failed" % (len(failed),
                                                             len(marches) * len(SOURCES)))
        return 1
    print("march_matrix: %d compilations without a warning" % (len(marches) * len(SOURCES)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
