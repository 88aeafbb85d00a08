#!/usr/bin/python3
"""capture_reference with a user: the four corners clicked in its window (one wrong click
undone with Backspace), Enter accepts; the reference written has the clicked region, and
Esc aborts writing nothing. Headless: Xvfb + xdotool."""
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
from sensor_msgs.msg import CameraInfo, Image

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


if __name__ == "__main__":
    rostest.rosrun("vs_nav_perception", "capture_clicks", CaptureClicks)
