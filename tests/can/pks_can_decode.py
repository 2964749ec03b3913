#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Independent decoder of predikcs' CAN protocol (docs/can-protocol.md) for candump captures.

It shares no code with the C implementation: the CRCs, layouts and sequence rules are written
again here from the document, the capture is read by python-can (Debian's python3-can), and
the DBC file (port/predikcs.dbc) is parsed and used as a second decoder of every frame.

  pks_can_decode.py golden                 frames for tests/can/test_can_protocol.cpp
  pks_can_decode.py selftest --dbc F       the DBC against the document: every message of the
                                           default installation, random fields, both decoders
  pks_can_decode.py show LOG [--dbc F] [--start S] [--limit N]
                                           print frames decoded (make can-demo)
  pks_can_decode.py check LOG --dbc F [--nodes 0x11,..] [--cycles N --first-seq S]
                   [--tx-full K] [--invalid N] [--error-frames N] [--json OUT]
      checks that every protocol frame decodes the same by the document and by the DBC, that
      the controller's VELOCITY frames are accounted for by sequence number (each of the N
      cycles from S has exactly one frame per drive, K missing at most when the loop counted K
      frames not sent), that STATE counters advance by one, and that exactly N frames (--invalid)
      fail their checks. Exits 1 on any mismatch.
"""
import argparse
import json
import re
import struct
import sys

ID_CONTROL = 0x010
BASE_STATE = 0x180
BASE_VELOCITY = 0x200
BASE_HEARTBEAT = 0x700
CMD_NAMES = {0: "DISABLE", 1: "ENABLE", 2: "QUICK_STOP", 3: "FAULT_RESET"}
STATE_NAMES = {0: "DISABLED", 1: "ENABLED", 2: "QUICK_STOP", 3: "WATCHDOG", 4: "CHECK_STOP",
               5: "FAULT"}
NMT_NAMES = {0x00: "BOOTUP", 0x04: "STOPPED", 0x05: "OPERATIONAL", 0x7F: "PRE_OPERATIONAL"}
ERR_CLASSES = {0x1: "TX_TIMEOUT", 0x2: "LOSTARB", 0x4: "CRTL", 0x8: "PROT", 0x10: "TRX",
               0x20: "ACK", 0x40: "BUSOFF", 0x80: "BUSERROR", 0x100: "RESTARTED"}


def crc16_ccitt_false(data):
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def crc8_autosar(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x2F) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def checked_bytes(can_id, dlc, payload):
    """The document's check input: identifier (2 bytes LE), frame length, payload before the
    CRC."""
    return bytes([can_id & 0xFF, (can_id >> 8) & 0xFF, dlc]) + bytes(payload)


def kind_of(can_id):
    node = can_id & 0x7F
    fn = can_id & 0x780
    if can_id == ID_CONTROL:
        return "CONTROL", 0
    if node and fn == BASE_STATE:
        return "STATE", node
    if node and fn == BASE_VELOCITY:
        return "VELOCITY", node
    if node and fn == BASE_HEARTBEAT:
        return "HEARTBEAT", node
    return None, 0


def decode(can_id, data):
    """Returns (kind, fields) or (kind, None, reason) by the document alone."""
    kind, node = kind_of(can_id)
    d = bytes(data)
    if kind is None:
        return None, None, "unknown identifier"
    if kind == "HEARTBEAT":
        if len(d) != 1:
            return kind, None, "wrong length"
        return kind, {"node": node, "nmt": d[0]}, None
    if len(d) != 8:
        return kind, None, "wrong length"
    if kind == "STATE":
        if crc8_autosar(checked_bytes(can_id, 8, d[:7])) != d[7]:
            return kind, None, "check failed"
        pos, vel = struct.unpack_from("<ih", d, 0)
        state, counter = d[6] & 0x0F, d[6] >> 4
        if state not in STATE_NAMES:
            return kind, None, "field out of range"
        return kind, {"node": node, "position": pos, "velocity": vel, "state": state,
                      "counter": counter}, None
    if struct.unpack_from("<H", d, 6)[0] != crc16_ccitt_false(checked_bytes(can_id, 8, d[:6])):
        return kind, None, "check failed"
    if kind == "VELOCITY":
        vel, seq = struct.unpack_from("<iH", d, 0)
        return kind, {"node": node, "velocity": vel, "seq": seq}, None
    cmd, target, seq, reserved = d[0], d[1], struct.unpack_from("<H", d, 2)[0], d[4:6]
    if cmd not in CMD_NAMES or target > 127 or reserved != b"\0\0":
        return kind, None, "field out of range"
    return kind, {"command": cmd, "node": target, "seq": seq}, None


def encode_velocity(node, vel, seq):
    can_id = BASE_VELOCITY + node
    body = struct.pack("<iH", vel, seq)
    return can_id, body + struct.pack("<H", crc16_ccitt_false(checked_bytes(can_id, 8, body)))


def encode_control(cmd, node, seq):
    body = struct.pack("<BBHH", cmd, node, seq, 0)
    return ID_CONTROL, body + struct.pack("<H", crc16_ccitt_false(checked_bytes(ID_CONTROL, 8, body)))


def encode_state(node, pos, vel, state, counter):
    can_id = BASE_STATE + node
    body = struct.pack("<ihB", pos, vel, state | (counter << 4))
    return can_id, body + bytes([crc8_autosar(checked_bytes(can_id, 8, body))])


def golden():
    # The C tests compare against these (tests/can/test_can_protocol.cpp, test_golden_frames).
    frames = [encode_velocity(0x11, 1234567, 42), encode_velocity(0x17, -1000000, 0xFFFF),
              encode_state(0x11, -2500000, -1500, 1, 9), encode_control(1, 0, 7),
              encode_control(2, 0x13, 300), (0x701, bytes([0x05]))]
    for can_id, data in frames:
        print("%03X#%s" % (can_id, data.hex().upper()))


# ---- DBC -------------------------------------------------------------------------------------

SG_RE = re.compile(r'^\s*SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)')
BO_RE = re.compile(r'^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)')


def parse_dbc(path):
    """{id: (name, dlc, [(signal, start, length, little_endian, signed, factor, offset)])}"""
    msgs = {}
    cur = None
    with open(path, encoding="ascii") as f:
        for line in f:
            m = BO_RE.match(line)
            if m:
                cur = int(m.group(1))
                msgs[cur] = (m.group(2), int(m.group(3)), [])
                continue
            m = SG_RE.match(line)
            if m and cur is not None:
                msgs[cur][2].append((m.group(1), int(m.group(2)), int(m.group(3)),
                                     m.group(4) == "1", m.group(5) == "-",
                                     float(m.group(6)), float(m.group(7))))
            elif not line.strip():
                cur = None
    return msgs


def dbc_decode(msg, data):
    """Raw integer values of every signal (little-endian Intel signals only)."""
    name, dlc, signals = msg
    raw = int.from_bytes(bytes(data), "little")
    out = {}
    for sig, start, length, little, signed, factor, offset in signals:
        if not little:
            raise ValueError("big-endian signal %s not expected" % sig)
        v = (raw >> start) & ((1 << length) - 1)
        if signed and v & (1 << (length - 1)):
            v -= 1 << length
        out[sig] = v
    return out


DBC_FIELDS = {  # document field -> DBC signal
    "VELOCITY": {"velocity": "TargetVelocity", "seq": "Seq"},
    "STATE": {"position": "Position", "velocity": "Velocity", "state": "DriveState",
              "counter": "Counter"},
    "CONTROL": {"command": "Command", "node": "TargetNode", "seq": "Seq"},
    "HEARTBEAT": {"nmt": "NmtState"},
}


def dbc_agrees(dbc, can_id, kind, fields, data):
    """None when the DBC decodes the frame to the same fields; else a reason."""
    if can_id not in dbc:
        return "identifier 0x%03X not in the DBC" % can_id
    msg = dbc[can_id]
    if msg[1] != len(data):
        return "DBC length %d != %d" % (msg[1], len(data))
    vals = dbc_decode(msg, data)
    for field, sig in DBC_FIELDS[kind].items():
        if vals.get(sig) != fields[field]:
            return "DBC %s=%s, document %s=%s" % (sig, vals.get(sig), field, fields[field])
    return None


# ---- captures --------------------------------------------------------------------------------

def read_log(path):
    import can  # python3-can
    for msg in can.CanutilsLogReader(path):  # candump -L format, whatever the file is called
        yield msg


def describe(msg, dbc):
    t = "(%.6f)" % msg.timestamp
    if msg.is_error_frame:
        classes = [n for bit, n in ERR_CLASSES.items() if msg.arbitration_id & bit]
        return "%s ERROR %s data=%s" % (t, "|".join(classes) or "?", bytes(msg.data).hex())
    if msg.is_extended_id or msg.is_remote_frame:
        return "%s %08X %s (not protocol)" % (t, msg.arbitration_id, bytes(msg.data).hex())
    kind, fields, reason = decode(msg.arbitration_id, msg.data)
    head = "%s %03X#%s" % (t, msg.arbitration_id, bytes(msg.data).hex().upper())
    if fields is None:
        return "%-40s REJECTED %s: %s" % (head, kind or "-", reason)
    if kind == "VELOCITY":
        body = "VELOCITY node 0x%02X seq %5d  %+.6f rad/s" % (fields["node"], fields["seq"],
                                                                fields["velocity"] * 1e-6)
    elif kind == "STATE":
        body = "STATE    node 0x%02X ctr %2d  q %+.6f rad  v %+.3f rad/s  %s" % (
            fields["node"], fields["counter"], fields["position"] * 1e-6,
            fields["velocity"] * 1e-3, STATE_NAMES[fields["state"]])
    elif kind == "CONTROL":
        body = "CONTROL  %s node %s seq %d" % (CMD_NAMES[fields["command"]],
                                               "ALL" if fields["node"] == 0 else "0x%02X" % fields["node"],
                                               fields["seq"])
    else:
        body = "HEARTBEAT node 0x%02X %s" % (fields["node"], NMT_NAMES.get(fields["nmt"], hex(fields["nmt"])))
    if dbc is not None:
        why = dbc_agrees(dbc, msg.arbitration_id, kind, fields, msg.data)
        if why:
            body += "   [DBC MISMATCH: %s]" % why
    return "%-40s %s" % (head, body)


def check(args):
    dbc = parse_dbc(args.dbc)
    nodes = [int(x, 0) for x in args.nodes.split(",")]
    problems = []
    stats = {"frames": 0, "velocity": 0, "state": 0, "control": 0, "heartbeat": 0,
             "error_frames": 0, "invalid": 0, "foreign": 0, "other_nodes": 0, "dbc_checked": 0}
    invalid_reasons = {}
    seqs = {n: {} for n in nodes}     # node -> {seq: count}
    counters = {}                     # node -> last counter
    state_gaps = 0
    controls = []
    for msg in read_log(args.log):
        stats["frames"] += 1
        if msg.is_error_frame:
            stats["error_frames"] += 1
            continue
        if msg.is_extended_id or msg.is_remote_frame:
            stats["foreign"] += 1
            continue
        kind, fields, reason = decode(msg.arbitration_id, msg.data)
        if kind is None:
            stats["foreign"] += 1
            invalid_reasons["unknown identifier"] = invalid_reasons.get("unknown identifier", 0) + 1
            continue
        if fields is None:
            stats["invalid"] += 1
            invalid_reasons[reason] = invalid_reasons.get(reason, 0) + 1
            continue
        if kind != "CONTROL" and fields["node"] not in nodes and fields["node"] != args.controller:
            stats["other_nodes"] += 1  # a valid frame of a node this installation does not have
            continue
        why = dbc_agrees(dbc, msg.arbitration_id, kind, fields, msg.data)
        stats["dbc_checked"] += 1
        if why:
            problems.append("frame %03X#%s: %s" % (msg.arbitration_id, bytes(msg.data).hex(), why))
        stats[kind.lower()] += 1
        if kind == "VELOCITY" and fields["node"] in seqs:
            s = seqs[fields["node"]]
            s[fields["seq"]] = s.get(fields["seq"], 0) + 1
        elif kind == "STATE":
            n = fields["node"]
            if n in counters and (fields["counter"] - counters[n]) % 16 != 1:
                state_gaps += 1
            counters[n] = fields["counter"]
        elif kind == "CONTROL":
            controls.append(CMD_NAMES[fields["command"]])
    stats["state_counter_gaps"] = state_gaps
    stats["controls"] = controls
    stats["invalid_reasons"] = invalid_reasons
    if args.cycles is not None:
        # Cycle seq values S, S+1, ... S+N-1 (mod 2^16): each exactly once per drive, except the
        # frames the loop itself reported as not sent (transmit queue full).
        want = [(args.first_seq + i) & 0xFFFF for i in range(args.cycles)]
        missing = 0
        extra = 0
        for n in nodes:
            got = seqs[n]
            for s in want:
                c = got.get(s, 0)
                if c == 0:
                    missing += 1
                elif c > 1:
                    extra += c - 1
            outside = sum(c for s, c in got.items() if s not in set(want))
            extra += outside
        stats["velocity_missing"] = missing
        stats["velocity_extra"] = extra
        if missing > args.tx_full:
            problems.append("%d VELOCITY frames missing from the capture (loop reported %d not "
                            "sent)" % (missing, args.tx_full))
        if extra > args.replayed:
            problems.append("%d VELOCITY frames repeated or outside the loop's cycles" % extra)
    if args.invalid is not None and stats["invalid"] != args.invalid:
        problems.append("%d frames failed their checks, expected %d (%s)" % (
            stats["invalid"], args.invalid, invalid_reasons))
    if args.error_frames is not None and stats["error_frames"] != args.error_frames:
        problems.append("%d error frames, expected %d" % (stats["error_frames"], args.error_frames))
    if state_gaps > args.state_gaps:
        problems.append("%d STATE counter gaps" % state_gaps)
    for n in nodes:
        if n not in counters:
            problems.append("no STATE from node 0x%02X" % n)
    stats["problems"] = problems
    if args.json:
        with open(args.json, "w") as f:
            json.dump(stats, f, indent=1)
    print("pks_can_decode: %d frames: %d VELOCITY, %d STATE, %d CONTROL, %d HEARTBEAT, "
          "%d error frames, %d failed checks, %d foreign, %d of other nodes; %d checked against "
          "the DBC" % (stats["frames"], stats["velocity"], stats["state"], stats["control"],
                       stats["heartbeat"], stats["error_frames"], stats["invalid"], stats["foreign"],
                       stats["other_nodes"], stats["dbc_checked"]))
    if args.cycles is not None:
        print("pks_can_decode: %d cycles x %d drives from seq %d: %d missing, %d extra" % (
            args.cycles, len(nodes), args.first_seq, stats["velocity_missing"],
            stats["velocity_extra"]))
    for p in problems:
        print("pks_can_decode: FAIL " + p)
    return 1 if problems else 0


def selftest(dbc_path, nodes):
    import random
    rng = random.Random(20261213)
    print("pks_can_decode selftest: seed 20261213")
    dbc = parse_dbc(dbc_path)
    want = {ID_CONTROL, BASE_HEARTBEAT + 0x01}
    for n in nodes:
        want |= {BASE_VELOCITY + n, BASE_STATE + n, BASE_HEARTBEAT + n}
    problems = []
    if set(dbc) != want:
        problems.append("DBC messages %s, document %s" % (sorted(map(hex, set(dbc) - want)),
                                                          sorted(map(hex, want - set(dbc)))))
    checked = 0
    for _ in range(2000):
        frames = [encode_control(rng.randrange(4), rng.randrange(128), rng.randrange(65536))]
        for n in nodes:
            frames.append(encode_velocity(n, rng.randrange(-2**31, 2**31), rng.randrange(65536)))
            frames.append(encode_state(n, rng.randrange(-2**31, 2**31), rng.randrange(-2**15, 2**15),
                                       rng.randrange(6), rng.randrange(16)))
            frames.append((BASE_HEARTBEAT + n, bytes([rng.randrange(256)])))
        for can_id, data in frames:
            kind, fields, reason = decode(can_id, data)
            if fields is None:
                problems.append("own frame %03X#%s: %s" % (can_id, data.hex(), reason))
                continue
            why = dbc_agrees(dbc, can_id, kind, fields, data)
            if why:
                problems.append(why)
            checked += 1
    # A corrupted frame fails the document's check.
    can_id, data = encode_velocity(nodes[0], 5, 5)
    bad = bytearray(data)
    bad[0] ^= 1
    if decode(can_id, bad)[1] is not None:
        problems.append("a corrupted VELOCITY frame passed")
    for p in problems[:20]:
        print("pks_can_decode selftest: FAIL " + p)
    print("pks_can_decode selftest: %d frames decoded alike by the document and the DBC, %d problems"
          % (checked, len(problems)))
    return 1 if problems else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("golden")
    st = sub.add_parser("selftest")
    st.add_argument("--dbc", required=True)
    st.add_argument("--nodes", default="0x11,0x12,0x13,0x14,0x15,0x16,0x17")
    sh = sub.add_parser("show")
    sh.add_argument("log")
    sh.add_argument("--dbc")
    sh.add_argument("--limit", type=int, default=0)
    sh.add_argument("--start", type=float,
                    help="begin this many seconds after the first VELOCITY frame")
    ck = sub.add_parser("check")
    ck.add_argument("log")
    ck.add_argument("--dbc", required=True)
    ck.add_argument("--nodes", default="0x11,0x12,0x13,0x14,0x15,0x16,0x17")
    ck.add_argument("--controller", type=lambda x: int(x, 0), default=0x01)
    ck.add_argument("--cycles", type=int)
    ck.add_argument("--first-seq", type=int, default=0)
    ck.add_argument("--tx-full", type=int, default=0)
    ck.add_argument("--replayed", type=int, default=0,
                    help="VELOCITY frames injected as replays (repeat a seq)")
    ck.add_argument("--invalid", type=int)
    ck.add_argument("--state-gaps", type=int, default=0)
    ck.add_argument("--error-frames", type=int)
    ck.add_argument("--json")
    a = ap.parse_args()
    if a.cmd == "golden":
        golden()
        return 0
    if a.cmd == "selftest":
        return selftest(a.dbc, [int(x, 0) for x in a.nodes.split(",")])
    if a.cmd == "show":
        dbc = parse_dbc(a.dbc) if a.dbc else None
        t0 = None
        shown = 0
        for msg in read_log(a.log):
            if t0 is None and a.start is not None:
                kind = None if msg.is_error_frame else kind_of(msg.arbitration_id)[0]
                if kind != "VELOCITY":
                    continue
                t0 = msg.timestamp
            if a.start is not None and msg.timestamp < t0 + a.start:
                continue
            if a.limit and shown >= a.limit:
                break
            print(describe(msg, dbc))
            shown += 1
        return 0
    return check(a)


if __name__ == "__main__":
    sys.exit(main())
