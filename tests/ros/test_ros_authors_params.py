#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The authors' launch-file parameters start predikcs_node and produce a run; bad parameters
stop it at start with a message naming the parameter (docs/ros.md).

  test_ros_authors_params.py BINDIR ROS_PACKAGE_DIR

roslaunch (ROS_PACKAGE_PATH=build/ros) starts tools/ros/launch/fetch.launch with sim:=true: the
node as KCS_Controller with fetch_predikcs.yaml (the authors' names, values from the facts in
../shared/notes), the arm simulator; `rostopic pub` drives it, `rostopic echo` reads it."""
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "ros"))
from pks_ros_graph import Graph, check  # noqa: E402

BINDIR, PKGDIR = sys.argv[1], sys.argv[2]


def main():
    with Graph(BINDIR, "authors") as g:
        g.env["ROS_PACKAGE_PATH"] = PKGDIR
        launch = g.start(["roslaunch", "--wait", "predikcs_ros", "fetch.launch", "sim:=true"], "roslaunch")
        g.wait_topic("/joint_commands", 30)
        r = g.run(["rosparam", "get", "/KCS_Controller/voo_spec/tau"])
        check(r.stdout.strip() == "30", "roslaunch loaded the authors' YAML (voo_spec/tau = %s)" % r.stdout.strip())
        pub = g.start(["rostopic", "pub", "-r", "50", "/teleop_commands", "geometry_msgs/Twist",
                       "{linear: {x: 0.0, y: 0.0, z: 0.03}}"], "rostopic-pub")
        time.sleep(1.5)
        import rospy
        from std_msgs.msg import Float64MultiArray, Int8, String
        from diagnostic_msgs.msg import DiagnosticArray
        rospy.init_node("pks_test_client", anonymous=True, disable_signals=True)
        got = {}
        rospy.Subscriber("/predikct", String, lambda m: got.setdefault("predikct", m.data))
        rospy.Subscriber("/KCS_Controller/status", Int8, lambda m: got.setdefault("status", m.data))
        rospy.Subscriber("/diagnostics", DiagnosticArray,
                         lambda m: got.__setitem__("diag", dict((x.key, x.value) for x in m.status[0].values)))
        rospy.Subscriber("/joint_group_velocity_controller/command", Float64MultiArray,
                         lambda m: got.__setitem__("array", list(m.data)))

        def wait_for(key, timeout=10.0):
            t = time.time()
            while key not in got and time.time() - t < timeout:
                time.sleep(0.05)
            return got.get(key)
        r = g.run(["rostopic", "echo", "-n", "1", "/joint_commands/velocity"], timeout=20)
        v = [float(x) for x in r.stdout.split("---")[0].strip().strip("[]").split(",")]
        check(len(v) == 7 and any(abs(x) > 1e-4 for x in v), "rostopic: the arm moves (%s)" % v)
        lim = [0.7, 0.7, 0.8, 0.8, 0.8, 1.3, 1.3]
        check(all(abs(x) <= l + 1e-12 for x, l in zip(v, lim)), "within the authors' velocity limits")
        check(wait_for("predikct") is not None and "null_vector" in got["predikct"],
              "the authors' recording topic predikct is published")
        check(wait_for("status") is not None, "~status is published (%s)" % got.get("status"))
        vals = (wait_for("diag") or {}).get("goal_belief", "").split(",")
        check(len(vals) == 2 and abs(sum(float(x) for x in vals) - 1.0) < 1e-9,
              "/diagnostics: two goals from the authors' joint vectors, belief %s" % vals)
        g.stop(pub)
        g.stop(launch)
        log = g.log("roslaunch")
        check("2 goals" in log and "gripper_link" in log and "preset predikcs_on_robot" in log,
              "the node started with the authors' goals, tip and preset")

        # The algorithm switch at start, and the ros_control output (Float64MultiArray).
        import rosgraph
        master = rosgraph.Master("/pks_test")
        master.deleteParam("/KCS_Controller")
        sim = g.start([g.bin("pks_ros_arm_sim"), "__name:=arm_sim"], "arm_sim2")
        node = g.start([g.bin("predikcs_node"), "__name:=KCS_Controller", "_preset:=predikcs_long",
                        "_algorithm:=gradient_projection", "_publish_float64_multi_array:=true"], "node2")
        g.wait_topic("/joint_group_velocity_controller/command")
        pub = g.start(["rostopic", "pub", "-r", "50", "/teleop_commands", "geometry_msgs/Twist",
                       "{linear: {x: 0.0, y: 0.03, z: 0.0}}"], "rostopic-pub2")
        time.sleep(1.0)
        got.pop("diag", None)
        t = time.time()
        while not any(abs(x) > 1e-4 for x in got.get("array", [])) and time.time() - t < 10:
            time.sleep(0.05)
        v = got.get("array")
        check(v is not None and len(v) == 7 and any(abs(x) > 1e-4 for x in v),
              "std_msgs/Float64MultiArray for ros_control carries the command (%s)" % v)
        t = time.time()
        while (got.get("diag") or {}).get("algorithm") is None and time.time() - t < 5:
            time.sleep(0.05)
        check(got["diag"]["algorithm"] == "2", "_algorithm:=gradient_projection switches the predikcs_long preset's algorithm")
        g.stop(pub)
        g.stop(node)
        g.stop(sim)

        # Bad parameters: the node stops at start, naming the parameter.
        base = [g.bin("predikcs_node"), "__name:=KCS_Controller"]
        cases = [
            (["_algorithm:=predikcx"], "/KCS_Controller/algorithm"),
            (["_joint3_name:=elbow_joint"], "/KCS_Controller/joint3_name"),
            (["_voo_spec/uniform_sample_prob:=1.5"], "/KCS_Controller/voo_spec/uniform_sample_prob"),
            (["_joint5_pos_up_limit:=2.18166"], "/KCS_Controller/joint5_pos_up_limit"),
            (["_number_of_joints:=8"], "/KCS_Controller/number_of_joints"),
            (["_num_goals:=2"], "/KCS_Controller/goal_2"),
            (["_planning_tip_link:=tool0"], "/KCS_Controller/planning_tip_link"),
            (["_user_model:=oracle"], "/KCS_Controller/user_model"),
        ]
        for args, name in cases:
            if master.hasParam("/KCS_Controller"):
                master.deleteParam("/KCS_Controller")  # _name:= values stay on the server
            if "_num_goals:=2" in args:  # roscpp's _name:= takes scalars only: the list here
                master.setParam("/KCS_Controller/goal_1", [0.3, -0.6, 0.0, 1.4, 0.0, 0.8, 0.0])
            r = g.run(base + args, timeout=30)
            check(r.returncode == 2 and ("parameter " + name) in r.stdout,
                  "%s stops the node: %s" % (" ".join(args), r.stdout.strip().split("\n")[-1]))
    print("test_ros_authors_params: passed")


if __name__ == "__main__":
    main()
