#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Every refusal of robots/urdf2cpp.py: exit code 2, a one-line message on stderr that names the
file, the element and the reason, no Python traceback, and no file written.

Usage: check_refusals.py URDF2CPP BAD_DIR WORK_DIR
Prints one line per case and a closing 'N passed, N failed'.
"""

import os
import shutil
import subprocess
import sys

# fixture, root, tip, element named, words of the reason
CASES = [
    ('branches.urdf', 'nowhere', 'c', "link 'nowhere'", 'no such link'),
    ('branches.urdf', 'a', 'nowhere', "link 'nowhere'", 'no such link'),
    ('branches.urdf', 'b', 'c', "link 'c'", "is not a descendant of root link 'b'"),
    ('branches.urdf', 'c', 'c', "link 'c'", 'tip and root are the same link'),
    ('loop.urdf', 'a', 'c', "link 'b'", 'loop'),
    ('two_parents.urdf', 'a', 'c', "link 'c'", 'two parents'),
    ('mimic_in_chain.urdf', 'a', 'c', "joint 'bc'", 'mimic'),
    ('xyz_count.urdf', 'a', 'c', "joint 'bc'", 'expected 3 numbers, got 2'),
    ('bad_number.urdf', 'a', 'c', "joint 'bc'", "malformed number 'abc'"),
    ('underscore_number.urdf', 'a', 'c', "joint 'bc'", "malformed number '1_0'"),
    ('floating_in_chain.urdf', 'a', 'c', "joint 'bc'", "joint type 'floating' is not supported"),
    ('planar_in_chain.urdf', 'a', 'c', "joint 'bc'", "joint type 'planar' is not supported"),
    ('unknown_type.urdf', 'a', 'c', "joint 'bc'", "unknown joint type 'spherical'"),
    ('zero_axis.urdf', 'a', 'c', "joint 'bc'", 'zero <axis> on a movable joint'),
    ('lower_above_upper.urdf', 'a', 'c', "joint 'bc'", 'lower 1.5 > upper -1.5'),
    ('missing_limit.urdf', 'a', 'c', "joint 'bc'", 'without <limit>'),
    ('undeclared_link.urdf', 'a', 'c', "joint 'bd'", "names link 'd'"),
    ('no_movable.urdf', 'a', 'c', "link 'c'", 'no movable joint'),
    ('not_robot.urdf', 'a', 'c', '<model>', 'root element must be <robot>'),
    ('xml_syntax.urdf', 'a', 'c', 'XML', 'syntax error: mismatched tag: line 16'),
    ('does_not_exist.urdf', 'a', 'c', 'file', 'cannot read'),
]


def run(urdf2cpp, urdf, root, tip, out_dir, name='robot'):
    return subprocess.run(['/usr/bin/python3', urdf2cpp, '--urdf', urdf, '--root', root, '--tip', tip,
                           '--name', name, '--out-dir', out_dir],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)


def check(proc, out_dir, expected):
    """Returns a list of problems (empty when the refusal is as expected)."""
    problems = []
    if proc.returncode != 2:
        problems.append('exit code %d, expected 2' % proc.returncode)
    err = proc.stderr
    if 'Traceback' in err:
        problems.append('Python traceback on stderr')
    for words in expected:
        if words not in err:
            problems.append('stderr does not contain %r' % words)
    if len(err.strip().splitlines()) != 1:
        problems.append('stderr is not one line')
    if os.path.exists(out_dir) and any(files for _, _, files in os.walk(out_dir)):
        problems.append('files were written into %s' % out_dir)
    return problems


def main():
    urdf2cpp, bad_dir, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    passed = failed = 0
    cases = [(os.path.join(bad_dir, f), root, tip, 'robot', [os.path.join(bad_dir, f), el, reason])
             for f, root, tip, el, reason in CASES]
    # A name that cannot be a namespace is refused before the file is read.
    good = os.path.join(bad_dir, 'branches.urdf')
    cases.append((good, 'a', 'c', '2robot', [good, '--name', "'2robot' is not usable"]))
    cases.append((good, 'a', 'c', 'class', [good, '--name', "'class' is not usable"]))
    for i, (urdf, root, tip, name, expected) in enumerate(cases):
        out_dir = os.path.join(work, 'case%02d' % i)
        proc = run(urdf2cpp, urdf, root, tip, out_dir, name)
        problems = check(proc, out_dir, expected)
        label = '%s --root %s --tip %s --name %s' % (os.path.basename(urdf), root, tip, name)
        if problems:
            failed += 1
            print('FAIL %s: %s\n     stderr: %s' % (label, '; '.join(problems), proc.stderr.strip()))
        else:
            passed += 1
            print('ok   %s: %s' % (label, proc.stderr.strip()))
    # The same file with a good root/tip is accepted, so the refusals above are about the case.
    out_dir = os.path.join(work, 'accepted')
    proc = run(urdf2cpp, good, 'a', 'c', out_dir)
    if proc.returncode == 0 and os.path.exists(os.path.join(out_dir, 'robot.cpp')):
        passed += 1
        print('ok   branches.urdf --root a --tip c: accepted')
    else:
        failed += 1
        print('FAIL branches.urdf --root a --tip c: exit %d, %s' % (proc.returncode, proc.stderr.strip()))
    shutil.rmtree(work, ignore_errors=True)
    print('%d passed, %d failed' % (passed, failed))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
