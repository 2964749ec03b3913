#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""URDF -> straight-line C++ forward kinematics and geometric Jacobian for one serial chain.

Usage:
  urdf2cpp.py --urdf FILE --root LINK --tip LINK --name NAME --out-dir DIR [--source-label TEXT]

Writes DIR/pks_robots/NAME.hpp and DIR/NAME.cpp (see docs/kinematics.md). The emitted code has
no loop over joints: every fixed transform is folded into numeric constants here, in Python
doubles, and every product with an exact 0 or 1 is dropped while the code is written. The output
depends only on the inputs, so the committed files can be checked byte for byte (robots/regen.py).

Refusals (bad input) print `urdf2cpp: error: FILE: ELEMENT: REASON` on stderr and exit 2.
Stdlib only; run with /usr/bin/python3.
"""

import argparse
import math
import os
import re
import sys
import xml.etree.ElementTree as ET

EXIT_REFUSED = 2

# Constants the generator computes with |c| below this are written as exact 0. URDF exporters
# write numerically-zero angles such as rpy="-6.123E-17 0 0"; without the snap each one would
# cost a multiplication and keep dense rotations dense. Dropping a term of size < 1e-15 (times a
# unit-size cosine, or a position of a few metres) moves the result by far less than the 1e-12
# that the KDL comparison demands.
SNAP = 1e-15

# A C-style decimal number. float() alone would also accept "1_0", "nan", "infinity".
_NUMBER_RE = re.compile(r'^[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$')
_IDENT_RE = re.compile(r'^[A-Za-z_][A-Za-z0-9_]*$')
_URDF_JOINT_TYPES = ('revolute', 'continuous', 'prismatic', 'fixed', 'floating', 'planar')
_CXX_KEYWORDS = frozenset((
    'alignas alignof and and_eq asm auto bitand bitor bool break case catch char char16_t '
    'char32_t class compl const constexpr const_cast continue decltype default delete do double '
    'dynamic_cast else enum explicit export extern false float for friend goto if inline int long '
    'mutable namespace new noexcept not not_eq nullptr operator or or_eq private protected public '
    'register reinterpret_cast return short signed sizeof static static_assert static_cast struct '
    'switch template this thread_local throw true try typedef typeid typename union unsigned '
    'using virtual void volatile wchar_t while xor xor_eq').split())


class Refusal(Exception):
    """Input the generator will not turn into code. element names the offending URDF element."""

    def __init__(self, element, reason):
        Exception.__init__(self, reason)
        self.element = element
        self.reason = reason


# ---------------------------------------------------------------------------------------------
# URDF reading

def _parse_number(text, element, what):
    text = text.strip()
    if not _NUMBER_RE.match(text):
        raise Refusal(element, '%s: malformed number %r' % (what, text))
    value = float(text)
    if not math.isfinite(value):
        raise Refusal(element, '%s: number %r is out of range' % (what, text))
    return value


def _parse_vector3(text, element, what):
    parts = text.split()
    if len(parts) != 3:
        raise Refusal(element, '%s: expected 3 numbers, got %d in %r' % (what, len(parts), text))
    return tuple(_parse_number(p, element, what) for p in parts)


class Joint(object):
    __slots__ = ('name', 'type', 'parent', 'child', 'node')

    def __init__(self, name, jtype, parent, child, node):
        self.name = name
        self.type = jtype
        self.parent = parent
        self.child = child
        self.node = node


def read_urdf(path):
    """Returns (links, joints_by_child): the set of link names and {child link: Joint}."""
    try:
        with open(path, 'rb') as f:
            data = f.read()
    except OSError as e:
        raise Refusal('file', 'cannot read: %s' % (e.strerror or e))
    try:
        root = ET.fromstring(data)
    except ET.ParseError as e:
        raise Refusal('XML', 'syntax error: %s' % e)
    if root.tag != 'robot':
        raise Refusal('<%s>' % root.tag, 'the root element must be <robot>')
    links = set()
    for node in root.findall('link'):
        name = node.get('name')
        if not name:
            raise Refusal('<link>', 'a link has no name attribute')
        if name in links:
            raise Refusal("link '%s'" % name, 'declared twice')
        links.add(name)
    joints_by_child = {}
    joint_names = set()
    for node in root.findall('joint'):
        name = node.get('name')
        if not name:
            raise Refusal('<joint>', 'a joint has no name attribute')
        el = "joint '%s'" % name
        if name in joint_names:
            raise Refusal(el, 'declared twice')
        joint_names.add(name)
        jtype = node.get('type')
        if jtype not in _URDF_JOINT_TYPES:
            raise Refusal(el, 'unknown joint type %r' % jtype)
        ends = []
        for tag in ('parent', 'child'):
            sub = node.find(tag)
            link = sub.get('link') if sub is not None else None
            if not link:
                raise Refusal(el, 'missing <%s link="...">' % tag)
            if link not in links:
                raise Refusal(el, '<%s> names link %r, which the file does not declare' % (tag, link))
            ends.append(link)
        parent, child = ends
        if parent == child:
            raise Refusal(el, 'parent and child are the same link %r (a loop)' % parent)
        if child in joints_by_child:
            raise Refusal("link '%s'" % child,
                          "has two parents (joints '%s' and '%s'); URDF describes a tree"
                          % (joints_by_child[child].name, name))
        joints_by_child[child] = Joint(name, jtype, parent, child, node)
    # A cycle of single-parent links has no root; walking up from each link finds it.
    # Bound: each walk visits at most len(links) links before it stops or repeats.
    done = set()
    for start in sorted(links):
        seen = []
        link = start
        while link not in done and link in joints_by_child:
            if link in seen:
                raise Refusal("link '%s'" % link,
                              'is part of a loop (%s)' % ' -> '.join(seen[seen.index(link):] + [link]))
            seen.append(link)
            link = joints_by_child[link].parent
        done.update(seen)
        done.add(start)
    return links, joints_by_child


def find_chain(links, joints_by_child, root, tip):
    """The joints from root to tip, in order."""
    for label, link in (('root', root), ('tip', tip)):
        if link not in links:
            raise Refusal("link '%s'" % link, 'no such link (given as --%s)' % label)
    if root == tip:
        raise Refusal("link '%s'" % tip, 'tip and root are the same link')
    chain = []
    link = tip
    # Bound: read_urdf proved there is no loop, so the walk ends within len(links) steps.
    while link != root:
        joint = joints_by_child.get(link)
        if joint is None:
            raise Refusal("link '%s'" % tip, "is not a descendant of root link '%s'" % root)
        chain.append(joint)
        link = joint.parent
    chain.reverse()
    return chain


def _rpy_matrix(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll), URDF's fixed-axis convention, as rows."""
    sr, cr = math.sin(roll), math.cos(roll)
    sp, cp = math.sin(pitch), math.cos(pitch)
    sy, cy = math.sin(yaw), math.cos(yaw)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def snap(c):
    return 0.0 if abs(c) < SNAP else c


class ChainJoint(object):
    """One joint of the chain with its URDF data checked and converted."""

    def __init__(self, joint):
        node = joint.node
        el = "joint '%s'" % joint.name
        self.name = joint.name
        self.type = joint.type
        if self.type in ('floating', 'planar'):
            raise Refusal(el, "joint type '%s' is not supported in the chain (only revolute, "
                              "continuous, prismatic and fixed)" % self.type)
        origin = node.find('origin')
        xyz = (0.0, 0.0, 0.0)
        rpy = (0.0, 0.0, 0.0)
        if origin is not None:
            if origin.get('xyz') is not None:
                xyz = _parse_vector3(origin.get('xyz'), el, '<origin xyz>')
            if origin.get('rpy') is not None:
                rpy = _parse_vector3(origin.get('rpy'), el, '<origin rpy>')
        self.xyz = [snap(v) for v in xyz]
        self.rot = [[snap(v) for v in row] for row in _rpy_matrix(*rpy)]
        self.axis = None
        self.lower = self.upper = self.velocity = None
        if self.type == 'fixed':
            return  # the axis of a fixed joint means nothing (Fetch writes 0 0 0 there)
        if node.find('mimic') is not None:
            raise Refusal(el, "is a mimic joint (of '%s'); a mimic joint inside the chain would "
                              "make the chain's joints dependent" % node.find('mimic').get('joint'))
        axis_node = node.find('axis')
        axis = (1.0, 0.0, 0.0)  # URDF's default
        if axis_node is not None and axis_node.get('xyz') is not None:
            axis = _parse_vector3(axis_node.get('xyz'), el, '<axis xyz>')
        norm = math.sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2])
        if norm == 0.0:
            raise Refusal(el, 'zero <axis> on a movable joint')
        self.axis = [snap(a / norm) for a in axis]
        limit = node.find('limit')
        if limit is None:
            raise Refusal(el, '%s joint without <limit>; its velocity limit is needed' % self.type)
        if limit.get('velocity') is None:
            raise Refusal(el, '<limit> has no velocity attribute')
        self.velocity = _parse_number(limit.get('velocity'), el, '<limit velocity>')
        if self.velocity <= 0.0:
            raise Refusal(el, '<limit velocity> must be positive, got %r' % limit.get('velocity'))
        if self.type == 'continuous':
            # Unbounded whatever <limit> says: urdfdom reports 0/0 for a missing lower/upper.
            self.lower, self.upper = -math.inf, math.inf
            return
        # URDF's default for a missing lower/upper is 0.
        self.lower = _parse_number(limit.get('lower', '0'), el, '<limit lower>')
        self.upper = _parse_number(limit.get('upper', '0'), el, '<limit upper>')
        if self.lower > self.upper:
            raise Refusal(el, '<limit> lower %r > upper %r' % (self.lower, self.upper))


# ---------------------------------------------------------------------------------------------
# Straight-line code with constant folding.
#
# A scalar is either a Python float (a constant) or a Var: the name of a C value, possibly
# negated. Every sum that is not a constant or a single +-variable becomes one named
# `const double` temporary.

class Var(object):
    __slots__ = ('name', 'neg')

    def __init__(self, name, neg=False):
        self.name = name
        self.neg = neg

    def negated(self):
        return Var(self.name, not self.neg)


class Code(object):
    def __init__(self):
        self.statements = []  # (name, text, deps) in emission order
        self.names = set()

    def add(self, name, rhs, deps):
        assert name not in self.names, name
        self.names.add(name)
        self.statements.append((name, 'const double %s = %s;' % (name, rhs), deps))
        return Var(name)

    @staticmethod
    def product(a, b):
        """One term of a sum: (coefficient, factor names), or None when it is exactly 0."""
        coef = 1.0
        factors = []
        for x in (a, b):
            if isinstance(x, Var):
                factors.append(x.name)
                if x.neg:
                    coef = -coef
            else:
                coef *= x
        coef = snap(coef)
        if coef == 0.0:
            return None
        return coef, tuple(factors)

    @staticmethod
    def rhs(terms):
        """Folds constants; returns a float, a Var, or (C text, deps) for a new value."""
        const = 0.0
        var_terms = []
        for t in terms:
            if t is None:
                continue
            coef, factors = t
            if factors:
                var_terms.append(t)
            else:
                const += coef
        const = snap(const)
        if not var_terms:
            return const
        if const == 0.0 and len(var_terms) == 1:
            coef, factors = var_terms[0]
            if len(factors) == 1 and abs(coef) == 1.0:
                return Var(factors[0], coef < 0.0)
        text = ''
        deps = []
        for coef, factors in var_terms:
            parts = ([] if abs(coef) == 1.0 else [repr(abs(coef))]) + list(factors)
            body = ' * '.join(parts)
            if not text:
                text = ('-' if coef < 0.0 else '') + body
            else:
                text += (' - ' if coef < 0.0 else ' + ') + body
            deps.extend(factors)
        if const != 0.0:
            text += (' - ' if const < 0.0 else ' + ') + repr(abs(const))
        return text, deps

    def value(self, name, terms):
        r = self.rhs(terms)
        if isinstance(r, tuple):
            return self.add(name, r[0], r[1])
        return r

    def sum_of_products(self, name, pairs):
        return self.value(name, [self.product(a, b) for a, b in pairs])

    # 3x3 matrices are lists of rows; vectors are lists.
    def matmul(self, prefix, A, B):
        return [[self.sum_of_products('%s_%d%d' % (prefix, r, c), [(A[r][k], B[k][c]) for k in range(3)])
                 for c in range(3)] for r in range(3)]

    def transform_point(self, name, R, p, t):
        """p + R t."""
        return [self.value('%s_%d' % (name, r), [self.product(p[r], 1.0)] +
                           [self.product(R[r][k], t[k]) for k in range(3)]) for r in range(3)]

    def matvec(self, name, R, v):
        return [self.sum_of_products('%s_%d' % (name, r), [(R[r][k], v[k]) for k in range(3)])
                for r in range(3)]


def _const_compose(R1, p1, R2, p2):
    """(R1, p1) * (R2, p2) on Python floats."""
    R = [[snap(sum(R1[r][k] * R2[k][c] for k in range(3))) for c in range(3)] for r in range(3)]
    p = [snap(p1[r] + sum(R1[r][k] * p2[k] for k in range(3))) for r in range(3)]
    return R, p


_IDENTITY = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]


def _axis_rotation(axis, c, s):
    """Rotation by q about a unit axis: a a^T + cos q (I - a a^T) + sin q [a]x.

    Written with constant coefficients so that a unit x/y/z axis folds to the textbook
    cos/sin matrix with exact 0 and 1 entries."""
    skew = [[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]]
    R = []
    for r in range(3):
        row = []
        for k in range(3):
            aa = snap(axis[r] * axis[k])
            row.append([(aa, 1.0), ((1.0 if r == k else 0.0) - aa, c), (skew[r][k], s)])
        R.append(row)
    return R


def _negated(term):
    return None if term is None else (-term[0], term[1])


def build(chain_joints):
    """Emits the chain products; returns (code, pos, rot, jac, dof) with symbolic outputs."""
    code = Code()
    R_cur = _IDENTITY
    p_cur = [0.0, 0.0, 0.0]
    # Fixed transforms not yet applied; consecutive fixed joints and the joint origins that
    # follow them become one constant transform.
    R_pend = _IDENTITY
    p_pend = [0.0, 0.0, 0.0]
    columns = []  # (type, z, p) per movable joint
    j = 0
    for jt in chain_joints:
        R_pend, p_pend = _const_compose(R_pend, p_pend, jt.rot, jt.xyz)
        if jt.type == 'fixed':
            continue
        # Frame of joint j at q_j = 0: (R_cur, p_cur) * pending.
        R_pre = code.matmul('r%d' % j, R_cur, R_pend)
        p_pre = code.transform_point('p%d' % j, R_cur, p_cur, p_pend)
        R_pend, p_pend = _IDENTITY, [0.0, 0.0, 0.0]
        z = code.matvec('z%d' % j, R_pre, jt.axis)
        columns.append((jt.type, z, p_pre))
        if jt.type == 'prismatic':
            d = Var('q[%d]' % j)
            R_cur = R_pre
            p_cur = [code.value('t%d_%d' % (j, r), [code.product(p_pre[r], 1.0), code.product(z[r], d)])
                     for r in range(3)]
        else:
            # All angles' sin/cos in one pks::math::sincos_n call (no libm, the same bits on
            # every target, vectorised across joints), emitted once before the first use.
            if 'sc' not in code.names:
                code.names.add('sc')
                code.statements.append(
                    ('sc', 'double sn[kDof], cs[kDof];\n  ::pks::math::sincos_n<kDof>(q, sn, cs);', []))
            s = code.add('s%d' % j, 'sn[%d]' % j, ['sc'])
            c = code.add('c%d' % j, 'cs[%d]' % j, ['sc'])
            Rq = _axis_rotation(jt.axis, c, s)
            Rj = [[code.value('a%d_%d%d' % (j, r, k), [code.product(coef, x) for coef, x in Rq[r][k]])
                   for k in range(3)] for r in range(3)]
            R_cur = code.matmul('g%d' % j, R_pre, Rj)
            p_cur = p_pre
        j += 1
    # The tip's own fixed offset (and any fixed joints before it).
    R_tip = code.matmul('rt', R_cur, R_pend)
    p_tip = code.transform_point('pt', R_cur, p_cur, p_pend)
    jac = []
    for j, (jtype, z, p) in enumerate(columns):
        if jtype == 'prismatic':
            jac.append(list(z) + [0.0, 0.0, 0.0])
            continue
        d = [code.value('d%d_%d' % (j, r), [code.product(p_tip[r], 1.0), code.product(p[r], -1.0)])
             for r in range(3)]
        # v = z x (p_tip - p_j)
        v = [code.rhs([code.product(z[(r + 1) % 3], d[(r + 2) % 3]),
                       _negated(code.product(z[(r + 2) % 3], d[(r + 1) % 3]))])
             for r in range(3)]
        jac.append(v + list(z))
    return code, p_tip, R_tip, jac, len(columns)


# ---------------------------------------------------------------------------------------------
# Emission

def _c_string(text):
    out = []
    for ch in text:
        o = ord(ch)
        if ch in '\\"':
            out.append('\\' + ch)
        elif 0x20 <= o < 0x7f:
            out.append(ch)
        else:
            out.extend('\\%03o' % b for b in ch.encode('utf-8'))
    return '"' + ''.join(out) + '"'


def _c_double(v):
    if v == math.inf:
        return 'kInf'
    if v == -math.inf:
        return '-kInf'
    return repr(float(v))


def _assignment(target, value):
    """Text and deps of `target = value;` for a float, a Var or (text, deps)."""
    if isinstance(value, tuple):
        return '%s = %s;' % (target, value[0]), list(value[1])
    if isinstance(value, Var):
        return '%s = %s%s;' % (target, '-' if value.neg else '', value.name), [value.name]
    return '%s = %s;' % (target, repr(snap(value))), []


def _function(signature, code, outputs, params):
    """Body with only the statements that the outputs need, in emission order."""
    lines = []
    needed = set()
    out_lines = []
    for target, value in outputs:
        text, deps = _assignment(target, value)
        out_lines.append(text)
        needed.update(deps)
    by_name = dict((name, deps) for name, _, deps in code.statements)
    stack = list(needed)
    # Bound: each statement name enters `needed` once.
    while stack:
        name = stack.pop()
        for dep in by_name.get(name, ()):
            if dep not in needed:
                needed.add(dep)
                stack.append(dep)
    body = [text for name, text, _ in code.statements if name in needed] + out_lines
    joined = '\n'.join(body)
    for param in params:
        if not re.search(r'\b%s\b' % param, joined):
            lines.append('  (void)%s;' % param)
    lines.extend('  ' + b for b in body)
    return '%s {\n%s\n}\n' % (signature, '\n'.join(lines))


def _lanes_function(signature, code, outputs, params):
    """The same body as _function(), on ::pks::lanes::V instead of double: every array is
    [entry][kLanes] (entry i of lane l at [i * kLanes + l]), so each lane computes exactly the
    scalar function's operations on its own values."""
    scalar = _function(signature, code, outputs, params)
    body = scalar[scalar.index('{\n') + 2:scalar.rindex('\n}')]
    out = []
    for line in body.split('\n'):
        text = line.strip()
        if text.startswith('double sn[kDof], cs[kDof];'):
            out.append('  double sn[kDof * ::pks::lanes::kLanes], cs[kDof * ::pks::lanes::kLanes];')
            continue
        if text.startswith('::pks::math::sincos_n<kDof>(q, sn, cs);'):
            out.append('  ::pks::math::sincos_n<kDof * ::pks::lanes::kLanes>(q, sn, cs);')
            continue
        text = re.sub(r'\b(sn|cs|q)\[(\d+)\]', r'::pks::lanes::load(\1 + \2 * ::pks::lanes::kLanes)', text)
        m = re.match(r'const double (\w+) = (.*);$', text)
        if m:
            rhs = m.group(2)
            if re.fullmatch(r'-?[0-9.e+-]+', rhs):
                rhs = '::pks::lanes::splat(%s)' % rhs
            out.append('  const ::pks::lanes::V %s = %s;' % (m.group(1), rhs))
            continue
        m = re.match(r'(pos|rot|J)\[(\d+)\] = (.*);$', text)
        if m:
            rhs = m.group(3)
            if re.fullmatch(r'-?[0-9.e+-]+', rhs):
                rhs = '::pks::lanes::splat(%s)' % rhs
            out.append('  ::pks::lanes::store(%s + %s * ::pks::lanes::kLanes, %s);' % (m.group(1), m.group(2), rhs))
            continue
        out.append('  ' + text)
    return '%s {\n%s\n}\n' % (signature, '\n'.join(out))


_JOINT_TYPE_CXX = {
    'revolute': '::pks::JointType::kRevolute',
    'continuous': '::pks::JointType::kContinuous',
    'prismatic': '::pks::JointType::kPrismatic',
}


def licence_lines(source_label, data_licence):
    """The SPDX line (second line of every generated file) and, when the URDF's kinematic data
    carry a licence of their own (an SPDX identifier), the line that says whose they are."""
    if not data_licence:
        return '// SPDX-License-Identifier: MIT\n'
    if not re.match(r'^[A-Za-z0-9.+-]+$', data_licence):
        raise Refusal('licence', 'not an SPDX identifier: %r' % data_licence)
    return ('// SPDX-License-Identifier: MIT AND %s\n'
            '// The kinematic parameters below come from %s (%s); see NOTICE.\n'
            % (data_licence, source_label, data_licence))


def generate(urdf_path, root, tip, name, source_label, data_licence=None):
    """Returns (header text, source text). Raises Refusal on bad input."""
    links, joints_by_child = read_urdf(urdf_path)
    chain = [ChainJoint(j) for j in find_chain(links, joints_by_child, root, tip)]
    movable = [j for j in chain if j.type != 'fixed']
    if not movable:
        raise Refusal("link '%s'" % tip, "the chain from '%s' has no movable joint" % root)
    code, pos, rot, jac, dof = build(chain)
    assert dof == len(movable)

    first = ('// generated from %s (root %s, tip %s) by robots/urdf2cpp.py; do not edit\n'
             % (source_label, root, tip)) + licence_lines(source_label, data_licence)
    ns_open = 'namespace pks {\nnamespace robots {\nnamespace %s {\n' % name
    ns_close = '}  // namespace %s\n}  // namespace robots\n}  // namespace pks\n' % name

    header = (first +
              '// Forward kinematics and geometric Jacobian of the chain %s -> %s.\n'
              '// Layouts (pks/robot_model.hpp): q[kDof]; pos[3]; rot 3x3 column-major; J 6 x kDof\n'
              '// column-major, rows vx vy vz wx wy wz in root axes, reference point at the tip origin.\n'
              '// Straight-line code without allocation; each call reads all of q before it writes an\n'
              '// output. Thread-safe (no state).\n'
              '#pragma once\n\n'
              '#include "pks/robot_model.hpp"\n\n' % (root, tip) +
              ns_open + '\n' +
              'constexpr int kDof = %d;\n\n' % dof +
              'void fk(const double* q, double* pos, double* rot);\n'
              'void jacobian(const double* q, double* J);\n'
              'void fk_jacobian(const double* q, double* pos, double* rot, double* J);\n'
              '// fk_jacobian for kLanes joint vectors at once (pks/lanes.hpp): q[kDof][kLanes],\n'
              '// pos[3][kLanes], rot[9][kLanes], J[6 * kDof][kLanes]; lane l is fk_jacobian of lane l\n'
              '// bit for bit.\n'
              'void fk_jacobian_lanes(const double* q, double* pos, double* rot, double* J);\n\n'
              'extern const ::pks::RobotModel kModel;\n\n' +
              ns_close)

    pose_out = [('pos[%d]' % r, pos[r]) for r in range(3)]
    pose_out += [('rot[%d]' % (3 * c + r), rot[r][c]) for c in range(3) for r in range(3)]
    jac_out = [('J[%d]' % (6 * j + r), jac[j][r]) for j in range(dof) for r in range(6)]

    src = [first,
           '#include "pks_robots/%s.hpp"\n\n#include <limits>\n\n#include "pks/lanes.hpp"\n#include "pks/math.hpp"\n\n' % name,
           ns_open, '\nnamespace {\n\n',
           'constexpr double kInf = std::numeric_limits<double>::infinity();\n\n',
           'constexpr const char* kJointNames[kDof] = {\n',
           ''.join('    %s,\n' % _c_string(j.name) for j in movable), '};\n',
           'constexpr ::pks::JointType kJointTypes[kDof] = {\n',
           ''.join('    %s,\n' % _JOINT_TYPE_CXX[j.type] for j in movable), '};\n',
           'constexpr double kLower[kDof] = {%s};\n' % ', '.join(_c_double(j.lower) for j in movable),
           'constexpr double kUpper[kDof] = {%s};\n' % ', '.join(_c_double(j.upper) for j in movable),
           'constexpr double kVelocity[kDof] = {%s};\n' % ', '.join(_c_double(j.velocity) for j in movable),
           '\n}  // namespace\n\n',
           _function('void fk(const double* q, double* pos, double* rot)', code, pose_out,
                     ['q', 'pos', 'rot']), '\n',
           _function('void jacobian(const double* q, double* J)', code, jac_out, ['q', 'J']), '\n',
           _function('void fk_jacobian(const double* q, double* pos, double* rot, double* J)', code,
                     pose_out + jac_out, ['q', 'pos', 'rot', 'J']), '\n',
           '#if PKS_HAS_LANES\n',
           _lanes_function('void fk_jacobian_lanes(const double* q, double* pos, double* rot, double* J)',
                           code, pose_out + jac_out, ['q', 'pos', 'rot', 'J']),
           '#endif\n\n',
           # constexpr: constant-initialised, so the model is plain read-only data (flash).
           'constexpr ::pks::RobotModel kModel = {\n'
           '    %s,\n    %s,\n    %s,\n    %s,\n'
           '    kDof,\n    kJointNames,\n    kJointTypes,\n    kLower,\n    kUpper,\n    kVelocity,\n'
           '    &fk,\n    &jacobian,\n    &fk_jacobian,\n#if PKS_HAS_LANES\n    &fk_jacobian_lanes,\n#else\n    nullptr,\n#endif\n};\n\n'
           % (_c_string(name), _c_string(source_label), _c_string(root), _c_string(tip)),
           ns_close]
    return header, ''.join(src)


def check_name(name):
    if not _IDENT_RE.match(name) or name in _CXX_KEYWORDS or '__' in name or name.startswith('_'):
        raise Refusal('--name', '%r is not usable as a C++ namespace name' % name)


def check_label(label):
    if any(ord(ch) < 0x20 for ch in label):
        raise Refusal('--source-label', 'must be one line of printable text')


def write_text(path, text):
    tmp = path + '.tmp'
    with open(tmp, 'w', encoding='utf-8', newline='\n') as f:
        f.write(text)
    os.replace(tmp, path)


def write_robot(out_dir, name, header, source):
    os.makedirs(os.path.join(out_dir, 'pks_robots'), exist_ok=True)
    write_text(os.path.join(out_dir, 'pks_robots', name + '.hpp'), header)
    write_text(os.path.join(out_dir, name + '.cpp'), source)


class _ArgParser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        sys.stderr.write('urdf2cpp: error: %s\n' % message)
        sys.exit(EXIT_REFUSED)


def main(argv=None):
    ap = _ArgParser(prog='urdf2cpp.py', description=__doc__.split('\n')[0])
    ap.add_argument('--urdf', required=True, help='URDF file')
    ap.add_argument('--root', required=True, help='link the pose and Jacobian are expressed in')
    ap.add_argument('--tip', required=True, help='link whose origin is the end effector')
    ap.add_argument('--name', required=True, help='C++ namespace and file name of the robot')
    ap.add_argument('--out-dir', required=True, help='writes OUT/pks_robots/NAME.hpp and OUT/NAME.cpp')
    ap.add_argument('--source-label', help='text for the first line and RobotModel::source '
                                           '(default: --urdf as given)')
    ap.add_argument('--data-licence', help="SPDX identifier of the URDF's kinematic data, "
                                           'written into the generated files (see NOTICE)')
    args = ap.parse_args(argv)
    label = args.source_label if args.source_label is not None else args.urdf
    try:
        check_name(args.name)
        check_label(label)
        header, source = generate(args.urdf, args.root, args.tip, args.name, label,
                                  args.data_licence)
    except Refusal as r:
        sys.stderr.write('urdf2cpp: error: %s: %s: %s\n' % (args.urdf, r.element, r.reason))
        return EXIT_REFUSED
    try:
        write_robot(args.out_dir, args.name, header, source)
    except OSError as e:
        sys.stderr.write('urdf2cpp: error: cannot write into %s: %s\n' % (args.out_dir, e))
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
