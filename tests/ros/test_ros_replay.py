#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""A real recording's twists through predikcs_node on simulated time (docs/ros.md).

  test_ros_replay.py BINDIR RECORDING.bag

pks-ros-twist-bag converts the recording into a geometry_msgs/Twist bag; `rosbag play --clock`
plays it at its recorded timing into the node (/use_sim_time, /clock), with the arm simulator
starting at the recording's first joint state; `rosbag record` records the node's commands, its
cycle log and its `predikct` recording topic. Then:
  - pks-ros-check --replay: the same inputs through pks-replay's controller (its adapter, the
    same kind, seed and unit budgets) give the node's commands to 1e-12, and every twist the node
    used is the recording's, in order;
  - python3-rosbag as the second reader: every /joint_commands message equals its cycle's output
    bit for bit, and the `predikct` messages are the authors' JSON format (7/6/7/7 numbers)."""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "ros"))
from pks_ros_graph import Graph, check  # noqa: E402

BINDIR, RECORDING = sys.argv[1], sys.argv[2]
KIND = "predikcs-long"  # pks-replay's name; the node's preset predikcs_long
SEED = 7
UNITS = 1300  # pks-replay's 130,000 units/s at 100 Hz


def main():
    name = os.path.basename(RECORDING).replace(".bag", "")
    with Graph(BINDIR, "replay-" + name) as g:
        twists = os.path.join(g.dir, "twists.bag")
        q0 = os.path.join(g.dir, "q0.txt")
        r = g.run([g.bin("pks-ros-twist-bag"), RECORDING, twists, "--initial", q0])
        print(r.stdout.strip())
        check(r.returncode == 0, "pks-ros-twist-bag converts the recording")
        r = g.run(["rosbag", "info", "--yaml", "--key", "messages", twists])
        n_twists = int(r.stdout.strip())
        check(n_twists > 10, "rosbag info reads the twist bag (%d messages)" % n_twists)
        with open(q0) as f:
            q = [float(x) for x in f.read().split()]
        r = g.run(["rosparam", "set", "/use_sim_time", "true"])
        check(r.returncode == 0, "rosparam set /use_sim_time true")
        sim = g.start([g.bin("pks_ros_arm_sim"), "__name:=arm_sim",
                       "_initial_positions:=[%s]" % ",".join(repr(x) for x in q)], "arm_sim")
        node = g.start([g.bin("predikcs_node"), "__name:=KCS_Controller", "_preset:=predikcs_long",
                        "_op_model:=line", "_seed:=%d" % SEED, "_search_budget_ns:=0",
                        "_search_budget_units:=%d" % UNITS, "_idle_search:=false",
                        "_publish_cycle_log:=true", "_publish_recording:=true",
                        # pks-replay's adapter always passes measured velocities: keep has_qdot
                        # even when a loaded machine delays the simulator's joint states
                        "_joint_state_timeout:=10.0"], "node")
        out = os.path.join(g.dir, "node.bag")
        rec = g.start(["rosbag", "record", "-O", out, "/KCS_Controller/cycle", "/joint_commands", "/predikct"],
                      "record")
        g.wait_topic("/joint_commands")
        import time
        time.sleep(1.0)  # rosbag record subscribes
        play = g.run(["rosbag", "play", "--clock", "-q", "-d", "0.5", twists], timeout=120)
        check(play.returncode == 0, "rosbag play --clock of the twist bag")
        time.sleep(0.5)
        g.stop_recorder(rec, out)
        g.stop(node)
        g.stop(sim)
        r = g.run([g.bin("pks-ros-check"), out, "--replay", KIND, "--seed", str(SEED), "--period", "0.01",
                   "--recording", RECORDING], timeout=120)
        print(r.stdout.strip())
        check(r.returncode == 0, "the node's commands are pks-replay's controller's for the same inputs (1e-12)")

        import rosbag
        cycles, cmds, recs = [], [], []
        with rosbag.Bag(out) as b:
            for topic, m, t in b.read_messages():
                if topic == "/KCS_Controller/cycle":
                    cycles.append(json.loads(m.data))
                elif topic == "/joint_commands":
                    cmds.append(m)
                elif topic == "/predikct":
                    recs.append(json.loads(m.data))
        by_stamp = {}
        for m in cmds:
            by_stamp.setdefault(m.header.stamp.to_nsec(), []).append(list(m.velocity))
        matched = 0
        for c in cycles:
            ns = int(round(c["ros_time"][0] * 1e9))
            cand = [v for k in (ns - 1000, ns, ns + 1000) for key in [k] for v in by_stamp.get(key, [])]
            cand += [v for k, vs in by_stamp.items() if abs(k - ns) <= 1000 for v in vs]
            if any(v == c["out"] for v in cand):
                matched += 1
        check(len(cycles) > 100 and matched == len(cycles),
              "python3-rosbag: each of the %d cycles has its /joint_commands message, bit for bit" % len(cycles))
        check(len(recs) == len(cycles) and all(
            sorted(r) == ["joint_state", "joint_velocity_command", "null_vector", "teleop_command"] and
            len(r["joint_state"]) == 7 and len(r["teleop_command"]) == 6 and len(r["null_vector"]) == 7 and
            r["joint_velocity_command"] == c["out"] for r, c in zip(recs, cycles)),
            "the predikct topic is the authors' format, one message per cycle (%d)" % len(recs))
        moving = sum(1 for c in cycles if any(x != 0.0 for x in c["out"]))
        check(moving > 50, "the arm moved in %d cycles" % moving)
    print("test_ros_replay %s: passed" % name)


if __name__ == "__main__":
    main()
