#!/usr/bin/python3
"""Detector + tracker in the simulator: tracked corners against the truth, ESTIMATED while
the poster is out of view (corners against the truth), re-detected when back in view."""
import math
import unittest

import rospy
import rostest
from geometry_msgs.msg import Pose2D, Twist
from nav_msgs.msg import Odometry
from vs_nav_msgs.msg import Target
from vs_nav_msgs.srv import SetRobotPose

FX = FY = 554.0
CX, CY = 319.5, 239.5
# thesis_experiment.yaml's poster: centre (6.44, 0, 0.9), facing -x, 0.558 x 0.735 m
CORNERS = [(6.44, 0.279, 0.9 + 0.3675), (6.44, -0.279, 0.9 + 0.3675), (6.44, -0.279, 0.9 - 0.3675),
           (6.44, 0.279, 0.9 - 0.3675)]


def project(x, y, th, p):
    dx, dy, dz = p[0] - x, p[1] - y, p[2] - 0.9
    zc = dx * math.cos(th) + dy * math.sin(th)
    xc = dx * math.sin(th) - dy * math.cos(th)
    yc = -dz
    return (FX * xc / zc + CX, FY * yc / zc + CY), zc


def yaw(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class PerceptionInSim(unittest.TestCase):
    def setUp(self):
        rospy.init_node("test_perception_sim", anonymous=True)
        self.targets = []
        self.gt = None
        rospy.Subscriber("/target", Target, self.targets.append)
        rospy.Subscriber("/ground_truth/odom", Odometry, self.on_gt)
        self.odom = None
        self.tracked_at = None  # (ground truth, odometry) at the last TRACKING message
        rospy.Subscriber("/odom", Odometry, self.on_odom)
        self.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=5)

    def on_gt(self, m):
        p = m.pose.pose
        self.gt = (p.position.x, p.position.y, yaw(p.orientation))

    def on_odom(self, m):
        p = m.pose.pose
        self.odom = (p.position.x, p.position.y, yaw(p.orientation))
        if self.targets and self.targets[-1].status == Target.TRACKING and self.gt:
            self.tracked_at = (self.gt, self.odom)

    def odometry_pose(self):
        """Where the wheel odometry says the robot is, in map: the pose when the poster was
        last tracked composed with the odometry's motion since."""
        (gx, gy, gth), (ox, oy, oth) = self.tracked_at
        cx, cy, cth = self.odom
        c, s = math.cos(-oth), math.sin(-oth)
        dx, dy = c * (cx - ox) - s * (cy - oy), s * (cx - ox) + c * (cy - oy)
        return (gx + math.cos(gth) * dx - math.sin(gth) * dy, gy + math.sin(gth) * dx + math.cos(gth) * dy,
                gth + cth - oth)

    def wait_status(self, status, timeout):
        t_end = rospy.get_time() + timeout
        while rospy.get_time() < t_end and not rospy.is_shutdown():
            if self.targets and self.targets[-1].status == status:
                return self.targets[-1]
            rospy.sleep(0.05)
        last = self.targets[-1] if self.targets else None
        self.fail("no status %d within %.0f s (last: %s)" % (status, timeout,
                  "none" if last is None else "%d %s" % (last.status, last.reason)))

    def drive(self, v, w, seconds):
        t_end = rospy.get_time() + seconds
        while rospy.get_time() < t_end and not rospy.is_shutdown():
            t = Twist()
            t.linear.x, t.angular.z = v, w
            self.cmd.publish(t)
            rospy.sleep(0.05)

    def corner_error(self, msg):
        return self.corner_distance([msg.corners[2 * k:2 * k + 2] for k in range(4)], self.gt)

    @staticmethod
    def corner_distance(corners, pose):
        err = 0.0
        for k, p in enumerate(CORNERS):
            (u, v), _ = project(pose[0], pose[1], pose[2], p)
            err = max(err, math.hypot(corners[k][0] - u, corners[k][1] - v))
        return err

    def test_track_lose_estimate_redetect(self):
        rospy.wait_for_service("/simulator/set_pose", timeout=60)
        ok = rospy.ServiceProxy("/simulator/set_pose", SetRobotPose)(Pose2D(x=3.2, y=0.9, theta=-0.27))
        self.assertTrue(ok.success, ok.message)
        m = self.wait_status(Target.TRACKING, 60.0)
        rospy.sleep(0.5)
        m = self.targets[-1]
        self.assertEqual(m.status, Target.TRACKING)
        e = self.corner_error(m)
        rospy.loginfo("tracking, standing: corner error %.2f px", e)
        self.assertLess(e, 2.0)
        # move while tracking (the plane's scale comes from this motion), then turn away
        self.drive(0.2, 0.0, 3.0)
        self.drive(0.0, 0.0, 0.6)
        m = self.targets[-1]
        self.assertEqual(m.status, Target.TRACKING, m.reason)
        self.assertTrue(m.plane_known, "the plane was not estimated while moving")
        self.drive(0.0, 0.6, 1.7)  # ~1 rad left: the poster is out of view, still in front
        self.drive(0.0, 0.0, 0.6)
        m = self.targets[-1]
        self.assertEqual(m.status, Target.ESTIMATED, m.reason)
        e = self.corner_error(m)
        # what the odometry's drift alone implies: the true corners seen from where it says
        # the robot is (far off the optical axis, 1 % of a turn is tens of pixels)
        truth_from_odom = [project(*self.odometry_pose(), p)[0] for p in CORNERS]
        implied = self.corner_distance(truth_from_odom, self.gt)
        rospy.loginfo("estimated, out of view: corner error %.1f px, the odometry's drift implies %.1f px", e, implied)
        self.assertLess(e, 1.5 * implied + 10.0)
        # turn back: re-detected and tracked
        self.drive(0.0, -0.6, 1.7)
        m = self.wait_status(Target.TRACKING, 20.0)
        self.drive(0.0, 0.0, 1.0)  # standing still: the truth and the image agree in time
        self.assertEqual(self.targets[-1].status, Target.TRACKING, self.targets[-1].reason)
        e = self.corner_error(self.targets[-1])
        rospy.loginfo("re-detected: corner error %.2f px", e)
        self.assertLess(e, 2.0)


if __name__ == "__main__":
    rostest.rosrun("vs_nav_perception", "perception_in_sim", PerceptionInSim)
