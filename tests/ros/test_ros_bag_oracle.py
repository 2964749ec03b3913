#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""python3-rosbag (ROS's own reader) as the oracle of tools/bag's hand-written reader
(docs/ros.md, docs/recordings.md).

  test_ros_bag_oracle.py BINDIR RECORDINGS_DIR

For each real recording, and for a bz2 copy that python3-rosbag writes itself (the recordings
store no compressed chunk): pks-bag-dump --json gives the same messages as rosbag.Bag, in the
same order, with the same receipt times to the nanosecond, topics and payload numbers; the
summary's connection type, md5sum and message count are rosbag's."""
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "ros"))
from pks_ros_graph import check  # noqa: E402

import rosbag  # noqa: E402

BINDIR, RECDIR = sys.argv[1], sys.argv[2]
DUMP = os.path.join(BINDIR, "pks-bag-dump")


def ours(path):
    out = subprocess.run([DUMP, path, "--json"], stdout=subprocess.PIPE, check=True,
                         universal_newlines=True).stdout.splitlines()
    msgs = []
    for line in out:
        t = re.match(r'\{"t":(\d+)\.(\d{9}),', line)
        d = json.loads(line)
        d.pop("t")  # compared exactly from the text above
        msgs.append((int(t.group(1)), int(t.group(2)), d.pop("topic"), d))
    summary = subprocess.run([DUMP, path], stdout=subprocess.PIPE, check=True, universal_newlines=True).stdout
    return msgs, summary


def theirs(path):
    msgs = []
    with rosbag.Bag(path) as b:
        info = b.get_type_and_topic_info()
        for topic, m, t in b.read_messages():
            d = json.loads(m.data)
            msgs.append((t.secs, t.nsecs, topic, d))
        conns = [(c.topic, c.datatype, c.md5sum) for c in b._connections.values()]
    return msgs, info, conns


def compare(path, label):
    a, summary = ours(path)
    b, info, conns = theirs(path)
    check(len(a) == len(b) and len(a) > 0, "%s: %d messages, both readers" % (label, len(a)))
    same = all(x[0] == y[0] and x[1] == y[1] and x[2] == y[2] and
               all(x[3][k] == y[3][k] for k in y[3]) and sorted(x[3]) == sorted(y[3]) for x, y in zip(a, b))
    check(same, "%s: every message's time (ns), topic and payload numbers equal rosbag's" % label)
    for topic, datatype, md5 in conns:
        n = info.topics[topic].message_count
        check(re.search(r"topic %s\s+type %s\s+md5 %s\s+messages %d\b" % (topic, re.escape(datatype), md5, n), summary)
              is not None, "%s: connection %s %s %s, %d messages" % (label, topic, datatype, md5, n))


def main():
    recs = sorted(glob.glob(os.path.join(RECDIR, "*.bag")))
    check(len(recs) == 4, "four recordings in %s" % RECDIR)
    tmpdir = tempfile.TemporaryDirectory(prefix="pks-ros-oracle-")
    tmp = tmpdir.name
    for r in recs:
        compare(r, os.path.basename(r))
    # A bz2 bag written by rosbag itself (small chunks: several compressed chunks).
    src = [r for r in recs if "connor_predikct" in r][0]
    bz = os.path.join(tmp, "bz2.bag")
    with rosbag.Bag(src) as i, rosbag.Bag(bz, "w", compression="bz2", chunk_threshold=16 * 1024) as o:
        for topic, m, t in i.read_messages(raw=True):
            o.write(topic, m, t, raw=True)
    summary = subprocess.run([DUMP, bz], stdout=subprocess.PIPE, check=True, universal_newlines=True).stdout
    n = int(re.search(r"chunks: (\d+) \(none: 0, bz2: (\d+)\)", summary).group(2))
    check(n >= 3, "rosbag wrote %d bz2 chunks" % n)
    compare(bz, "bz2 copy by rosbag")
    print("test_ros_bag_oracle: passed")


if __name__ == "__main__":
    main()
