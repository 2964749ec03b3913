#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The committed robots/generated/ is exactly what robots/regen.py writes.

Usage: check_regen.py REPO SHARED WORK_DIR [--tamper]
Runs regen.py into WORK_DIR and compares both trees byte for byte, in both directions (a file
missing on either side is a difference). With --tamper it first copies the committed tree and
edits one byte of the copy, and succeeds only if the comparison then FAILS: proof that an edited
committed file would be caught.
"""

import os
import shutil
import subprocess
import sys


def tree(folder):
    files = {}
    for dirpath, _, names in os.walk(folder):
        for n in names:
            path = os.path.join(dirpath, n)
            with open(path, 'rb') as f:
                files[os.path.relpath(path, folder)] = f.read()
    return files


def differences(committed, regenerated):
    a, b = tree(committed), tree(regenerated)
    out = []
    for rel in sorted(set(a) | set(b)):
        if rel not in b:
            out.append('%s: committed but not generated (stale?)' % rel)
        elif rel not in a:
            out.append('%s: generated but not committed' % rel)
        elif a[rel] != b[rel]:
            la, lb = a[rel].splitlines(), b[rel].splitlines()
            line = next((i + 1 for i, (x, y) in enumerate(zip(la, lb)) if x != y), min(len(la), len(lb)) + 1)
            out.append('%s: differs from the generator output (first at line %d)' % (rel, line))
    return out


def main():
    repo, shared, work = sys.argv[1:4]
    tamper = '--tamper' in sys.argv[4:]
    committed = os.path.join(repo, 'robots', 'generated')
    shutil.rmtree(work, ignore_errors=True)
    out = os.path.join(work, 'generated')
    proc = subprocess.run(['/usr/bin/python3', os.path.join(repo, 'robots', 'regen.py'),
                           '--out-dir', out, '--shared', shared])
    if proc.returncode != 0:
        print('regen.py failed with exit code %d' % proc.returncode)
        print('0 passed, 1 failed')
        return 1
    if tamper:
        copy = os.path.join(work, 'tampered')
        shutil.copytree(committed, copy)
        victim = os.path.join(copy, 'kinova_gen3.cpp')
        with open(victim, 'rb') as f:
            data = bytearray(f.read())
        i = data.index(b'0.', len(data) // 2)
        data[i + 2:i + 3] = b'9' if data[i + 2:i + 3] != b'9' else b'8'
        with open(victim, 'wb') as f:
            f.write(bytes(data))
        diffs = differences(copy, out)
        for d in diffs:
            print('detected: ' + d)
        ok = diffs == ['kinova_gen3.cpp: differs from the generator output (first at line %d)'
                       % (bytes(data[:i]).count(b'\n') + 1)]
        print('%d passed, %d failed' % (1 if ok else 0, 0 if ok else 1))
        return 0 if ok else 1
    diffs = differences(committed, out)
    for d in diffs:
        print('robots/generated/' + d)
    if diffs:
        print('run `make regen` (robots/regen.py) and commit robots/generated/, or revert the hand edit')
    else:
        print('robots/generated/ matches robots/regen.py output (%d files)' % len(tree(out)))
    print('%d passed, %d failed' % (0 if diffs else 1, 1 if diffs else 0))
    return 1 if diffs else 0


if __name__ == '__main__':
    sys.exit(main())
