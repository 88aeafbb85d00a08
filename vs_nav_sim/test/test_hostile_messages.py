#!/usr/bin/python3
"""vs_nav's six nodelets in one manager, fed hostile messages (wall clock, no simulator).

Every float field of every input message type NaN, +inf and -inf in turn, images whose size,
step and data disagree, scans with angle_increment 0, odometry with non-unit quaternions,
camera_info of no size: the manager must survive, every nodelet must say what it refused
(a WARN or ERROR on /rosout from its source file), nothing it publishes may carry a
non-finite number, and the navigator must not move on inputs that are all bad. Then the same
nodelets, given good inputs, still work (the obstacles, the laser odometry, the VO, the
detector and the navigator's command): a test that could not fail otherwise."""
import copy
import math
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from vs_nav_msgs.msg import Detection, GoalReference, NavigatorState, ObstacleArray, Target

import hostile
from good_inputs import K, SOURCES, good_messages
from nodelet_manager import Manager

def broken_images(good):
    """Images whose fields disagree with each other or with their data."""
    g = good

    def like(**kw):
        m = Image(height=g.height, width=g.width, encoding=g.encoding, step=g.step, data=g.data)
        m.header = g.header
        for k, v in kw.items():
            setattr(m, k, v)
        return m

    return [
        ("width 0", like(width=0)),
        ("height 0", like(height=0)),
        ("no data", like(data=b"")),
        ("step shorter than a row", like(step=g.width - 1)),
        ("data shorter than step x height", like(data=g.data[: len(g.data) // 2])),
        ("step x height overflowing 32 bits", like(step=1 << 16, height=1 << 16, data=b"\0" * 64)),
        ("width 2^31", like(width=1 << 31)),
        ("encoding 16UC1", like(encoding="16UC1")),
        ("encoding empty", like(encoding="")),
        ("encoding yuv422", like(encoding="yuv422")),
    ]


def broken_scans(good):
    def like(**kw):
        m = LaserScan()
        for f in good.__slots__:
            setattr(m, f, getattr(good, f))
        for k, v in kw.items():
            setattr(m, k, v)
        return m

    return [
        ("angle_increment 0", like(angle_increment=0.0)),
        ("angle_increment negative", like(angle_increment=-good.angle_increment)),
        ("angle_max below angle_min", like(angle_min=good.angle_max, angle_max=good.angle_min)),
        ("no ranges", like(ranges=[])),
        ("ranges fewer than the angles say", like(ranges=good.ranges[:10])),
        ("intensities of another length", like(intensities=[1.0] * 7)),
        ("range_min above range_max", like(range_min=good.range_max, range_max=good.range_min)),
        ("a span of 100 turns", like(angle_increment=100 * 2 * math.pi / len(good.ranges))),
        ("every range NaN", like(ranges=[float("nan")] * len(good.ranges))),
        ("100000 beams", like(ranges=[3.0] * 100000, angle_increment=4.19 / 100000)),
    ]


def broken_odometry(good):
    out = []
    for q in [(0, 0, 0, 0), (0, 0, 0, 2.0), (0.5, 0.5, 0.5, 0.1), (0, 0, 1e-9, 1e-9)]:
        m = hostile.set_path(hostile.set_path(hostile.set_path(hostile.set_path(
            copy.deepcopy(good), ("pose", "pose", "orientation", "x"), q[0]),
            ("pose", "pose", "orientation", "y"), q[1]), ("pose", "pose", "orientation", "z"), q[2]),
            ("pose", "pose", "orientation", "w"), q[3])
        out.append(("quaternion %s" % (q,), m))
    return out


class Stream:
    """Publishes a topic's variants in turn (each followed by `good` every `interleave` ones) at
    `rate` Hz in a thread; stamps each with now."""

    def __init__(self, topic, kind, variants, good, rate, interleave=2, stamp=True):
        self.pub = rospy.Publisher(topic, kind, queue_size=50)
        self.topic, self.variants, self.good, self.rate = topic, variants, good, rate
        self.interleave, self.stamp = interleave, stamp
        self.done = threading.Event()
        self.sent = 0

    def start(self):
        threading.Thread(target=self.run, daemon=True).start()
        return self

    def publish(self, m):
        if self.stamp and hasattr(m, "header"):
            m.header.stamp = rospy.Time.now()
        self.pub.publish(m)
        self.sent += 1

    def run(self):
        r = rospy.Rate(self.rate)
        for i, (_, m) in enumerate(self.variants):
            if rospy.is_shutdown():
                break
            self.publish(m)
            if self.good is not None and self.interleave and i % self.interleave == self.interleave - 1:
                r.sleep()
                self.publish(self.good)
            r.sleep()
        self.done.set()


class HostileMessages(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_hostile_messages")
        cls.logs = []
        cls.outputs = {}  # topic -> [(stamp received, message)]
        cls.lock = threading.Lock()
        rospy.Subscriber("/rosout", Log, cls.logs.append, queue_size=1000)
        for topic, kind in [("/detection", Detection), ("/target", Target), ("/obstacles", ObstacleArray),
                            ("/laser_odom", Odometry), ("/vo/odom", Odometry), ("/cmd_vel", Twist),
                            ("/navigator/state", NavigatorState)]:
            cls.outputs[topic] = []
            rospy.Subscriber(topic, kind, lambda m, t=topic: cls.output(t, m), queue_size=1000)
        cls.manager = Manager()
        cls.manager.load_all()
        cls.goods = good_messages()

    @classmethod
    def output(cls, topic, m):
        """A message of the nodelets (the manager's), not one of this test's own hostile ones
        (it publishes on /detection and /laser_odom too, as inputs)."""
        if m._connection_header.get("callerid") != rospy.get_name():
            cls.outputs[topic].append((rospy.get_time(), m))

    @classmethod
    def tearDownClass(cls):
        if cls.manager.alive():
            cls.manager.unload_all()

    def warned(self, since):
        out = set()
        for m in self.logs:
            if m.header.stamp.to_sec() >= since and m.level >= Log.WARN:
                for n, f in SOURCES.items():
                    if m.file.endswith(f):
                        out.add(n)
        return out

    def non_finite_outputs(self, since, allowed):
        bad = []
        for topic, items in self.outputs.items():
            for t, m in items:
                if t >= since:
                    for p in hostile.non_finite(m, allowed.get(topic, ())):
                        bad.append("%s %s" % (topic, p))
        return sorted(set(bad))

    def test_1_hostile_inputs(self):
        g = self.goods
        since = rospy.get_time()
        streams = [
            Stream("/camera/image_raw", Image, broken_images(g["image"]), g["image"], 5),
            Stream("/camera/camera_info", CameraInfo, list(hostile.float_variants(g["info"])) +
                   [("size 0", CameraInfo(header=g["info"].header)),
                    ("K zero", hostile.set_path(copy.deepcopy(g["info"]), ("K", 0), 0.0)),
                    ("distortion model unknown", CameraInfo(header=g["info"].header, width=640, height=480,
                                                            distortion_model="fisheye9", D=[0.1] * 9, K=K))],
                   g["info"], 40),
            Stream("/stereo/left/image_raw", Image, broken_images(g["left"]), g["left"], 5),
            Stream("/stereo/right/image_raw", Image, broken_images(g["right"]), g["right"], 5),
            Stream("/stereo/left/camera_info", CameraInfo, list(hostile.float_variants(g["left_info"])),
                   g["left_info"], 40),
            Stream("/stereo/right/camera_info", CameraInfo, list(hostile.float_variants(g["right_info"])),
                   g["right_info"], 40),
            Stream("/scan", LaserScan, list(hostile.float_variants(g["scan"])) + broken_scans(g["scan"]),
                   g["scan"], 40),
            Stream("/odom", Odometry, list(hostile.float_variants(g["odom"])) + broken_odometry(g["odom"]),
                   g["odom"], 60),
            Stream("/laser_odom", Odometry, list(hostile.float_variants(g["odom"])) + broken_odometry(g["odom"]),
                   g["odom"], 60),
            Stream("/detection", Detection, list(hostile.float_variants(g["detection"])), g["detection"], 40),
            Stream("/landmark/goal", GoalReference, list(hostile.float_variants(g["goal"])), None, 5),
        ]
        for s in streams:
            s.start()
        for s in streams:
            s.done.wait(120)
            self.assertTrue(s.done.is_set(), s.topic)
        rospy.sleep(1.0)
        self.assertTrue(self.manager.alive(), "the manager died")
        self.assertEqual(self.manager.loaded(), sorted(n for n in SOURCES), "nodelets lost")
        bad = self.non_finite_outputs(since, ALLOWED)
        self.assertEqual(bad, [], "non-finite numbers published: " + ", ".join(bad))
        missing = set(SOURCES) - {"navigator"} - self.warned(since)
        self.assertEqual(missing, set(), "these nodelets said nothing of what they refused")

    def spoil_the_navigators_inputs(self, odometry, rate):
        """The navigator's target, obstacles and camera_info with every float spoilt in turn
        (each followed by a good one) at `rate` Hz, beside the `odometry` stream; until all end."""
        g = self.goods
        streams = [odometry] + [Stream("/nav_in/" + name, kind, list(hostile.float_variants(g[key])), g[key], rate)
                                for name, kind, key in (("target", Target, "target"),
                                                        ("obstacles", ObstacleArray, "obstacles"),
                                                        ("camera_info", CameraInfo, "info"))]
        for s in streams:
            s.start()
        for s in streams:
            s.done.wait(60)

    def test_2_navigator_never_moves_on_bad_odometry(self):
        """Only bad odometry (every float of the pose and the twist spoilt, non-unit
        quaternions), everything else as hostile as above: not one command but standstill."""
        g = self.goods
        since = rospy.get_time()
        odom_bad = [(d, m) for d, m in hostile.float_variants(g["odom"]) if "covariance" not in d]
        odom_bad += broken_odometry(g["odom"])
        self.spoil_the_navigators_inputs(Stream("/nav_in/odom", Odometry, odom_bad * 2, None, 60), 60)
        rospy.sleep(0.5)
        cmds = [m for t, m in self.outputs["/cmd_vel"] if t >= since]
        moving = [c for c in cmds if c.linear.x != 0.0 or c.angular.z != 0.0]
        self.assertEqual(moving, [], "commands other than standstill on bad odometry")
        bad = self.non_finite_outputs(since, ALLOWED)
        self.assertEqual(bad, [], "non-finite numbers published: " + ", ".join(bad))
        self.assertIn("navigator", self.warned(since), "the navigator said nothing of the odometry it refused")
        states = [m for t, m in self.outputs["/navigator/state"] if t >= since]
        self.assertTrue(states, "no navigator state")
        self.assertIn("odometry", states[-1].missing)

    def test_3_navigator_commands_stay_finite_and_limited(self):
        """Good odometry; target, obstacles and camera_info with every float spoilt in turn:
        commands may come, but finite and within the limits."""
        g = self.goods
        since = rospy.get_time()
        self.spoil_the_navigators_inputs(Stream("/nav_in/odom", Odometry, [("good", g["odom"])] * 400, None, 60), 40)
        cmds = [m for t, m in self.outputs["/cmd_vel"] if t >= since]
        self.assertTrue(cmds, "no command at all")
        v_max = rospy.get_param("/navigator/safety/v_max")
        w_max = rospy.get_param("/navigator/safety/w_max")
        for c in cmds:
            self.assertTrue(math.isfinite(c.linear.x) and math.isfinite(c.angular.z), c)
            self.assertLessEqual(abs(c.linear.x), v_max + 1e-9)
            self.assertLessEqual(abs(c.angular.z), w_max + 1e-9)

    def test_4_good_inputs_still_work(self):
        """After all that, good inputs: each nodelet's output comes, finite."""
        g = self.goods
        since = rospy.get_time()
        n = 40
        streams = [
            Stream("/camera/image_raw", Image, [("good", g["image"])] * n, None, 10),
            Stream("/camera/camera_info", CameraInfo, [("good", g["info"])] * n, None, 10),
            Stream("/stereo/left/camera_info", CameraInfo, [("good", g["left_info"])] * n, None, 10),
            Stream("/stereo/right/camera_info", CameraInfo, [("good", g["right_info"])] * n, None, 10),
            Stream("/scan", LaserScan, [("good", g["scan"])] * n, None, 10),
            Stream("/odom", Odometry, [("good", g["odom"])] * 2 * n, None, 20),
            Stream("/nav_in/odom", Odometry, [("good", g["odom"])] * 2 * n, None, 20),
            Stream("/nav_in/target", Target, [("good", g["target"])] * 2 * n, None, 20),
            Stream("/nav_in/obstacles", ObstacleArray, [("good", g["obstacles"])] * 2 * n, None, 20),
            Stream("/nav_in/camera_info", CameraInfo, [("good", g["info"])] * n, None, 10),
        ]
        pair = rospy.Publisher("/stereo/left/image_raw", Image, queue_size=5), \
            rospy.Publisher("/stereo/right/image_raw", Image, queue_size=5)
        for s in streams:
            s.start()
        r = rospy.Rate(10)
        for _ in range(n):
            now = rospy.Time.now()
            for pub, m in zip(pair, (g["left"], g["right"])):
                m.header.stamp = now
                pub.publish(m)
            r.sleep()
        for s in streams:
            s.done.wait(30)

        def fresh(topic, pred=lambda m: True):
            return [m for t, m in self.outputs[topic] if t >= since and pred(m)]

        self.assertTrue(fresh("/obstacles", lambda m: m.status == "ok"), "no obstacles from good scans")
        self.assertTrue(fresh("/laser_odom"), "no laser odometry from good scans and odometry")
        self.assertTrue(fresh("/vo/odom"), "no visual odometry from good stereo pairs")
        self.assertTrue(fresh("/detection", lambda m: m.found), "the reference not found in itself")
        self.assertTrue(fresh("/cmd_vel", lambda m: m.linear.x > 0.0), "the navigator does not drive")
        bad = self.non_finite_outputs(since, ALLOWED)
        self.assertEqual(bad, [], "non-finite numbers published: " + ", ".join(bad))


# outputs that may carry a non-finite value by their message's definition
ALLOWED = {}

if __name__ == "__main__":
    rostest.rosrun("vs_nav_sim", "hostile_messages", HostileMessages)
