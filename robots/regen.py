#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Regenerates every robot of robots/robots.txt plus the registry.

Usage: regen.py [--out-dir DIR] [--shared DIR]
  --out-dir  where to write (default: robots/generated beside this script)
  --shared   the shared/ folder with the URDFs (default: ../shared beside the repository)

The source label of each robot is its URDF path relative to shared/ (e.g.
shared/robots/fetch/fetch.urdf), so the bytes do not depend on where the checkout is.
Generated files in DIR that the manifest no longer names are removed. Exit 2 on a refusal or a
bad manifest line, with the generator's message.
"""

import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import urdf2cpp  # noqa: E402  (beside this script)

MANIFEST = os.path.join(HERE, 'robots.txt')
REGISTRY_FIRST_LINE = ('// generated from robots/robots.txt by robots/regen.py; do not edit\n'
                       '// SPDX-License-Identifier: MIT\n')


def read_manifest(path):
    robots = []
    with open(path, encoding='utf-8') as f:
        for lineno, line in enumerate(f, 1):
            line = line.split('#', 1)[0].strip()
            if not line:
                continue
            fields = line.split()
            if len(fields) != 5:
                raise urdf2cpp.Refusal('line %d' % lineno,
                                       'expected NAME URDF ROOT TIP LICENCE, got %r' % line)
            name = fields[0]
            urdf2cpp.check_name(name)
            if any(r[0] == name for r in robots):
                raise urdf2cpp.Refusal('line %d' % lineno, 'robot %r listed twice' % name)
            robots.append(tuple(fields))
    if not robots:
        raise urdf2cpp.Refusal('manifest', 'names no robot')
    return robots


def registry(names):
    header = (REGISTRY_FIRST_LINE +
              '// Every generated robot, chosen by name (RobotModel::name).\n'
              '#pragma once\n\n'
              '#include "pks/robot_model.hpp"\n\n'
              'namespace pks {\nnamespace robots {\n\n'
              '// kCount entries, in robots/robots.txt order.\n'
              'extern const ::pks::RobotModel* const kAll[];\n'
              'extern const int kCount;\n\n'
              '// The robot called `name`, or nullptr when there is none (or name is nullptr).\n'
              '// O(kCount * length of the name); no allocation.\n'
              'const ::pks::RobotModel* find(const char* name);\n\n'
              '}  // namespace robots\n}  // namespace pks\n')
    source = (REGISTRY_FIRST_LINE +
              '#include "pks_robots/registry.hpp"\n\n' +
              ''.join('#include "pks_robots/%s.hpp"\n' % n for n in names) +
              '\nnamespace pks {\nnamespace robots {\n\n'
              'const ::pks::RobotModel* const kAll[] = {\n' +
              ''.join('    &%s::kModel,\n' % n for n in names) +
              '};\n'
              'const int kCount = %d;\n\n' % len(names) +
              'namespace {\n\n'
              'bool same_name(const char* a, const char* b) {\n'
              '  // Bound: stops at the first difference or at the NUL that ends both strings.\n'
              '  while (*a != \'\\0\' && *a == *b) {\n'
              '    ++a;\n'
              '    ++b;\n'
              '  }\n'
              '  return *a == *b;\n'
              '}\n\n'
              '}  // namespace\n\n'
              'const ::pks::RobotModel* find(const char* name) {\n'
              '  if (name == nullptr) return nullptr;\n'
              '  for (int i = 0; i < kCount; ++i) {  // bound: kCount\n'
              '    if (same_name(kAll[i]->name, name)) return kAll[i];\n'
              '  }\n'
              '  return nullptr;\n'
              '}\n\n'
              '}  // namespace robots\n}  // namespace pks\n')
    return header, source


def is_generated(path):
    try:
        with open(path, encoding='utf-8', errors='replace') as f:
            first = f.readline()
    except OSError:
        return False
    return first.startswith('// generated from ') and first.rstrip().endswith('do not edit') and (
        'by robots/urdf2cpp.py' in first or 'by robots/regen.py' in first)


def main(argv=None):
    ap = argparse.ArgumentParser(prog='regen.py', description=__doc__.split('\n')[0])
    ap.add_argument('--out-dir', default=os.path.join(HERE, 'generated'))
    ap.add_argument('--shared', default=os.path.join(os.path.dirname(HERE), '..', 'shared'))
    args = ap.parse_args(argv)
    shared = os.path.normpath(args.shared)
    try:
        robots = read_manifest(MANIFEST)
    except urdf2cpp.Refusal as r:
        sys.stderr.write('regen: error: %s: %s: %s\n' % (MANIFEST, r.element, r.reason))
        return 2
    outputs = {}
    for name, urdf, root, tip, licence in robots:
        path = os.path.join(shared, urdf)
        try:
            header, source = urdf2cpp.generate(path, root, tip, name, 'shared/' + urdf, licence)
        except urdf2cpp.Refusal as r:
            sys.stderr.write('regen: error: %s: %s: %s\n' % (path, r.element, r.reason))
            return 2
        outputs[os.path.join('pks_robots', name + '.hpp')] = header
        outputs[name + '.cpp'] = source
    header, source = registry([r[0] for r in robots])
    outputs[os.path.join('pks_robots', 'registry.hpp')] = header
    outputs['registry.cpp'] = source
    os.makedirs(os.path.join(args.out_dir, 'pks_robots'), exist_ok=True)
    for rel in sorted(outputs):
        urdf2cpp.write_text(os.path.join(args.out_dir, rel), outputs[rel])
    for sub, ext in (('pks_robots', '.hpp'), ('', '.cpp')):
        folder = os.path.join(args.out_dir, sub)
        for fname in sorted(os.listdir(folder)):
            rel = os.path.join(sub, fname) if sub else fname
            if fname.endswith(ext) and rel not in outputs and is_generated(os.path.join(folder, fname)):
                os.remove(os.path.join(folder, fname))
                print('regen: removed stale %s' % rel)
    print('regen: %d robots into %s' % (len(robots), args.out_dir))
    return 0


if __name__ == '__main__':
    sys.exit(main())
