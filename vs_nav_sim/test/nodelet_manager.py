"""vs_nav's six nodelets loaded into a running manager through its services, and what the
manager's process is using (/proc): the robustness tests' (hostile_messages.test) shared part."""
import os
import xmlrpc.client

import rosgraph
import rospy
from nodelet.srv import NodeletList, NodeletLoad, NodeletUnload

# name, type, remappings (source -> target). The navigator's inputs are its own topics
# (/nav_in/...): the test decides every message it sees.
NODELETS = [
    ("landmark_detector", "vs_nav_perception/LandmarkDetector", {}),
    ("target_tracker", "vs_nav_perception/TargetTracker", {}),
    ("laser_obstacles", "vs_nav_obstacles/LaserObstacles", {}),
    ("laser_odometry", "vs_nav_obstacles/LaserOdometry", {}),
    ("stereo_odometry", "vs_nav_perception/StereoOdometry", {}),
    ("navigator", "vs_nav_control/Navigator",
     {"/odom": "/nav_in/odom", "/target": "/nav_in/target", "/obstacles": "/nav_in/obstacles",
      "/camera/camera_info": "/nav_in/camera_info"}),
]

CLOCK_TICKS = os.sysconf("SC_CLK_TCK")


class Manager:
    """A nodelet manager by its node name: load, unload, and its process's threads, CPU and memory."""

    def __init__(self, node="/robust_manager", timeout=30.0):
        self.node = node
        for s in ("load_nodelet", "unload_nodelet", "list"):
            rospy.wait_for_service(node + "/" + s, timeout)
        self._load = rospy.ServiceProxy(node + "/load_nodelet", NodeletLoad)
        self._unload = rospy.ServiceProxy(node + "/unload_nodelet", NodeletUnload)
        self._list = rospy.ServiceProxy(node + "/list", NodeletList)
        uri = rosgraph.Master(rospy.get_name()).lookupNode(node)
        code, msg, self.pid = xmlrpc.client.ServerProxy(uri).getPid(rospy.get_name())
        if code != 1:
            raise RuntimeError("%s: getPid failed: %s" % (node, msg))

    def load(self, name, kind, remaps=None):
        remaps = remaps or {}
        r = self._load(name=name, type=kind, remap_source_args=list(remaps.keys()),
                       remap_target_args=list(remaps.values()), my_argv=[], bond_id="")
        if not r.success:
            raise RuntimeError("%s: loading %s (%s) failed" % (self.node, name, kind))

    def unload(self, name):
        if not self._unload(name=name).success:
            raise RuntimeError("%s: unloading %s failed" % (self.node, name))

    def load_all(self):
        for name, kind, remaps in NODELETS:
            self.load(name, kind, remaps)

    def unload_all(self):
        for name, _, _ in reversed(NODELETS):
            self.unload(name)

    def loaded(self):
        return sorted(n.lstrip("/") for n in self._list().nodelets)

    def alive(self):
        return os.path.exists("/proc/%d" % self.pid)

    def threads(self):
        return len(os.listdir("/proc/%d/task" % self.pid))

    def cpu_seconds(self):
        """utime + stime of the whole process."""
        with open("/proc/%d/stat" % self.pid) as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / CLOCK_TICKS

    def rss_mb(self):
        with open("/proc/%d/status" % self.pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
        return float("nan")
