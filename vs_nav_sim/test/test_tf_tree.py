#!/usr/bin/python3
"""The simulator's tf tree is complete and its messages are well-formed."""
import math
import unittest

import rospy
import rostest
import tf2_ros
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image, LaserScan

FRAMES = ["odom", "base_link", "camera_link", "camera_optical", "laser",
          "stereo_left_optical", "stereo_right_optical"]


class TfTree(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_tf_tree")
        cls.buf = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.buf)

    def wait(self, topic, cls, timeout=60.0):
        return rospy.wait_for_message(topic, cls, timeout=timeout)

    def test_every_frame_reaches_map(self):
        for f in FRAMES:
            t = self.buf.lookup_transform("map", f, rospy.Time(0), rospy.Duration(60.0))
            self.assertEqual(t.child_frame_id if f != "map" else f, f)

    def test_camera_is_horizontal_on_the_axis_at_0_9_m(self):
        t = self.buf.lookup_transform("base_link", "camera_optical", rospy.Time(0), rospy.Duration(60.0))
        tr, q = t.transform.translation, t.transform.rotation
        self.assertAlmostEqual(tr.x, 0.0, places=6)
        self.assertAlmostEqual(tr.y, 0.0, places=6)
        self.assertAlmostEqual(tr.z, 0.9, places=6)
        # optical z (forward) = base x: rotate (0,0,1) by q
        x, y, z, w = q.x, q.y, q.z, q.w
        fwd = (2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y))
        self.assertAlmostEqual(fwd[0], 1.0, places=6)
        self.assertAlmostEqual(fwd[2], 0.0, places=6)

    def test_stereo_baseline(self):
        t = self.buf.lookup_transform("stereo_left_optical", "stereo_right_optical", rospy.Time(0), rospy.Duration(60.0))
        self.assertAlmostEqual(t.transform.translation.x, 0.12, places=6)
        info = self.wait("/stereo/right/camera_info", CameraInfo)
        self.assertAlmostEqual(-info.P[3] / info.P[0], 0.12, places=6)

    def test_messages(self):
        img = self.wait("/camera/image_raw", Image)
        self.assertEqual((img.width, img.height, img.encoding), (640, 480, "bgr8"))
        self.assertEqual(img.header.frame_id, "camera_optical")
        self.assertGreater(img.header.stamp.to_sec(), 0.0)
        info = self.wait("/camera/camera_info", CameraInfo)
        self.assertGreater(info.K[0], 0.0)
        left = self.wait("/stereo/left/image_raw", Image)
        self.assertEqual(left.encoding, "mono8")
        scan = self.wait("/scan", LaserScan)
        self.assertEqual(len(scan.ranges), 683)
        self.assertEqual(scan.header.frame_id, "laser")
        self.assertAlmostEqual(scan.angle_max - scan.angle_min, 682 * scan.angle_increment, places=4)
        self.assertAlmostEqual(math.degrees(scan.angle_max - scan.angle_min), 239.8, delta=0.5)
        self.assertTrue(all(math.isinf(r) or scan.range_min <= r <= scan.range_max for r in scan.ranges))
        self.assertTrue(any(math.isfinite(r) for r in scan.ranges))
        odom = self.wait("/odom", Odometry)
        self.assertEqual((odom.header.frame_id, odom.child_frame_id), ("odom", "base_link"))
        gt = self.wait("/ground_truth/odom", Odometry)
        self.assertEqual(gt.header.frame_id, "map")


if __name__ == "__main__":
    rostest.rosrun("vs_nav_sim", "test_tf_tree", TfTree)
