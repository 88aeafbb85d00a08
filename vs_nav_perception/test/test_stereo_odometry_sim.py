#!/usr/bin/python3
"""StereoOdometry in the simulator (with the laser odometry's heading, as navigate.launch runs
it): vo/odom against the ground truth, the offline tool on a bag of the same drive (with and
without the heading), a muted laser, a muted stereo pair, bad input to a second instance."""
import math
import os
import subprocess
import tempfile
import threading
import unittest

import rosbag
import rospkg
import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import CameraInfo, Image
from tf2_msgs.msg import TFMessage
from vs_nav_msgs.msg import StereoOdometryInfo
from vs_nav_msgs.srv import SetSensorEnabled


def yaw(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def planar(o):
    p = o.pose.pose
    return p.position.x, p.position.y, yaw(p.orientation)


def relative(a, b):
    """b in a's frame (x, y, theta)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return c * dx + s * dy, -s * dx + c * dy, math.atan2(math.sin(b[2] - a[2]), math.cos(b[2] - a[2]))


def read_tum(path):
    rows = []
    for line in open(path):
        f = [float(v) for v in line.split()]
        qx, qy, qz, qw = f[4:8]
        rows.append((f[0], f[1], f[2], math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))))
    return rows


class StereoOdometryInSim(unittest.TestCase):
    def setUp(self):
        rospy.init_node("test_stereo_odometry_sim", anonymous=True)
        self.tf_static = None
        self.vo, self.gt, self.info, self.bad_vo, self.logs = [], [], [], [], []
        rospy.Subscriber("/vo/odom", Odometry, self.vo.append)
        rospy.Subscriber("/ground_truth/odom", Odometry, self.gt.append)
        rospy.Subscriber("/vo/info", StereoOdometryInfo, self.info.append)
        rospy.Subscriber("/bad/vo/odom", Odometry, self.bad_vo.append)
        rospy.Subscriber("/rosout", Log, self.logs.append)  # straight from the nodes (rosout_agg lags)
        self.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        self.bag_path = os.path.join(tempfile.mkdtemp(), "stereo.bag")
        self.bag = None
        self.lock = threading.Lock()  # rospy calls back from a thread per topic; rosbag is not thread-safe
        for topic, typ in (("/stereo/left/image_raw", Image), ("/stereo/right/image_raw", Image),
                           ("/stereo/left/camera_info", CameraInfo), ("/stereo/right/camera_info", CameraInfo),
                           ("/odom", Odometry), ("/ground_truth/odom", Odometry), ("/laser_odom", Odometry),
                           ("/tf_static", TFMessage)):
            rospy.Subscriber(topic, typ, self.recorder(topic), queue_size=50)

    def recorder(self, topic):
        def write(m):
            with self.lock:
                if self.bag is not None:
                    self.bag.write(topic, m, m.header.stamp if hasattr(m, "header") else rospy.Time.now())
                elif topic == "/tf_static":
                    self.tf_static = m
        return write

    def wait(self, cond, timeout, what):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while not rospy.is_shutdown() and not cond():
            if rospy.Time.now() > end:
                self.fail("timed out waiting for " + what)
            rospy.sleep(0.05)

    def drive(self, v, w, seconds):
        end = rospy.Time.now() + rospy.Duration(seconds)
        t = Twist()
        t.linear.x, t.angular.z = v, w
        while rospy.Time.now() < end and not rospy.is_shutdown():
            self.cmd.publish(t)
            rospy.sleep(0.05)
        self.cmd.publish(Twist())

    def nearest(self, msgs, stamp):
        return min(msgs, key=lambda m: abs((m.header.stamp - stamp).to_sec()))

    def test_all(self):
        self.wait(lambda: len(self.vo) > 5 and self.gt and self.tf_static is not None, 60, "/vo/odom")
        with self.lock:
            self.bag = rosbag.Bag(self.bag_path, "w")
            self.bag.write("/tf_static", self.tf_static, rospy.Time.now())
        start = self.vo[-1]
        gt0 = self.nearest(self.gt, start.header.stamp)
        self.drive(0.25, 0.25, 8.0)
        rospy.sleep(1.0)
        with self.lock:
            bag, self.bag = self.bag, None
            bag.close()
        end = self.vo[-1]
        gt1 = self.nearest(self.gt, end.header.stamp)
        truth = relative(planar(gt0), planar(gt1))
        est = relative(planar(start), planar(end))
        dist = math.hypot(truth[0], truth[1])
        err = math.hypot(est[0] - truth[0], est[1] - truth[1])
        herr = abs(math.degrees(math.atan2(math.sin(est[2] - truth[2]), math.cos(est[2] - truth[2]))))
        rospy.loginfo("VO: %.2f m driven, error %.1f mm (%.2f %%), heading %.3f deg", dist, 1e3 * err, 100 * err / dist,
                      herr)
        self.assertGreater(dist, 1.5)
        self.assertLess(err, 0.02 * dist + 0.01)
        self.assertLess(herr, 1.0)
        trusted = [i for i in self.info if i.header.stamp > start.header.stamp]
        self.assertGreater(len(trusted), 100)  # 15 Hz for 9 s
        self.assertGreater(sum(i.trusted for i in trusted) / float(len(trusted)), 0.9)
        self.assertTrue(all(i.processing_ms > 0 for i in trusted))
        cov = end.pose.covariance
        self.assertTrue(cov[0] > 0 and cov[35] > 0, "covariance from the fits")
        self.assertGreater(sum(i.heading_aided for i in trusted) / float(len(trusted)), 0.9, "the laser odometry's heading")
        self.assertLess(abs(end.pose.pose.position.z), 1e-6, "two_d_mode: on the floor")

        # the offline tool on the same pairs: the same trajectory (the node may have dropped a pair)
        out = self.bag_path + ".tum"
        gt_out = self.bag_path + ".gt.tum"
        res = subprocess.run(["rosrun", "vs_nav_perception", "stereo_odometry_offline", "--bag", self.bag_path,
                              "--out", out, "--ground-truth", gt_out], capture_output=True, text=True, timeout=240)
        self.assertEqual(res.returncode, 0, res.stdout + res.stderr)
        traj, gt = read_tum(out), read_tum(gt_out)
        self.assertGreater(len(traj), 100)
        self.assertGreater(len(gt), 100)
        a, b = traj[0], traj[-1]
        g0 = min(gt, key=lambda r: abs(r[0] - a[0]))
        g1 = min(gt, key=lambda r: abs(r[0] - b[0]))
        t_off = relative(g0[1:], g1[1:])
        e_off = relative(a[1:], b[1:])
        d_off = math.hypot(t_off[0], t_off[1])
        self.assertGreater(d_off, 1.5)
        self.assertLess(math.hypot(e_off[0] - t_off[0], e_off[1] - t_off[1]), 0.02 * d_off + 0.01, res.stdout)
        # ... and with the laser odometry's heading from the bag and the node's own yaml, as the node had it
        config = os.path.join(rospkg.RosPack().get_path("vs_nav_perception"), "config", "stereo_odometry.yaml")
        res = subprocess.run(["rosrun", "vs_nav_perception", "stereo_odometry_offline", "--bag", self.bag_path,
                              "--out", out, "--heading-topic", "/laser_odom", "--config", config],
                             capture_output=True, text=True, timeout=240)
        self.assertEqual(res.returncode, 0, res.stdout + res.stderr)
        aided = [l for l in res.stdout.splitlines() if "pairs with the heading of /laser_odom" in l]
        self.assertEqual(len(aided), 1, res.stdout)
        n_aided, n_pairs = int(aided[0].split()[1]), int(aided[0].split()[3])
        self.assertGreater(n_aided, 0.9 * n_pairs, res.stdout)
        traj = read_tum(out)
        e_off = relative(traj[0][1:], traj[-1][1:])
        self.assertLess(math.hypot(e_off[0] - t_off[0], e_off[1] - t_off[1]), 0.02 * d_off + 0.01, res.stdout)
        self.assertLess(abs(math.degrees(math.atan2(math.sin(e_off[2] - t_off[2]), math.cos(e_off[2] - t_off[2])))), 1.0)

        # the laser falls silent while driving: /laser_odom stops, the VO's own heading carries
        # the pose without a jump; the laser back: its heading again
        rospy.wait_for_service("/simulator/set_sensor_enabled", 10)
        mute = rospy.ServiceProxy("/simulator/set_sensor_enabled", SetSensorEnabled)
        self.assertTrue(mute("laser", False).success)
        rospy.sleep(1.0)  # the laser odometry's max_scan_age
        k0, n0 = len(self.vo), len(self.info)
        self.drive(0.2, 0.3, 2.0)
        muted = self.info[n0:]
        self.assertGreater(len(muted), 15)
        self.assertFalse(any(i.heading_aided for i in muted), "the heading source while the laser is muted")
        self.assertTrue(mute("laser", True).success)
        rospy.sleep(1.0)
        n1 = len(self.info)
        self.drive(0.2, -0.3, 2.0)
        back = self.info[n1:]
        self.assertGreater(sum(i.heading_aided for i in back), 0.8 * len(back), "the heading source back")
        # every step of vo/odom against the ground truth's over the same stamps (the nearest
        # of its 50 Hz messages: up to 3 mrad apart at each end while turning): no jump
        worst_t = worst_r = 0.0
        for a, b in zip(self.vo[k0:], self.vo[k0 + 1:]):
            s = relative(planar(a), planar(b))
            g = relative(planar(self.nearest(self.gt, a.header.stamp)), planar(self.nearest(self.gt, b.header.stamp)))
            worst_t = max(worst_t, math.hypot(s[0] - g[0], s[1] - g[1]))
            worst_r = max(worst_r, abs(math.atan2(math.sin(s[2] - g[2]), math.cos(s[2] - g[2]))))
        rospy.loginfo("laser muted and back: worst step error %.1f mm, %.4f rad", 1e3 * worst_t, worst_r)
        self.assertLess(worst_t, 0.015, "a jump in vo/odom's position")
        self.assertLess(worst_r, 0.015, "a jump in vo/odom's heading")

        # the stereo pair falls silent: nothing published
        self.assertTrue(mute("stereo", False).success)
        rospy.sleep(0.5)
        n = len(self.vo)
        rospy.sleep(1.5)
        self.assertEqual(len(self.vo), n, "vo/odom without stereo pairs")
        self.assertTrue(mute("stereo", True).success)

        # bad input to the second instance: no camera_info, mismatched stamps, a zero
        # baseline, then (a valid camera) left and right of different sizes
        pubs = {k: rospy.Publisher("/bad/stereo/%s" % k, Image if k.endswith("raw") else CameraInfo, queue_size=5)
                for k in ("left/image_raw", "right/image_raw", "left/camera_info", "right/camera_info")}
        rospy.sleep(1.0)
        P = [50, 0, 32, 0, 0, 50, 24, 0, 0, 0, 1, 0]
        no_baseline = CameraInfo(width=64, height=48, P=P)
        good_right = CameraInfo(width=64, height=48, P=P[:3] + [-50 * 0.1] + P[4:])
        left_info = CameraInfo(width=64, height=48, P=P)

        def image(w, h, stamp):
            m = Image(width=w, height=h, encoding="mono8", step=w, data=bytes(w * h))
            m.header.stamp, m.header.frame_id = stamp, "stereo_left_optical"
            return m

        def send(right_info, right_w, right_lag, frames):
            for _ in range(frames):
                now = rospy.Time.now()
                if right_info is not None:
                    for m, key in ((left_info, "left/camera_info"), (right_info, "right/camera_info")):
                        m.header.stamp = now
                        pubs[key].publish(m)
                pubs["left/image_raw"].publish(image(64, 48, now))
                pubs["right/image_raw"].publish(image(right_w, right_w * 3 // 4, now - rospy.Duration(right_lag)))
                rospy.sleep(0.1)

        send(None, 64, 0.0, 5)          # no camera_info
        send(no_baseline, 64, 1.0, 10)  # the right image a second behind
        send(no_baseline, 64, 0.0, 10)  # a zero baseline
        send(good_right, 32, 0.0, 15)   # a valid camera, a smaller right image

        def said(phrase):
            return any(phrase in m.msg for m in self.logs if m.name.startswith("/bad/"))
        for phrase in ("no camera_info", "stamps differ", "baseline", "differ in size"):
            self.wait(lambda: said(phrase), 10, "the bad instance saying '%s'" % phrase)
        self.assertEqual(self.bad_vo, [], "published from bad input")


if __name__ == "__main__":
    rostest.rosrun("vs_nav_perception", "stereo_odometry_in_sim", StereoOdometryInSim)
