#!/usr/bin/python3
"""Stereo pairs from two free-running cameras (the right view stamped 8 ms late): paired within
~max_pair_offset, the offset said in vo/info, the drive followed; paired not at all by an
instance allowed less than the offset."""
import math
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from vs_nav_msgs.msg import StereoOdometryInfo

OFFSET = 0.008  # s, the simulator's stereo/right_stamp_offset in the launch file


class StereoPairOffset(unittest.TestCase):
    def test_pairs_within_the_offset(self):
        rospy.init_node("test_stereo_pair_offset", anonymous=True)
        lock = threading.Lock()
        vo, info, gt, strict = [], [], [], []

        def keep(lst):
            def f(m):
                with lock:
                    lst.append(m)
            return f
        rospy.Subscriber("/vo/odom", Odometry, keep(vo))
        rospy.Subscriber("/vo/info", StereoOdometryInfo, keep(info))
        rospy.Subscriber("/ground_truth/odom", Odometry, keep(gt))
        rospy.Subscriber("/strict/vo/odom", Odometry, keep(strict))
        cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        end = rospy.Time.now() + rospy.Duration(60)
        while not rospy.is_shutdown() and rospy.Time.now() < end:
            with lock:
                if len(vo) > 5 and gt:
                    break
            rospy.sleep(0.05)
        with lock:
            self.assertGreater(len(vo), 5, "no vo/odom from pairs 8 ms apart")
            x0, gx0 = vo[-1].pose.pose.position.x, gt[-1].pose.pose.position.x
        t = Twist()
        t.linear.x = 0.2
        stop = rospy.Time.now() + rospy.Duration(4.0)
        while rospy.Time.now() < stop and not rospy.is_shutdown():
            cmd.publish(t)
            rospy.sleep(0.05)
        cmd.publish(Twist())
        rospy.sleep(1.0)
        with lock:
            offsets = [m.pair_offset for m in info]
            moved = vo[-1].pose.pose.position.x - x0
            truth = gt[-1].pose.pose.position.x - gx0
            n_strict = len(strict)
        self.assertTrue(offsets)
        for o in offsets:
            self.assertAlmostEqual(o, OFFSET, delta=1e-6)
        self.assertGreater(truth, 0.5)
        self.assertLess(abs(moved - truth), 0.1 * truth, "vo moved %.3f m, the truth %.3f m" % (moved, truth))
        self.assertEqual(n_strict, 0, "pairs 8 ms apart were made with max_pair_offset 5 ms")


if __name__ == "__main__":
    rostest.rosrun("vs_nav_perception", "stereo_pair_offset", StereoPairOffset)
