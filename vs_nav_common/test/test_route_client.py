#!/usr/bin/python3
"""send_goal --route against a stand-in navigate_route server (this test): the goal as the
navigator receives it (the waypoints in order, from_previous in radians, the modes), the
feedback and the result printed, exit 0 on GOAL_REACHED, 1 on FAILED naming the waypoint,
and Ctrl-C cancelling the route (the server sees the cancel, the client exits 1)."""
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import actionlib
import cv2
import rospy
import rostest
from vs_nav_msgs.msg import NavigateRouteAction, NavigateRouteFeedback, NavigateRouteResult, RouteWaypoint

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))
from vs_nav_common import reference  # noqa: E402

SEND_GOAL = os.path.join(HERE, "..", "..", "vs_nav_control", "scripts", "send_goal")


import fake_camera_info  # noqa: E402  (test/, beside this file)

Info = fake_camera_info.camera_info(0.0)


class RouteClient(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_route_client")
        cls.dir = tempfile.mkdtemp()
        img = cv2.imread("/usr/share/doc/opencv-doc/examples/data/graf1.png")
        for name in ("room1", "hall"):
            reference.write(os.path.join(cls.dir, name), img, [100, 80, 700, 90, 690, 560, 110, 550], Info, "test")
        cls.path = os.path.join(cls.dir, "route.yaml")
        with open(cls.path, "w") as f:
            f.write("waypoints:\n"
                    "  - {reference: room1, mode: pass, switch_distance: 0.7, from_previous: [2.0, 0.5, 90]}\n"
                    "  - {reference: hall, from_previous: [1.5, 0, -45], position_tolerance: 0.03}\n")
        cls.script, cls.goals = "reach", []
        cls.server = actionlib.SimpleActionServer("navigate_route", NavigateRouteAction, cls.execute, auto_start=False)
        cls.server.start()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir)

    @classmethod
    def execute(cls, goal):
        cls.goals.append(goal)
        n = len(goal.waypoints)
        r = NavigateRouteResult(failed_waypoint=-1, position_error=-1.0)
        for k in range(n):
            f = NavigateRouteFeedback(waypoint=k, waypoints=n, name=goal.waypoints[k].name, behaviour="ODOMETRIC_LEG",
                                      target_status="lost", distance=-1.0)
            cls.server.publish_feedback(f)
            rospy.sleep(0.2)
            f.behaviour, f.target_status, f.distance = "GOAL_DRIVEN", "tracking", 1.25
            cls.server.publish_feedback(f)
            rospy.sleep(0.2)
            if cls.script == "cancel":
                end = time.time() + 20
                while not cls.server.is_preempt_requested() and time.time() < end:
                    rospy.sleep(0.05)
                cls.cancelled = cls.server.is_preempt_requested()
                r.outcome, r.reason, r.failed_waypoint = NavigateRouteResult.PREEMPTED, "cancelled", k
                cls.server.set_preempted(r)
                return
            if cls.script == "fail" and k == 1:
                r.outcome, r.failed_waypoint = NavigateRouteResult.FAILED, 1
                r.reason = "waypoint 1 (hall): the poster was not found (search ended)"
                cls.server.set_aborted(r)
                return
            r.reached += 1
            r.reached_at.append(10.0 * (k + 1))
            r.leg_duration.append(10.0)
            r.losses.append(k)
            r.searches.append(2 * k)
        r.outcome, r.reason, r.duration = NavigateRouteResult.GOAL_REACHED, "every waypoint reached", 20.5
        r.position_error, r.heading_error = 0.012, math.radians(0.5)
        cls.server.set_succeeded(r)

    def send(self, *extra):
        return subprocess.Popen(["/usr/bin/python3", SEND_GOAL, "--route", self.path, "--wait", "20"] + list(extra),
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    def test_1_reached(self):
        type(self).script = "reach"
        p = self.send()
        out, _ = p.communicate(timeout=60)
        self.assertEqual(p.returncode, 0, out)
        g = self.goals[-1]
        self.assertEqual([w.name for w in g.waypoints], ["room1", "hall"])
        self.assertEqual([w.mode for w in g.waypoints], [RouteWaypoint.PASS, RouteWaypoint.STOP])
        self.assertAlmostEqual(g.waypoints[0].from_previous[2], math.pi / 2)
        self.assertAlmostEqual(g.waypoints[1].from_previous[2], -math.pi / 4)
        self.assertEqual((g.waypoints[0].switch_distance, g.waypoints[1].position_tolerance), (0.7, 0.03))
        self.assertEqual((g.waypoints[0].reference.width, g.waypoints[0].reference.encoding), (800, "bgr8"))
        self.assertIn("send_goal:   waypoint 0 (room1): pass, from_previous 2.00 m 0.50 m 90.0 deg", out)
        self.assertIn("send_goal: waypoint 0 (1 of 2) room1", out)
        self.assertIn("send_goal: waypoint 1 (2 of 2) hall", out)
        self.assertRegex(out, r"waypoint 1 \(2 of 2\) hall +GOAL_DRIVEN +target tracking +distance 1.25 m")
        self.assertIn("send_goal: GOAL_REACHED: every waypoint reached (reached 2/2, 20.5 s; the last stop "
                      "waypoint's estimated error 0.012 m 0.50 deg)", out)
        self.assertIn("send_goal:   waypoint 0 (room1): reached at 10.0 s (leg 10.0 s), 0 loss(es), 0 search(es)", out)
        self.assertIn("send_goal:   waypoint 1 (hall): reached at 20.0 s (leg 10.0 s), 1 loss(es), 2 search(es)", out)

    def test_2_failed_names_the_waypoint(self):
        type(self).script = "fail"
        p = self.send("--quiet")
        out, _ = p.communicate(timeout=60)
        self.assertEqual(p.returncode, 1, out)
        self.assertIn("send_goal: FAILED: waypoint 1 (hall): the poster was not found (search ended) (reached 1/2", out)
        self.assertIn("send_goal:   waypoint 0 (room1): reached at 10.0 s", out)
        self.assertIn("send_goal:   ended at waypoint 1 (hall), not reached", out)
        # --quiet: one line per (waypoint, behaviour)
        self.assertEqual(out.count("waypoint 0 (1 of 2) room1"), 2, out)

    def test_3_ctrl_c_cancels(self):
        type(self).script, type(self).cancelled = "cancel", False
        n = len(self.goals)
        p = self.send()
        end = time.time() + 30
        while len(self.goals) == n and time.time() < end:
            time.sleep(0.1)
        time.sleep(0.6)
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=30)
        self.assertEqual(p.returncode, 1, out)
        self.assertIn("send_goal: cancelled", out)
        end = time.time() + 10
        while not self.cancelled and time.time() < end:
            time.sleep(0.1)
        self.assertTrue(self.cancelled, "the server never saw the cancel")

    def test_4_no_server(self):
        p = subprocess.run(["/usr/bin/python3", SEND_GOAL, "--route", self.path, "--wait", "1", "--action", "nobody"],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 3, p.stdout + p.stderr)
        self.assertIn("no action server nobody", p.stderr)


if __name__ == "__main__":
    rostest.rosrun("vs_nav_common", "route_client", RouteClient)
