#!/usr/bin/python3
"""The Navigator nodelet with hand-fed inputs (wall clock)."""
import math
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Point, Twist
from nav_msgs.msg import Odometry
from vs_nav_common.diagnostics import DiagnosticsWatch
from vs_nav_msgs.msg import NavigatorState, Obstacle, ObstacleArray, Target

# the reference corners (normalized) and the current ones: the same, half the size — the
# poster straight ahead, farther than at the goal
DESIRED = [(-0.2, -0.25), (0.2, -0.25), (0.2, 0.25), (-0.2, 0.25)]


class Feeder:
    def __init__(self):
        self.odom_pub = rospy.Publisher("/odom", Odometry, queue_size=5)
        self.target_pub = rospy.Publisher("/target", Target, queue_size=5)
        self.obstacles_pub = rospy.Publisher("/obstacles", ObstacleArray, queue_size=5)
        self.send = {"odometry": True, "laser": True, "camera": True}
        self.blocker = None  # an obstacle's points right ahead (base_link)
        self.stop = False
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        rate = rospy.Rate(20)
        while not rospy.is_shutdown() and not self.stop:
            now = rospy.Time.now()
            if self.send["odometry"]:
                o = Odometry()
                o.header.stamp = now
                o.header.frame_id = "odom"
                o.pose.pose.orientation.w = 1.0
                self.odom_pub.publish(o)
            if self.send["laser"]:
                a = ObstacleArray()
                a.header.stamp = now
                a.header.frame_id = "base_link"
                a.status = "ok"
                if self.blocker:
                    ob = Obstacle()
                    for (x, y) in self.blocker:
                        ob.points.append(Point(x, y, 0))
                        ob.knots.append(Point(x, y, 0))
                    a.obstacles.append(ob)
                self.obstacles_pub.publish(a)
            if self.send["camera"]:
                t = Target()
                t.header.stamp = now
                t.header.frame_id = "camera_optical"
                t.status = Target.TRACKING
                t.H_N = [0.5, 0, 0, 0, 0.5, 0, 0, 0, 1]
                t.corners_normalized = [c * 0.5 for xy in DESIRED for c in xy]
                t.corners = [0.0] * 8
                t.G = t.H_N
                self.target_pub.publish(t)
            rate.sleep()


class NavigatorInputs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_navigator_inputs")
        cls.states = []
        cls.bad_states = []
        cls.cmds = []
        cls.bad_cmds = []
        rospy.Subscriber("/navigator/state", NavigatorState, cls.states.append)
        rospy.Subscriber("/bad/navigator/state", NavigatorState, cls.bad_states.append)
        rospy.Subscriber("/cmd_vel", Twist, cls.cmds.append)
        rospy.Subscriber("/bad/cmd_vel", Twist, cls.bad_cmds.append)
        cls.diagnostics = DiagnosticsWatch()

    def wait_for_diagnostic(self, name, pred, timeout, what):
        s = self.diagnostics.wait(name, pred, timeout)
        if s is None:
            self.fail("%s: not within %.0f s (%s)" % (what, timeout, self.diagnostics.describe(name)))
        return s

    def wait_for(self, pred, timeout, what):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            if self.states and pred(self.states[-1]):
                return self.states[-1]
            rospy.sleep(0.05)
        last = self.states[-1] if self.states else None
        self.fail("%s: not within %.0f s (last state: %s)" % (what, timeout, last and (last.behaviour, last.missing, last.controller)))

    def test_all(self):
        # nothing yet: standing still, every input named
        s = self.wait_for(lambda s: True, 20, "a first state")
        s = self.wait_for(lambda s: s.missing == "odometry, laser, camera", 5, "all inputs missing")
        self.assertEqual(s.cmd.linear.x, 0.0)
        self.assertEqual(s.behaviour, "OBJECT_RECOGNITION")
        # inputs: the poster is recognised and the robot drives towards it
        feeder = Feeder()
        s = self.wait_for(lambda s: s.behaviour == "GOAL_DRIVEN" and s.cmd.linear.x > 0.1, 10, "driving")
        self.assertTrue(s.controller.startswith("ibvs"), s.controller)
        self.assertIn("poster recognised", s.last_transition)
        self.assertGreater(self.cmds[-1].linear.x, 0.1)
        # each input going stale stops the robot and is named
        for which in ("odometry", "laser", "camera"):
            feeder.send[which] = False
            s = self.wait_for(lambda s: which in s.missing and s.cmd.linear.x == 0.0 and s.cmd.angular.z == 0.0, 5,
                              "stop on missing " + which)
            self.assertEqual(s.controller, "stop (missing input)")
            if which == "odometry":  # and /diagnostics says so: the input stale, the navigator stopped
                self.wait_for_diagnostic("navigator: inputs", lambda d: d.level == DiagnosticStatus.WARN and
                                         "odometry" in d.message, 3, "the stale odometry in /diagnostics")
                self.wait_for_diagnostic("navigator: state", lambda d: d.level == DiagnosticStatus.WARN and
                                         "missing input" in d.message, 3, "the stop in /diagnostics")
            feeder.send[which] = True
            self.wait_for(lambda s: s.missing == "" and s.cmd.linear.x > 0.1, 5, "moving again after " + which)
        # something right ahead: the emergency stop
        feeder.blocker = [(0.33, 0.03 * i) for i in range(-3, 4)]
        s = self.wait_for(lambda s: s.emergency_stop and s.cmd.linear.x == 0.0, 5, "emergency stop")
        feeder.stop = True
        # the instance with bad parameters never started: no state, no command, an ERROR saying why
        self.wait_for_diagnostic("navigator_bad: state", lambda d: d.level == DiagnosticStatus.ERROR and
                                 "d0" in d.message, 3, "the bad parameters in /diagnostics")
        self.assertEqual(len(self.bad_states), 0)
        self.assertEqual(len(self.bad_cmds), 0)


if __name__ == "__main__":
    rostest.rosrun("vs_nav_control", "navigator_inputs", NavigatorInputs)
