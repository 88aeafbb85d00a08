#!/usr/bin/python3
"""LaserOdometry in the simulator: the heading of /laser_odom against the ground truth and /odom."""
import math
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry


def yaw(o):
    q = o.pose.pose.orientation
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class Heading:
    """The heading turned since the first message (unwrapped)."""

    def __init__(self):
        self.first = self.last = None
        self.turned = 0.0
        self.count = 0
        self.frame = None

    def __call__(self, msg):
        y = yaw(msg)
        if self.first is None:
            self.first = self.last = y
        self.turned += math.remainder(y - self.last, 2 * math.pi)
        self.last = y
        self.count += 1
        self.frame = msg.header.frame_id


class LaserOdometryInSim(unittest.TestCase):
    def test_heading_held_through_turns(self):
        rospy.init_node("test_laser_odometry_sim")
        truth, wheel, laser = Heading(), Heading(), Heading()
        pub = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        # start all three together: the first /laser_odom fixes the common start
        started = []

        def on_laser(m):
            if not started:
                started.append(True)
            laser(m)

        rospy.Subscriber("/laser_odom", Odometry, on_laser)
        rospy.Subscriber("/ground_truth/odom", Odometry, lambda m: started and truth(m))
        rospy.Subscriber("/odom", Odometry, lambda m: started and wheel(m))
        t_end = rospy.get_time() + 30.0
        while not started and rospy.get_time() < t_end and not rospy.is_shutdown():
            rospy.sleep(0.1)
        self.assertTrue(started, "no /laser_odom within 30 s")
        # two turns on the spot at 0.8 rad/s, then 1 m ahead at 0.25 m/s
        cmd = Twist()
        t0 = rospy.get_time()
        rate = rospy.Rate(20)
        while truth.turned < 4 * math.pi and rospy.get_time() - t0 < 40 and not rospy.is_shutdown():
            cmd.angular.z = 0.8
            pub.publish(cmd)
            rate.sleep()
        cmd.angular.z = 0.0
        t1 = rospy.get_time()
        while rospy.get_time() - t1 < 4.0 and not rospy.is_shutdown():
            cmd.linear.x = 0.25
            pub.publish(cmd)
            rate.sleep()
        cmd.linear.x = 0.0
        for _ in range(20):
            pub.publish(cmd)
            rate.sleep()
        rospy.sleep(1.0)
        self.assertEqual(laser.frame, "laser_odom")
        self.assertGreater(laser.count, 500)
        self.assertGreater(truth.turned, 4 * math.pi - 0.1)
        e_laser = math.degrees(abs(laser.turned - truth.turned))
        e_wheel = math.degrees(abs(wheel.turned - truth.turned))
        rospy.loginfo("turned %.1f deg: laser odometry off by %.3f deg, the wheels by %.2f deg",
                      math.degrees(truth.turned), e_laser, e_wheel)
        self.assertGreater(e_wheel, 5.0)  # the simulator's 2 % turn scale
        self.assertLess(e_laser, 0.5)


if __name__ == "__main__":
    rostest.rosrun("vs_nav_obstacles", "laser_odometry_in_sim", LaserOdometryInSim)
