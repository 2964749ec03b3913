#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""predikcs_node against a real roscore, the arm simulator and a rospy client (docs/ros.md).

  test_ros_node.py BINDIR PRESET

For one algorithm preset: the arm follows the twist (J qdot = u, checked exactly by pks-ros-check
on the rosbag-recorded cycle log), the stale stop, the zero-twist stop, MoveIt Servo's interface
(stamped twists, a zero stamp is stale, a foreign frame is refused, ~status codes), every bad
joint state refused with the arm at rest and the node still running, stale joint states, a
gripper goal of any type, and a last zero command at shutdown."""
import json
import math
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "ros"))
from pks_ros_graph import Graph, check  # noqa: E402

BINDIR, PRESET = sys.argv[1], sys.argv[2]
NODE = "/KCS_Controller"
ACCEL = 4.0  # the node's accel_limit below (rad/s^2)


def main():
    with Graph(BINDIR, "node-" + PRESET) as g:
        import rospy
        from geometry_msgs.msg import Twist, TwistStamped
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Bool, Int8, String, Empty
        from diagnostic_msgs.msg import DiagnosticArray

        sim = g.start([g.bin("pks_ros_arm_sim"), "__name:=arm_sim"], "arm_sim")
        # PKS_ROS_NODE: another build of the node (e.g. build/asan/bin/predikcs_node) in the same test.
        node = g.start([os.environ.get("PKS_ROS_NODE", g.bin("predikcs_node")), "__name:=KCS_Controller", "_preset:=" + PRESET,
                        "_publish_cycle_log:=true", "_idle_search:=false", "_accel_limit:=%g" % ACCEL,
                        "_search_budget_ns:=2000000", "_search_budget_units:=2000"], "node")
        bag = os.path.join(g.dir, "cycles.bag")
        g.wait_topic(NODE + "/cycle")
        rec = g.start(["rosbag", "record", "-O", bag, NODE + "/cycle", "/joint_commands",
                       NODE + "/status"], "record")

        rospy.init_node("pks_test_client", anonymous=True, disable_signals=True)
        cmds, cycles, status, diags = [], [], [], []
        rospy.Subscriber("/joint_commands", JointState, lambda m: cmds.append((time.time(), m)), queue_size=1000)
        rospy.Subscriber(NODE + "/cycle", String, lambda m: cycles.append((time.time(), json.loads(m.data))), queue_size=1000)
        rospy.Subscriber(NODE + "/status", Int8, lambda m: status.append(m.data), queue_size=1000)
        rospy.Subscriber("/diagnostics", DiagnosticArray, lambda m: diags.append(m), queue_size=100)
        sim_js = [0.0]  # arrival of the simulator's last joint state (it lists torso_lift_joint)
        rospy.Subscriber("/joint_states", JointState,
                         lambda m: sim_js.__setitem__(0, time.time()) if "torso_lift_joint" in m.name else None,
                         queue_size=100)
        twist_pub = rospy.Publisher("/teleop_commands", Twist, queue_size=10)
        servo_pub = rospy.Publisher(NODE + "/delta_twist_cmds", TwistStamped, queue_size=10)
        js_pub = rospy.Publisher("/joint_states", JointState, queue_size=10)
        pause_pub = rospy.Publisher("/arm_sim/pause", Bool, queue_size=1, latch=True)
        grip_pub = rospy.Publisher("/gripper_controller/gripper_action/goal", Empty, queue_size=1)
        t_wait = time.time()  # rosbag record and our subscriptions connect
        while (len(cycles) < 5 or twist_pub.get_num_connections() < 1 or js_pub.get_num_connections() < 1 or
               servo_pub.get_num_connections() < 1) and time.time() - t_wait < 20:
            time.sleep(0.05)
        time.sleep(0.3)

        def twist(vx=0.0, wz=0.0):
            t = Twist()
            t.linear.x = vx
            t.angular.z = wz
            return t

        def send(make, seconds, hz=50.0):
            t_end = time.time() + seconds
            while time.time() < t_end:
                make()
                time.sleep(1.0 / hz)
            return t_end

        def between(t0, t1):
            # The cycles the node ran in [t0, t1] by its own clock (ROS time is wall time here),
            # once they have all arrived here (a loaded machine delays them, never reorders them).
            t = time.time()
            while not (cycles and cycles[-1][1]["ros_time"][0] >= t1) and time.time() - t < 5.0:
                time.sleep(0.02)
            return [c for (a, c) in cycles if t0 <= c["ros_time"][0] <= t1]

        def pause_sim():
            pause_pub.publish(Bool(True))
            t = time.time()
            while time.time() - sim_js[0] < 0.15 and time.time() - t < 10:
                time.sleep(0.02)

        def last_cmd_zero(t_end=None):
            # The newest command, once the commands up to t_end (node time) have arrived.
            t = time.time()
            while t_end is not None and cmds[-1][1].header.stamp.to_sec() < t_end and time.time() - t < 5.0:
                time.sleep(0.02)
            return all(v == 0.0 for v in cmds[-1][1].velocity)

        # 1. The arm follows the operator's twist (checked exactly later on the recorded bag).
        t0 = time.time()
        e0 = send(lambda: twist_pub.publish(twist(vx=0.03)), 1.0)
        moving = [c for c in between(t0, e0) if c["status"][0] == 0 and any(abs(x) > 1e-6 for x in c["out"])]
        check(len(moving) > 10, "a twist moves the arm (%d moving cycles)" % len(moving))
        # 2. Stale stop: the operator falls silent; after 0.25 s the arm ramps to rest.
        t1 = time.time()
        time.sleep(0.8)
        st = [c for c in between(t1, t1 + 0.8) if c["flags"][0] & 4]
        check(len(st) > 10, "silent operator: stale cycles (%d)" % len(st))
        check(last_cmd_zero(t1 + 0.8), "stale: the arm is at rest (last command zero)")
        # 3. Zero twist: zero at once, while the twist is fresh.
        send(lambda: twist_pub.publish(twist(vx=0.03)), 0.4)
        t2 = time.time()
        e2 = send(lambda: twist_pub.publish(twist()), 0.3)
        # The zero twist in effect. A cycle whose joint state is late (a loaded machine) is stale
        # instead, and ramps (pks-ros-check checks the ramp); every other one is exactly zero.
        zt = [c for c in between(t2, e2) if all(x == 0.0 for x in c["twist"]) and not c["flags"][0] & 4]
        bad_zt = [c for c in zt if not (c["flags"][0] & 8 and c["status"][0] == 0 and all(x == 0.0 for x in c["out"]))]
        check(len(zt) > 10 and not bad_zt,
              "zero twist: every cycle commands exactly zero (%d cycles)%s" % (len(zt), "; not: %s" % bad_zt[:1] if bad_zt else ""))
        # 4. MoveIt Servo's interface: stamped twists move the arm, a zero stamp is stale, a
        #    foreign frame is refused.
        def servo(frame, stamp_now=True, vx=0.03):
            m = TwistStamped()
            m.header.frame_id = frame
            if stamp_now:
                m.header.stamp = rospy.Time.now()
            m.twist.linear.x = vx
            servo_pub.publish(m)
        t3 = time.time()
        e3 = send(lambda: servo("torso_lift_link"), 0.5)
        mv = [c for c in between(t3 + 0.15, e3) if any(abs(x) > 1e-6 for x in c["out"]) and c["flags"][0] & 4 == 0]
        check(len(mv) > 10, "~delta_twist_cmds moves the arm (%d cycles)" % len(mv))
        check(0 in status[-30:] or 1 in status[-30:], "~status reports Servo's codes 0/1 while moving")
        t4 = time.time()
        e4 = send(lambda: servo("torso_lift_link", stamp_now=False), 0.6)
        # the zero-stamped twist in effect: given to the library as issued two timeouts ago
        zs = [c for c in between(t4, e4) if abs(c["now_s"][0] - c["twist_time_s"][0] - 0.5) < 1e-9]
        check(len(zs) > 10 and all(c["flags"][0] & 4 for c in zs) and last_cmd_zero(e4),
              "a zero stamp counts as stale: ramp to rest (%d cycles)" % len(zs))
        send(lambda: servo("torso_lift_link"), 0.3)
        t5 = time.time()
        e5 = send(lambda: servo("base_link"), 0.3)
        fr = [c for c in between(t5, e5) if c["nonfinite"][0] == 1]  # the foreign-frame twist (NaN) in effect
        check(len(fr) > 5 and all(c["status"][0] == -104 and all(x == 0.0 for x in c["out"]) for c in fr),
              "a twist in a foreign frame is refused, zero commanded (%d cycles)" % len(fr))
        check(-1 in status[-10:], "~status is -1 (invalid) for a refused command")
        # 5. Bad joint states, each refused with the arm at rest; the node keeps running.
        pause_sim()
        names = ["shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint", "elbow_flex_joint",
                 "forearm_roll_joint", "wrist_flex_joint", "wrist_roll_joint"]
        q0 = [0.0, -1.0, 0.0, 0.95, 0.0, 1.06, 0.0]
        bad = {
            "NaN position": (names, [q0[0], float("nan")] + q0[2:], -104),
            "missing joint": (names[:6], q0[:6], -102),
            "wrong size": (names, q0[:6], -102),
            "duplicated joint": (names + names[:1], q0 + q0[:1], -102),
            "NaN velocity": (names, q0, -104),
        }
        for what, (nm, pos, code) in bad.items():
            def pub_bad():
                m = JointState()
                m.header.stamp = rospy.Time.now()
                m.name = nm
                m.position = pos
                if what == "NaN velocity":
                    m.velocity = [0.0] * 6 + [float("nan")]
                js_pub.publish(m)
                twist_pub.publish(twist(vx=0.03))
            tb = time.time()
            eb = send(pub_bad, 0.35, hz=100.0)
            cs = between(tb + 0.12, eb)  # the arm at rest throughout, and this refusal seen
            check(len(cs) > 5 and all(c["status"][0] != 0 and all(x == 0.0 for x in c["out"]) for c in cs) and
                  sum(1 for c in cs if c["status"][0] == code) >= 5,
                  "%s: refused (%d), zero commanded (%d cycles)" % (what, code, len(cs)))
        check(node.poll() is None, "the node keeps running after bad joint states")
        pause_pub.publish(Bool(False))
        tg = time.time()
        eg = send(lambda: twist_pub.publish(twist(vx=0.03)), 0.6)
        check(any(c["status"][0] == 0 and any(abs(x) > 1e-6 for x in c["out"]) for c in between(tg + 0.2, eg)),
              "good joint states again: the arm moves again")
        # 6. Stale joint states (a dead driver): the arm ramps to rest within the accel limit.
        twist_pub.publish(twist(vx=0.03))
        pause_sim()
        ts = time.time()
        es = send(lambda: twist_pub.publish(twist(vx=0.03)), 0.8)
        sj = between(ts + 0.35, es)
        check(len(sj) > 10 and all(c["flags"][0] & 4 for c in sj) and last_cmd_zero(es),
              "stale joint states: stale ramp to rest (%d cycles)" % len(sj))
        pause_pub.publish(Bool(False))
        # 7. A gripper goal of any type resets the belief (counted by the node).
        grip_pub.publish(Empty())
        egr = send(lambda: twist_pub.publish(twist(vx=0.03)), 0.4)
        check(any(c["gripper_events"][0] >= 1 for c in between(ts, egr)), "a gripper goal (std_msgs/Empty) reaches pks_step")
        def last_diag():
            return dict((x.key, x.value) for x in diags[-1].status[0].values)
        td = time.time()  # /diagnostics comes at 1 Hz: wait for one after the gripper goal
        while int(last_diag()["gripper_events"]) < 1 and time.time() - td < 3.0:
            time.sleep(0.05)
        kv = last_diag()
        check(int(kv["joint_states_refused"]) >= 10 and int(kv["nan_inputs"]) >= 10 and
              int(kv["twists_refused_frame"]) >= 5 and int(kv["guard_faults"]) == 0 and
              int(kv["gripper_events"]) >= 1,
              "/diagnostics counts the refusals (%s joint states, %s NaN, %s frames), %s gripper events, "
              "0 guard faults" % (kv["joint_states_refused"], kv["nan_inputs"], kv["twists_refused_frame"],
                                  kv["gripper_events"]))
        # 8. Shutdown while moving: the last command is zero.
        em = send(lambda: twist_pub.publish(twist(vx=0.03)), 0.5)
        check(not last_cmd_zero(em - 0.05), "moving before shutdown")
        n_before = len(cmds)
        rc = g.stop(node)
        time.sleep(0.3)
        check(rc == 0, "the node exits 0 on SIGINT")
        check(len(cmds) > n_before and last_cmd_zero(), "shutdown: the last command is zero")
        g.stop_recorder(rec, bag)
        g.stop(sim)
        # The damped preset's law is damped least squares (lambda 0.05, docs/c-api.md).
        damping = ["--damping", "0.05"] if PRESET == "damped" else []
        r = g.run([g.bin("pks-ros-check"), bag, "--follow", "--accel", str(ACCEL), "--period", "0.01",
                   "--min-checked", "30"] + damping)
        print(r.stdout.strip())
        check(r.returncode == 0, "pks-ros-check --follow on the rosbag-recorded cycles")
    print("test_ros_node %s: passed" % PRESET)


if __name__ == "__main__":
    main()
