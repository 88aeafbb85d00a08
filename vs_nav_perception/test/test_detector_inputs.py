#!/usr/bin/python3
"""The LandmarkDetector nodelet with hand-fed inputs: bad inputs are refused saying why and
never produce a detection."""
import threading
import unittest

import cv2
from diagnostic_msgs.msg import DiagnosticStatus
import numpy as np
import rospy
import rostest
from cv_bridge import CvBridge
from sensor_msgs.msg import CameraInfo, Image
from vs_nav_common.diagnostics import DiagnosticsWatch
from vs_nav_msgs.msg import Detection, GoalReference, GoalReferenceStatus

GRAF = "/usr/share/doc/opencv-doc/examples/data/graf1.png"  # a textured poster (opencv-doc)


def camera_info(K, D=(0, 0, 0, 0, 0)):
    ci = CameraInfo()
    ci.header.frame_id = "camera_optical"
    ci.width, ci.height = 640, 480
    ci.distortion_model = "plumb_bob"
    ci.D = list(D)
    ci.K = list(K)
    ci.R = [1, 0, 0, 0, 1, 0, 0, 0, 1]
    ci.P = [K[0], 0, K[2], 0, 0, K[4], K[5], 0, 0, 0, 1, 0]
    return ci


GOOD_K = [554, 0, 319.5, 0, 554, 239.5, 0, 0, 1]


class DetectorInputs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_detector_inputs")
        cls.bridge = CvBridge()
        cls.info_pub = rospy.Publisher("/camera/camera_info", CameraInfo, queue_size=2)
        cls.image_pub = rospy.Publisher("/camera/image_raw", Image, queue_size=2)
        cls.goal_pub = rospy.Publisher("/landmark/goal", GoalReference, queue_size=2, latch=True)
        cls.bad_goal_pub = rospy.Publisher("/bad/landmark/goal", GoalReference, queue_size=2, latch=True)
        cls.lock = threading.Lock()
        cls.statuses, cls.detections = [], []
        rospy.Subscriber("/landmark/goal_status", GoalReferenceStatus, lambda m: cls.keep(cls.statuses, m))
        rospy.Subscriber("/bad/landmark/goal_status", GoalReferenceStatus, lambda m: cls.keep(cls.statuses, m))
        rospy.Subscriber("/detection", Detection, lambda m: cls.keep(cls.detections, m))
        cls.diagnostics = DiagnosticsWatch()
        poster = cv2.resize(cv2.imread(GRAF), (320, 256))
        cls.frame = np.full((480, 640, 3), 90, np.uint8)
        cls.frame[112:368, 160:480] = poster
        rospy.sleep(1.0)

    @classmethod
    def keep(cls, into, m):
        with cls.lock:
            into.append(m)

    def status_of(self, goal_id, timeout=10.0):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            with self.lock:
                for s in self.statuses:
                    if s.goal_id == goal_id:
                        return s
            rospy.sleep(0.05)
        return None

    def diagnostic(self, name, pred, timeout=4.0):
        s = self.diagnostics.wait(name, pred, timeout)
        if s is None:
            self.fail(self.diagnostics.describe(name))
        return s

    def goal(self, goal_id, image, pub=None):
        g = GoalReference()
        g.header.stamp = rospy.Time.now()
        g.goal_id = goal_id
        g.reference = self.bridge.cv2_to_imgmsg(image, "bgr8")
        (pub or self.goal_pub).publish(g)

    def feed(self, info, image_msg, seconds):
        end = rospy.Time.now() + rospy.Duration(seconds)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            stamp = rospy.Time.now()
            info.header.stamp = stamp
            image_msg.header.stamp = stamp
            image_msg.header.frame_id = "camera_optical"
            self.info_pub.publish(info)
            self.image_pub.publish(image_msg)
            rospy.sleep(0.1)

    def test_1_a_detector_that_did_not_start_answers_every_goal_with_why(self):
        self.goal(11, self.frame, self.bad_goal_pub)
        s = self.status_of(11)
        self.assertIsNotNone(s, "the detector that did not start never answered the goal")
        self.assertFalse(s.accepted)
        self.assertIn("did not start", s.reason)
        self.assertIn("3pt", s.reason)
        self.diagnostic("detector_bad: state", lambda d: d.level == DiagnosticStatus.ERROR and "did not start" in d.message)

    def test_2_a_camera_info_with_K_zero_refuses_goals_and_detects_nothing(self):
        self.feed(camera_info([0] * 9), self.bridge.cv2_to_imgmsg(self.frame, "bgr8"), 1.0)
        self.goal(21, self.frame)
        s = self.status_of(21)
        self.assertIsNotNone(s)
        self.assertFalse(s.accepted)
        self.assertIn("K is all zero", s.reason)
        self.diagnostic("detector: state", lambda d: d.level == DiagnosticStatus.ERROR and "K is all zero" in d.message)
        self.diagnostic("detector: inputs", lambda d: "Hz" in [v.value for v in d.values if v.key == "camera image"][0])
        with self.lock:
            self.assertEqual([d for d in self.detections if d.goal_id == 21], [])

    def test_3_a_featureless_reference_is_refused(self):
        self.feed(camera_info(GOOD_K), self.bridge.cv2_to_imgmsg(self.frame, "bgr8"), 0.5)
        self.goal(31, np.full((480, 640, 3), 128, np.uint8))
        s = self.status_of(31)
        self.assertIsNotNone(s)
        self.assertFalse(s.accepted)
        self.assertIn("feature", s.reason)

    def test_4_an_encoding_not_handled_gives_no_detection_then_a_good_image_does(self):
        self.feed(camera_info(GOOD_K), self.bridge.cv2_to_imgmsg(self.frame, "bgr8"), 0.5)
        self.goal(41, self.frame)
        s = self.status_of(41)
        self.assertTrue(s is not None and s.accepted, s)
        depth = self.bridge.cv2_to_imgmsg(np.zeros((480, 640), np.uint16), "16UC1")
        t0 = rospy.Time.now()
        self.feed(camera_info(GOOD_K), depth, 1.5)
        with self.lock:  # (a detection of the last good frame may still come, stamped before t0)
            self.assertEqual([d for d in self.detections if d.header.stamp >= t0], [], "a 16UC1 image gave a detection")
        # a distorted camera's raw image (its lens undone here) is used
        self.feed(camera_info(GOOD_K, (-0.28, 0.09, 0.0008, -0.0005, 0.0)), self.bridge.cv2_to_imgmsg(self.frame, "bgr8"), 2.0)
        with self.lock:
            found = [d for d in self.detections if d.goal_id == 41]
        self.assertTrue(found, "no detection on a good image after the bad ones")


if __name__ == "__main__":
    rostest.rosrun("vs_nav_perception", "detector_inputs", DetectorInputs)
