#!/usr/bin/python3
"""capture_reference with a user: the four corners clicked in its window (one wrong click
undone with Backspace), Enter accepts; the reference written has the clicked region, and
Esc aborts writing nothing. Headless: Xvfb + xdotool. Then a route taught with --route
(--region, no clicks): the start recorded, waypoints appended with from_previous from the
odometry the test publishes, a bad --switch-distance refused before the capture, a waypoint
without odometry written without from_previous."""
import os
import shutil
import subprocess
import tempfile
import threading
import time
import unittest

import cv2
import numpy as np
import rospy
import rostest
import yaml
from cv_bridge import CvBridge
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image
from vs_nav_common import route

GRAF = "/usr/share/doc/opencv-doc/examples/data/graf1.png"  # a textured poster (opencv-doc)
CORNERS = [(160, 112), (479, 112), (479, 367), (160, 367)]  # where it is in the frame (TL TR BR BL)
WINDOW = "capture_reference: click"


class CaptureClicks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_capture_clicks")
        poster = cv2.resize(cv2.imread(GRAF), (320, 256))
        cls.frame = np.full((480, 640, 3), 90, np.uint8)
        cls.frame[112:368, 160:480] = poster
        cls.image_pub = rospy.Publisher("/camera/image_raw", Image, queue_size=2)
        cls.info_pub = rospy.Publisher("/camera/camera_info", CameraInfo, queue_size=2)
        cls.odom_pub = rospy.Publisher("/odom", Odometry, queue_size=2)
        cls.odom = (0.0, 0.0, 0.0)  # x m, y m, yaw rad: where the robot's odometry says it is
        cls.stop = False
        threading.Thread(target=cls.feed, daemon=True).start()
        cls.display = ":%d" % (90 + os.getpid() % 9)
        cls.xvfb = subprocess.Popen(["Xvfb", cls.display, "-screen", "0", "800x600x24", "-nolisten", "tcp"],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(1.0)
        cls.env = dict(os.environ, DISPLAY=cls.display)

    @classmethod
    def tearDownClass(cls):
        cls.stop = True
        cls.xvfb.terminate()

    @classmethod
    def feed(cls):
        bridge = CvBridge()
        ci = CameraInfo()
        ci.header.frame_id = "camera_optical"
        ci.width, ci.height = 640, 480
        ci.distortion_model = "plumb_bob"
        ci.D = [0.0] * 5
        ci.K = [554, 0, 319.5, 0, 554, 239.5, 0, 0, 1]
        ci.R = [1, 0, 0, 0, 1, 0, 0, 0, 1]
        ci.P = [554, 0, 319.5, 0, 0, 554, 239.5, 0, 0, 0, 1, 0]
        while not cls.stop and not rospy.is_shutdown():
            m = bridge.cv2_to_imgmsg(cls.frame, "bgr8")
            m.header.stamp = ci.header.stamp = rospy.Time.now()
            m.header.frame_id = "camera_optical"
            cls.info_pub.publish(ci)
            cls.image_pub.publish(m)
            o = Odometry()
            o.header.stamp = m.header.stamp
            o.header.frame_id, o.child_frame_id = "odom", "base_link"
            x, y, th = cls.odom
            o.pose.pose.position.x, o.pose.pose.position.y = x, y
            o.pose.pose.orientation.z, o.pose.pose.orientation.w = np.sin(th / 2), np.cos(th / 2)
            cls.odom_pub.publish(o)
            time.sleep(0.1)

    def capture(self, out, keys_after):
        """Runs capture_reference, clicks the corners (a wrong one first, undone), then `keys_after`."""
        env = self.env
        p = subprocess.Popen(["rosrun", "vs_nav_perception", "capture_reference", "--out", out], env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        win = None
        end = time.time() + 30
        while time.time() < end and win is None:
            r = subprocess.run(["xdotool", "search", "--name", WINDOW], capture_output=True, text=True, env=env)
            if r.returncode == 0 and r.stdout.split():
                win = r.stdout.split()[0]
            else:
                time.sleep(0.3)
        self.assertIsNotNone(win, "no capture_reference window appeared")
        time.sleep(0.5)
        # no window manager: focus it ourselves; the keys and clicks go through XTEST, as a
        # user's (a window may ignore sent events)
        subprocess.run(["xdotool", "windowfocus", "--sync", win], env=env, timeout=20)

        def do(*args):
            subprocess.run(["xdotool"] + [str(a) for a in args], env=env, check=True, timeout=20)
            time.sleep(0.25)

        do("mousemove", "--window", win, 300, 300, "click", 1)  # a wrong click ...
        do("key", "BackSpace")                                  # ... undone
        for u, v in CORNERS:
            do("mousemove", "--window", win, u, v, "click", 1)
        for k in keys_after:
            do("key", k)
        try:
            out_text, _ = p.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            out_text, _ = p.communicate()
            self.fail("capture_reference did not end after the keys: %s" % out_text)
        return p.returncode, out_text

    def test_1_clicked_corners_are_the_reference_region(self):
        d = tempfile.mkdtemp()
        try:
            rc, text = self.capture(d, ["Return"])
            self.assertEqual(rc, 0, text)
            doc = yaml.safe_load(open(os.path.join(d, "reference.yaml")))
            region = doc["region"]
            for i, (u, v) in enumerate(CORNERS):
                self.assertAlmostEqual(region[2 * i], u, delta=1.5, msg=str(region))
                self.assertAlmostEqual(region[2 * i + 1], v, delta=1.5, msg=str(region))
            self.assertTrue(os.path.exists(os.path.join(d, "reference.png")))
        finally:
            shutil.rmtree(d)

    def test_2_escape_aborts_and_writes_nothing(self):
        d = os.path.join(tempfile.mkdtemp(), "ref")
        rc, text = self.capture(d, ["Escape"])
        self.assertEqual(rc, 1, text)
        self.assertFalse(os.path.exists(os.path.join(d, "reference.yaml")))

    def teach(self, *args):
        p = subprocess.run(["rosrun", "vs_nav_perception", "capture_reference"] + list(args), capture_output=True,
                           text=True, timeout=60)
        return p.returncode, p.stdout + p.stderr

    def test_3_a_route_taught_from_the_odometry(self):
        d = tempfile.mkdtemp()
        try:
            path = os.path.join(d, "route.yaml")
            region = ",".join("%d,%d" % c for c in CORNERS)
            # where the route will start: (1, 1) facing +y
            type(self).odom = (1.0, 1.0, np.pi / 2)
            time.sleep(0.3)
            rc, text = self.teach("--route", path, "--route-start")
            self.assertEqual(rc, 0, text)
            self.assertEqual(yaml.safe_load(open(path))["start_odom"], [1.0, 1.0, 90.0])
            # 2 m ahead, turned left: a pass waypoint in the default folder wp00
            type(self).odom = (1.0, 3.0, np.pi)
            time.sleep(0.3)
            rc, text = self.teach("--route", path, "--append", "--region", region, "--mode", "pass",
                                "--switch-distance", "0.5")
            self.assertEqual(rc, 0, text)
            self.assertIn("waypoint 0 (wp00), pass, from_previous [2.000 m, 0.000 m, 90.00 deg] (from start_odom)",
                          text)
            # 2 m ahead again, turned left again: a stop waypoint, named
            type(self).odom = (-1.0, 3.0, -np.pi / 2)
            time.sleep(0.3)
            rc, text = self.teach("--route", path, "--append", "--region", region, "--name", "hall")
            self.assertEqual(rc, 0, text)
            # refused before the capture: nothing written, the route as it was
            before = open(path).read()
            rc, text = self.teach("--route", path, "--append", "--region", region, "--switch-distance", "0.5")
            self.assertEqual(rc, 2, text)
            self.assertIn("waypoint 2 (?): switch_distance: only for a pass waypoint", text)
            self.assertFalse(os.path.exists(os.path.join(d, "wp02")))
            self.assertEqual(open(path).read(), before)
            rc, text = self.teach("--route", path, "--route-start")
            self.assertEqual(rc, 2, text)
            self.assertIn("start_odom: the route has 2 waypoint(s) already", text)
            # no odometry: written without from_previous, with a warning
            rc, text = self.teach("--route", path, "--append", "--region", region, "--odom", "/no_odometry",
                                "--timeout", "2")
            self.assertEqual(rc, 0, text)
            self.assertIn("warning: no odometry on /no_odometry", text)
            doc = yaml.safe_load(open(path))
            self.assertEqual([w["reference"] for w in doc["waypoints"]], ["wp00", "wp01", "wp02"])
            wps = route.load(path)
            self.assertEqual([(w.name, w.mode) for w in wps], [("wp00", "pass"), ("hall", "stop"), ("wp02", "stop")])
            self.assertEqual(wps[0].switch_distance, 0.5)
            for got, want in ((wps[0].from_previous, [2, 0, 90]), (wps[1].from_previous, [2, 0, 90]),
                              (wps[1].taught_odom, [-1, 3, -90])):
                for g, w in zip(got, want):
                    self.assertAlmostEqual(g, w, places=3, msg=str(got))
            self.assertIsNone(wps[2].from_previous)
            self.assertIsNone(wps[2].taught_odom)
            for i, (u, v) in enumerate(CORNERS):
                self.assertAlmostEqual(wps[1].region[2 * i], u, delta=0.01)
                self.assertAlmostEqual(wps[1].region[2 * i + 1], v, delta=0.01)
        finally:
            shutil.rmtree(d)


if __name__ == "__main__":
    rostest.rosrun("vs_nav_perception", "capture_clicks", CaptureClicks)
