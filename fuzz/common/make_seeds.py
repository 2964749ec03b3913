#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# Writes the committed seed corpora of fuzz/capi and fuzz/config (run from anywhere; stdlib
# only; deterministic). The seeds are small: libFuzzer grows its own corpus from them, in a
# working copy (cmake/RunFuzzer.cmake), never in these folders.
import os
import random

here = os.path.dirname(os.path.abspath(__file__))
rng = random.Random(20261213)


def write(sub, name, data):
    d = os.path.join(here, '..', sub, 'corpus')
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), 'wb') as f:
        f.write(bytes(data))


def rand(n):
    return [rng.randrange(256) for _ in range(n)]


# fuzz_capi: header byte (profile, flags, clock mode), preset, robot, then configuration bytes,
# then a program of calls (op % 16: 0-6 step, 7 search, 8 goals, ... 15 belief).
for i, head in enumerate([0x01, 0x00, 0x41, 0x81, 0xc9, 0x19, 0x29]):
    prog = [head, i % 7, i % 3] + rand(20)
    for k in range(12):
        op = [0, 0, 0, 7, 8, 12, 15, 11, 13, 14, 1, 2][k]
        prog += [op] + [rng.randrange(200) for _ in range(40)]
    write('capi', 'seed-%02d' % i, prog)
write('capi', 'seed-zeros', [0] * 256)

# fuzz_config: header byte (name mode, raw or field changes, clock, memory), preset, then changes.
for i, head in enumerate([0x00, 0x02, 0x08, 0x30, 0xc0, 0x06, 0x01]):
    write('config', 'seed-%02d' % i, [head, i % 7, 0, 5] + [rng.randrange(200) for _ in range(96)])
write('config', 'seed-zeros', [0] * 64)
