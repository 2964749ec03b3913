#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""embedded/run.py's qemu watchdog (CTest test embedded_run_watchdog, ~3 s): a program that
prints nothing is stopped after the first-output timeout with a message, one that prints and
then hangs after the whole timeout, one that finishes is left alone. Fakes instead of qemu."""
import importlib.util
import os
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("run", os.path.join(here, "..", "..", "embedded", "run.py"))
run = importlib.util.module_from_spec(spec)
spec.loader.exec_module(run)

fails = 0


def case(name, cmd, first_s, total_s, want_exit, max_s):
    global fails
    path = os.path.join(tempfile.mkdtemp(), "out.txt")
    t0 = time.monotonic()
    try:
        rc = run.run_watched(cmd, path, first_s, total_s)
        exited = False
    except SystemExit:
        exited = True
        rc = None
    dt = time.monotonic() - t0
    ok = exited == want_exit and dt <= max_s and (exited or rc == 0)
    print(f"test_run_watchdog: {'PASS' if ok else 'FAIL'} {name} ({dt:.1f} s, stopped: {exited}, rc {rc})")
    fails += 0 if ok else 1


case("silent", ["sleep", "30"], 1.0, 20.0, True, 4.0)
case("prints then hangs", ["sh", "-c", "echo first line; exec sleep 30"], 1.0, 2.0, True, 5.0)
case("silent longer than the first-output timeout", ["sh", "-c", "sleep 1.5; echo done"], 1.0, 20.0, True, 4.0)
case("finishes in time", ["sh", "-c", "echo start; sleep 1.5; echo done"], 1.0, 20.0, False, 4.0)
sys.exit(1 if fails else 0)
