#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""pks-robot-check end to end on the Fetch arm (torso_lift_link -> gripper_link).

Usage: check_robot_check.py PKS_ROBOT_CHECK FETCH_URDF WORK_DIR
"""

import os
import shutil
import subprocess
import sys

GOLDEN = (1.214975, 0.0, 0.40858)  # ARM.md: gripper_link in torso_lift_link at q = 0
DOF = 7

results = []


def case(name, ok, detail=''):
    results.append(ok)
    if len(detail) > 600:
        detail = detail[:600] + '...'
    print('%s %s%s' % ('ok  ' if ok else 'FAIL', name, (': ' + detail) if detail else ''))


def main():
    tool, urdf, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    env = dict(os.environ, TMPDIR=work)  # to see that the tool cleans up after itself

    def run(stdin, tip='gripper_link'):
        return subprocess.run([tool, '--urdf', urdf, '--root', 'torso_lift_link', '--tip', tip],
                              input=stdin, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True, env=env)

    p = run('0 0 0 0 0 0 0\n\n0.1 -0.2 0.3 -0.4 0.5 -0.6 0.7\n')
    lines = p.stdout.splitlines()
    case('two poses: exit 0, two lines', p.returncode == 0 and len(lines) == 2,
         'exit %d, %d lines, stderr %r' % (p.returncode, len(lines), p.stderr))
    if lines:
        v = [float(t) for t in lines[0].split()]
        case('49 values per line (3 + 4 + 6 x 7)', len(v) == 3 + 4 + 6 * DOF, '%d values' % len(v))
        if len(v) == 3 + 4 + 6 * DOF:
            case('golden tip position at q = 0', all(abs(a - b) <= 1e-15 for a, b in zip(v[:3], GOLDEN)),
                 ' '.join(repr(x) for x in v[:3]))
            case('identity quaternion (0 0 0 1) at q = 0', v[3:7] == [0.0, 0.0, 0.0, 1.0], repr(v[3:7]))
            J = [v[7 + 7 * r:7 + 7 * (r + 1)] for r in range(6)]
            # shoulder_pan (z axis at x = 0.119525): v = z x (p_tip - p_0) = (0, 1.09545, 0).
            col0 = [J[r][0] for r in range(6)]
            case('Jacobian column of shoulder_pan, row-major output',
                 all(abs(a - b) <= 1e-15 for a, b in zip(col0, [0, 1.214975 - 0.119525, 0, 0, 0, 1])),
                 repr(col0))
            # Every 17-digit number reads back to the same double it was printed from.
            case('%.17g formatting', all(t == '%.17g' % float(t) for t in lines[0].split()))
        if len(lines) == 2:
            w = [float(t) for t in lines[1].split()]
            case('quaternion has w >= 0 and unit norm',
                 w[6] >= 0 and abs(sum(x * x for x in w[3:7]) - 1) < 1e-15, repr(w[3:7]))

    p = run('0 0 0 0 0 0 0\n0 0 0 0 0 0\n0 0 0 0 0 0 0\n')
    case('wrong count: nonzero exit, message names the line and the counts',
         p.returncode != 0 and 'line 2' in p.stderr and 'expected 7 joint values, got 6' in p.stderr
         and len(p.stdout.splitlines()) == 1, 'exit %d, stderr %r' % (p.returncode, p.stderr))
    p = run('0 0 0 0 0 0 0 0\n')
    case('too many values', p.returncode != 0 and 'got 8' in p.stderr, repr(p.stderr))
    p = run('0 0 zero 0 0 0 0\n')
    case('not a number', p.returncode != 0 and "'zero' is not a number" in p.stderr, repr(p.stderr))
    p = run('0 0 0 0 0 nan 0\n')
    case('not finite', p.returncode != 0 and 'not a finite number' in p.stderr, repr(p.stderr))
    p = run('0 0 0 0 0 0 0\n', tip='no_such_link')
    case('generator refusal passes through (exit 2)',
         p.returncode == 2 and "link 'no_such_link': no such link" in p.stderr and p.stdout == '',
         'exit %d, stderr %r' % (p.returncode, p.stderr))
    left = os.listdir(work)
    case('temporary folders removed', left == [], repr(left))
    shutil.rmtree(work, ignore_errors=True)
    passed = sum(results)
    print('%d passed, %d failed' % (passed, len(results) - passed))
    return 0 if passed == len(results) else 1


if __name__ == '__main__':
    sys.exit(main())
