#!/usr/bin/python3
"""Drive the simulator through ROS: commands, collisions, services."""
import math
import unittest

import rospy
import rostest
from geometry_msgs.msg import Pose2D, Twist
from nav_msgs.msg import Odometry
from std_srvs.srv import Empty
from vs_nav_msgs.msg import CollisionEvent
from vs_nav_msgs.srv import RenderCamera, SetRobotPose


def yaw(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class SimDrive(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_drive")
        cls.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=10)
        cls.gt = None
        cls.collisions = []
        rospy.Subscriber("/ground_truth/odom", Odometry, cls._on_gt)
        rospy.Subscriber("/simulator/collision", CollisionEvent, lambda m: cls.collisions.append(m))
        for s in ("reset", "set_pose", "render_camera"):
            rospy.wait_for_service("/simulator/" + s, timeout=60)
        cls.reset = rospy.ServiceProxy("/simulator/reset", Empty)
        cls.set_pose = rospy.ServiceProxy("/simulator/set_pose", SetRobotPose)
        cls.render = rospy.ServiceProxy("/simulator/render_camera", RenderCamera)
        rospy.wait_for_message("/ground_truth/odom", Odometry, timeout=60)

    @classmethod
    def _on_gt(cls, m):
        cls.gt = m

    def pose(self):
        p = self.gt.pose.pose
        return p.position.x, p.position.y, yaw(p.orientation)

    def drive(self, v, w, seconds):
        """Publish (v, w) at 20 Hz for `seconds` of sim time."""
        t_end = rospy.Time.now() + rospy.Duration(seconds)
        r = rospy.Rate(20)
        while rospy.Time.now() < t_end and not rospy.is_shutdown():
            self.cmd.publish(self.twist(v, w))
            r.sleep()

    @staticmethod
    def twist(v, w):
        t = Twist()
        t.linear.x = v
        t.angular.z = w
        return t

    def settle(self, seconds=1.0):
        rospy.sleep(seconds)

    def test_1_forward_and_turn(self):
        self.reset()
        self.settle(0.5)
        x0, y0, th0 = self.pose()
        self.drive(0.3, 0.0, 2.0)
        self.settle(1.0)  # no command -> the base brakes after 0.5 s
        x1, y1, th1 = self.pose()
        # 2 s at 0.3 m/s (after a 0.3 s ramp), then 0.5 s more before the timeout and a ramp down
        travelled = x1 - x0
        self.assertGreater(travelled, 0.3 * 2.0 - 0.1)
        self.assertLess(travelled, 0.3 * 2.5 + 0.1)
        self.assertAlmostEqual(y1, y0, delta=1e-6)
        self.assertAlmostEqual(self.gt.twist.twist.linear.x, 0.0, places=6)
        self.drive(0.0, 0.6, 2.0)
        self.settle(1.0)
        x2, y2, th2 = self.pose()
        self.assertAlmostEqual(x2, x1, delta=1e-6)
        turned = math.atan2(math.sin(th2 - th1), math.cos(th2 - th1))
        self.assertGreater(turned, 0.6 * 2.0 - 0.2)
        self.assertLess(turned, 0.6 * 2.5 + 0.2)

    def test_2_collision_stops_the_robot(self):
        self.reset()
        self.settle(0.5)
        n0 = len(self.collisions)
        # the thesis world's first box: front face at x = 2.35, straight ahead of the start
        self.drive(0.5, 0.0, 8.0)
        self.settle(1.0)
        self.assertEqual(len(self.collisions) - n0, 1, "exactly one collision event")
        c = self.collisions[-1]
        self.assertEqual(c.object, "obstacle[0]")
        self.assertAlmostEqual(c.contact.x, 2.35, delta=0.02)
        x, y, _ = self.pose()
        self.assertAlmostEqual(x, 2.35 - 0.25, delta=0.01)
        self.assertLessEqual(x, 2.35 - 0.25 + 1e-3)
        self.assertAlmostEqual(self.gt.twist.twist.linear.x, 0.0, places=6)

    def test_3_services(self):
        self.reset()
        r = self.set_pose(Pose2D(x=2.6, y=0.05, theta=0.0))
        self.assertFalse(r.success)
        self.assertIn("obstacle[0]", r.message)
        r = self.set_pose(Pose2D(x=1.0, y=-1.0, theta=0.5))
        self.assertTrue(r.success, r.message)
        self.settle(0.5)
        x, y, th = self.pose()
        self.assertAlmostEqual(x, 1.0, delta=1e-6)
        self.assertAlmostEqual(th, 0.5, delta=1e-6)
        img = self.render(Pose2D(x=5.0, y=0.0, theta=0.0))
        self.assertTrue(img.success)
        self.assertEqual((img.image.width, img.image.height), (640, 480))
        self.assertEqual(len(img.image.data), 640 * 480 * 3)
        self.assertGreater(img.camera_info.K[0], 0)
        bad = self.render(Pose2D(x=float("nan"), y=0.0, theta=0.0))
        self.assertFalse(bad.success)

    def test_4_nan_command_is_ignored(self):
        self.reset()
        self.settle(0.5)
        self.drive(float("nan"), 0.0, 1.0)
        self.assertAlmostEqual(self.gt.twist.twist.linear.x, 0.0, places=9)


if __name__ == "__main__":
    rostest.rosrun("vs_nav_sim", "sim_drive", SimDrive)
