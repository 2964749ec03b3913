#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# Writes the committed seed corpora of fuzz/capi and fuzz/config (run from anywhere; stdlib
# only; deterministic: the same bytes on every run). The seeds are small: libFuzzer grows its own
# corpus from them, in a working copy (cmake/RunFuzzer.cmake), never in these folders. Each
# folder is emptied of seeds first, so a change of the input layout leaves no stale file behind.
import glob
import os
import random

here = os.path.dirname(os.path.abspath(__file__))
rng = random.Random(20261218)


def folder(sub):
    d = os.path.join(here, '..', sub, 'corpus')
    os.makedirs(d, exist_ok=True)
    return d


def write(sub, name, data):
    with open(os.path.join(folder(sub), name), 'wb') as f:
        f.write(bytes(data))


def inrange(n):
    """Bytes that keep fz_num and fz_int inside their documented ranges (mode bytes < 200)."""
    return [rng.randrange(200) for _ in range(n)]


for sub in ('capi', 'config'):
    for old in glob.glob(os.path.join(folder(sub), '*')):
        os.remove(old)

# fuzz_capi (fuzz/capi/fuzz_capi.c): head (profile, accel box, clamp, period, clock), preset,
# robot, cost (desktop 1 in 32, tree depth), seed (8), sns, stale timeout, [period], accel, margin,
# twist maxima (2), one byte per joint (narrowed limits, velocity), [clock tick]; then a program
# of calls (op % 16: 0-6 step, 7 search, 8 goals, 9 clear, 10 belief reset, 11 reset,
# 12 kinematics, 13 NULLs, 14 not a controller, 15 belief).
# A step: shape (dof, time: 0x10 stale, 0x30 random; 0x40 q by mode; 0x80 qdot), kind (q mode
# 0-5: anywhere, on a limit, past within the margin, beyond it, near-singular, plant or 1e-12
# inside; linear twist mode 0-7: random, zero, at the norm, a hair over, denormal, far over;
# angular twist 0-3: random, zero, the linear mode, at the norm).
# Every step is a record of 64 bytes after its op byte.
def step(shape, qmode, lin, ang):
    return [0, shape, qmode | (lin << 3) | (ang << 6)] + inrange(62)


def step_exact(lin, ang):
    """A valid step at the plant's q, fresh twist, no search budget trouble: byte for byte what
    op_step decodes for shape 0x01 (no q or qdot bytes, dof 7, the program's time)."""
    num = [0, 0x00, 0x80]  # fz_num: mode 0 (in range), u = 0.5
    rec = [0x01, (lin << 3) | (ang << 6)] + num + num + num * 3 + num * 3
    rec += [200] + [200, 0, 3, 0] + [200] + [200]  # no gripper event, 3 units, no ns, a budget
    return [0] + rec + [0] * (64 - len(rec))


def capi_config(head, preset, robot, cost, sns):
    cfg = [head, preset, robot, cost] + inrange(8) + [0 if sns else 1] + inrange(1)
    if head & 0x20:
        cfg += inrange(1)  # period
    cfg += inrange(2) + [100, 200]  # accel, margin; twist maxima 10 m/s and 10 rad/s
    cfg += [rng.randrange(256) for _ in range(7)]  # per joint: narrowed limits, velocity
    if head & 0xc0:
        cfg += inrange(1)  # clock tick
    return cfg


for preset in range(10):
    head = [0x01, 0x09, 0x11, 0x41, 0x29, 0x81, 0xc9, 0x19, 0x02, 0x0b][preset]
    prog = capi_config(head, preset, preset % 3, 0x04 * (preset % 8) + 1, preset % 2 == 0)
    for qmode in range(6):
        prog += step(0x41, qmode, [0, 3, 4, 6, 0, 1][qmode], [0, 1, 3, 2, 2, 0][qmode])
    prog += step(0x01, 0, 3, 1) + step(0x11, 5, 0, 0) + step(0x01, 0, 5, 0) + step(0x41, 4, 7, 0)
    for op in (7, 8, 12, 15, 11, 13, 14, 1, 2):
        prog += [op] + inrange(40)
    write('capi', 'seed-%02d' % preset, prog)
# The desktop profile (head & 7 == 0 and cost & 3 == 0), a two-layer tree.
write('capi', 'seed-desktop', capi_config(0x00, 3, 0, 0x0c, False) + step(0x41, 4, 4, 3) +
      step(0x41, 1, 0, 0) + [7] + inrange(20))
# Regression (commit 622b124): a step with a NULL output must change nothing; the next step's
# acceleration box (limit_output_accel, head & 0x08) starts from what was last sent.
write('capi', 'regression-null-output-accel',
      capi_config(0x09, 1, 0, 0x01, False) + step_exact(4, 0) + step_exact(4, 0) +
      [13, 1] + step_exact(4, 3) + step_exact(3, 1))
write('capi', 'seed-zeros', [0] * 256)

# fuzz_config (fuzz/config/fuzz_config.c): head (name mode, raw or field changes, clock,
# memory), preset (fz_int: a mode byte and two bytes), name (a robot's index), cost (profile,
# tree depth), the number of field changes and the changes, then the cycles' plan and inputs.
for i, head in enumerate([0x00, 0x02, 0x08, 0x30, 0xc0, 0x06, 0x01, 0x00, 0x08, 0x02, 0x00]):
    preset = i - 1  # -1 .. 9: an unknown preset first
    cost = 8 + 8 * (i % 4) if i != 7 else 0x02  # seed-07: the desktop profile
    write('config', 'seed-%02d' % i,
          [head, 0, (preset + 1) & 0xff, 0, i % 3, cost] + inrange(96))
write('config', 'seed-zeros', [0] * 64)

# The recommended preset (PKS_PRESET_PREDIKCS = 10; appended last so that the seeds above keep
# their bytes): the mcu profile, sns on by the preset, a few steps with search budgets.
prog = capi_config(0x01, 10, 0, 0x05, False)
for qmode in range(6):
    prog += step(0x41, qmode, [0, 3, 4, 6, 0, 1][qmode], [0, 1, 3, 2, 2, 0][qmode])
write('capi', 'seed-10', prog)
write('config', 'seed-11', [0x00, 0, 11, 0, 0, 16] + inrange(96))
