# SPDX-License-Identifier: MIT
"""A real ROS 1 graph for the tests, the demo and the jitter measurement (docs/ros.md): roscore on a free port of 127.0.0.1, nodes
as child processes in their own process groups, everything killed at the end, also on failure.

Debian's rospy imports only under /usr/bin/python3; the tests run there."""
import atexit
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

_procs = []


def _child_setup():
    """In the child: its own process group, and SIGTERM when this test dies, even by SIGKILL
    (a CTest timeout), so that no roscore outlives its test."""
    os.setsid()
    try:
        import ctypes
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except Exception:
        pass


def free_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def _kill(p, sig=signal.SIGINT, wait=5.0):
    if p.poll() is not None:
        return p.returncode
    try:
        os.killpg(p.pid, sig)
    except ProcessLookupError:
        return p.returncode
    try:
        return p.wait(wait)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        return p.wait()


def _cleanup():
    for p in reversed(_procs):
        _kill(p, signal.SIGINT, 3.0)
    del _procs[:]


atexit.register(_cleanup)
signal.signal(signal.SIGTERM, lambda *a: sys.exit(3))


class Graph:
    """roscore and the nodes of one test. Use as a context manager."""

    def __init__(self, bindir, name):
        self.bindir = os.path.abspath(bindir)
        self.dir = tempfile.mkdtemp(prefix="pks-ros-%s-" % name)
        self.port = free_port()
        self.env = dict(os.environ)
        self.env.update({
            "ROS_MASTER_URI": "http://127.0.0.1:%d" % self.port,
            "ROS_IP": "127.0.0.1",
            "ROS_HOSTNAME": "127.0.0.1",
            "ROS_HOME": self.dir,
            "ROS_LOG_DIR": self.dir,
        })
        self.env.pop("ROS_NAMESPACE", None)
        os.environ.update({k: self.env[k] for k in
                           ("ROS_MASTER_URI", "ROS_IP", "ROS_HOSTNAME", "ROS_HOME", "ROS_LOG_DIR")})

    def __enter__(self):
        self.core = self.start(["roscore", "-p", str(self.port)], "roscore")
        import rosgraph
        t0 = time.time()
        while True:
            try:
                rosgraph.Master("/pks_test").getPid()
                break
            except Exception:
                if time.time() - t0 > 20 or self.core.poll() is not None:
                    raise RuntimeError("roscore did not start (log: %s/roscore.log)" % self.dir)
                time.sleep(0.1)
        return self

    def __exit__(self, exc_type, exc, tb):
        _cleanup()
        if exc_type is None:
            shutil.rmtree(self.dir, ignore_errors=True)  # kept on failure, for its logs
        else:
            print("logs of the ROS graph: %s" % self.dir)
        return False

    def start(self, argv, logname):
        log = open(os.path.join(self.dir, logname + ".log"), "w")
        p = subprocess.Popen(argv, env=self.env, stdout=log, stderr=subprocess.STDOUT,
                             preexec_fn=_child_setup, cwd=self.dir)
        _procs.append(p)
        return p

    def bin(self, name):
        return os.path.join(self.bindir, name)

    def log(self, logname):
        with open(os.path.join(self.dir, logname + ".log")) as f:
            return f.read()

    def stop(self, p, sig=signal.SIGINT, wait=10.0):
        rc = _kill(p, sig, wait)
        if p in _procs:
            _procs.remove(p)
        return rc

    def stop_recorder(self, p, bag, timeout=30.0):
        """Stops a `rosbag record -O bag` and waits until the bag is closed. SIGINT reaches the
        whole process group, but the `rosbag` script that stop() waits for can exit before its
        `record` child has written the index and renamed bag.active to bag (seen on a loaded
        2-core CI machine). Fails, naming the file, if the bag is not closed within timeout s."""
        self.stop(p)
        t0 = time.time()
        while (not os.path.exists(bag) or os.path.exists(bag + ".active")) and \
                time.time() - t0 < timeout:
            time.sleep(0.1)
        check(os.path.exists(bag) and not os.path.exists(bag + ".active"),
              "rosbag record closed %s within %.0f s" % (bag, timeout))

    def run(self, argv, timeout=60):
        return subprocess.run(argv, env=self.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              timeout=timeout, universal_newlines=True, cwd=self.dir)

    def wait_topic(self, topic, timeout=20.0):
        """Waits until `topic` has a publisher."""
        import rosgraph
        m = rosgraph.Master("/pks_test")
        t0 = time.time()
        while time.time() - t0 < timeout:
            pubs = dict((t, n) for t, n in m.getSystemState()[0])
            if topic in pubs:
                return
            time.sleep(0.05)
        raise RuntimeError("no publisher of %s after %.0f s" % (topic, timeout))


def check(cond, what):
    if not cond:
        raise AssertionError(what)
    print("  ok: " + what)
    sys.stdout.flush()


def cycles_of(msgs):
    return [json.loads(m.data) for m in msgs]
