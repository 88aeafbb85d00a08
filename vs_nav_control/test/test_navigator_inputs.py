#!/usr/bin/python3
"""The Navigator nodelet with hand-fed inputs (wall clock)."""
import math
import threading
import unittest

import actionlib
import rospy
import rostest
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Point, TransformStamped, Twist
from nav_msgs.msg import Odometry
from vs_nav_common.diagnostics import DiagnosticsWatch
from sensor_msgs.msg import CameraInfo, Image
from vs_nav_msgs.msg import (GoalReference, GoalReferenceStatus, NavigateToReferenceAction, NavigateToReferenceGoal,
                             NavigateToReferenceResult, NavigatorState, Obstacle, ObstacleArray, Target)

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

    def test_goal_before_the_camera(self):
        """A goal sent as the robot comes up, before its first camera_info: it waits for the
        camera's mounting (ACTIVE, not one command) and drives once camera_info and tf come;
        without them it fails after max_missing_time, saying why."""
        answers = {}
        for ns in ("early", "blind"):  # the detector's part: every reference accepted
            pub = rospy.Publisher("/%s/landmark/goal_status" % ns, GoalReferenceStatus, queue_size=2, latch=True)
            answers[ns] = pub
            rospy.Subscriber("/%s/landmark/goal" % ns, GoalReference,
                             lambda m, pub=pub: pub.publish(GoalReferenceStatus(goal_id=m.goal_id, accepted=True,
                                                                                features=100)))
        early_states = []
        rospy.Subscriber("/early/navigator/state", NavigatorState, early_states.append)
        early_cmds = []
        rospy.Subscriber("/early/cmd_vel", Twist, early_cmds.append)
        goal = NavigateToReferenceGoal()
        goal.reference = Image(height=480, width=640, encoding="mono8", step=640, data=bytes(640 * 480))
        clients = {}
        for ns in ("early", "blind"):
            c = actionlib.SimpleActionClient("/%s/navigate_to_reference" % ns, NavigateToReferenceAction)
            self.assertTrue(c.wait_for_server(rospy.Duration(20)), ns)
            c.send_goal(goal)
            clients[ns] = c
        rospy.sleep(2.5)
        for ns, c in clients.items():
            self.assertEqual(c.get_state(), GoalStatus.ACTIVE, "%s: %s" % (ns, c.get_goal_status_text()))
        self.assertEqual(len(early_cmds), 0, "commands before the camera's mounting was known")
        # the camera comes up on "early": tf base -> optical (0.9 m up, looking ahead), camera_info
        broadcaster = tf2_ros.StaticTransformBroadcaster()
        T = TransformStamped()
        T.header.stamp = rospy.Time.now()
        T.header.frame_id = "early_base_link"
        T.child_frame_id = "early_camera_optical"
        T.transform.translation.z = 0.9
        T.transform.rotation.x, T.transform.rotation.y, T.transform.rotation.z, T.transform.rotation.w = -0.5, 0.5, -0.5, 0.5
        broadcaster.sendTransform(T)
        info_pub = rospy.Publisher("/early/camera/camera_info", CameraInfo, queue_size=2)
        info = CameraInfo(width=640, height=480)
        info.header.frame_id = "early_camera_optical"
        info.K = [554, 0, 319.5, 0, 554, 239.5, 0, 0, 1]
        info.P = [554, 0, 319.5, 0, 0, 554, 239.5, 0, 0, 0, 1, 0]
        end = rospy.Time.now() + rospy.Duration(10)
        while rospy.Time.now() < end and not any(s.behaviour == "OBJECT_RECOGNITION" for s in early_states):
            info.header.stamp = rospy.Time.now()
            info_pub.publish(info)
            rospy.sleep(0.1)
        behaviours = sorted(set(s.behaviour for s in early_states))
        self.assertIn("OBJECT_RECOGNITION", behaviours, "the navigator never started (states: %s)" % behaviours)
        self.assertEqual(clients["early"].get_state(), GoalStatus.ACTIVE, clients["early"].get_goal_status_text())
        # "blind" never had a camera: FAILED after max_missing_time (4 s), naming what is missing
        self.assertTrue(clients["blind"].wait_for_result(rospy.Duration(10)))
        r = clients["blind"].get_result()
        self.assertEqual(r.outcome, NavigateToReferenceResult.FAILED)
        self.assertIn("mounting is unknown", r.reason)
        self.assertIn("camera_info", r.reason)
        clients["early"].cancel_goal()


if __name__ == "__main__":
    rostest.rosrun("vs_nav_control", "navigator_inputs", NavigatorInputs)
