#!/usr/bin/python3
"""The navigator's goal action (NavigateToReference) against the simulator: idle means no
cmd_vel at all; refused references fail with their reason and move nothing; a cancel stops
the robot within 0.2 s (PREEMPTED) and silence follows; a new goal preempts the running one;
then the user's path: the robot stands at a place, capture_reference (headless, --region)
writes the reference, the robot is moved away, the captured folder is sent as a goal and the
place is reached (within 5 cm and 2 deg by the truth).

Private parameter: reference (a folder: reference.png + reference.yaml with its region)."""
import math
import os
import subprocess
import tempfile
import threading
import unittest

import actionlib
import numpy as np
import rospy
import rostest
import yaml
from actionlib_msgs.msg import GoalStatus
from cv_bridge import CvBridge
from geometry_msgs.msg import Pose2D, Twist
from nav_msgs.msg import Odometry
from vs_nav_common import reference
from vs_nav_msgs.srv import RenderCamera, SetRobotPose
from vs_nav_msgs.msg import NavigateToReferenceAction, NavigateToReferenceGoal, NavigateToReferenceResult

R = NavigateToReferenceResult


class GoalAction(unittest.TestCase):
    def setUp(self):
        rospy.init_node("test_goal_action")
        self.lock = threading.Lock()
        self.cmds = []  # (sim time, Twist)
        rospy.Subscriber("/cmd_vel", Twist, self.on_cmd, queue_size=100)
        self.truth = None
        rospy.Subscriber("/ground_truth/odom", Odometry, self.on_truth, queue_size=5)
        self.image, self.region, _ = reference.load(rospy.get_param("~reference"))

    def on_truth(self, m):
        q = m.pose.pose.orientation
        self.truth = (m.pose.pose.position.x, m.pose.pose.position.y, 2 * math.atan2(q.z, q.w))

    def on_cmd(self, m):
        with self.lock:
            self.cmds.append((rospy.get_time(), m))

    def goal(self, image=None, region=None):
        g = NavigateToReferenceGoal()
        g.reference = CvBridge().cv2_to_imgmsg(self.image if image is None else image, "bgr8")
        g.region = self.region if region is None else region
        return g

    def wait(self, s):
        t = rospy.get_time()
        while not rospy.is_shutdown() and rospy.get_time() - t < s:
            rospy.sleep(0.05)

    def commands(self, since=-1.0):
        """The commands received at `since` or later (sim time: one /clock tick can hold both
        a request and its answer)."""
        with self.lock:
            return [(t, m) for t, m in self.cmds if t >= since]

    def wait_driving(self, timeout=60.0):
        t = rospy.get_time()
        while rospy.get_time() - t < timeout:
            if any(abs(m.linear.x) > 0.05 for _, m in self.commands(t)):
                return True
            rospy.sleep(0.05)
        return False

    def test_goal_action(self):
        a = actionlib.SimpleActionClient("navigate_to_reference", NavigateToReferenceAction)
        self.assertTrue(a.wait_for_server(rospy.Duration(60)), "no action server navigate_to_reference")
        # no goal: not one command for 5 s
        self.wait(5.0)
        self.assertEqual(len(self.commands()), 0, "cmd_vel published without a goal")

        # refused references: FAILED with the reason, and still not one command
        a.send_goal(self.goal(region=[1.0, 2.0, 3.0]))
        self.assertTrue(a.wait_for_result(rospy.Duration(10)))
        r = a.get_result()
        self.assertEqual(r.outcome, R.FAILED)
        self.assertIn("region", r.reason)
        featureless = np.full((480, 640, 3), 128, np.uint8)
        a.send_goal(self.goal(image=featureless, region=[]))
        self.assertTrue(a.wait_for_result(rospy.Duration(30)))
        r = a.get_result()
        self.assertEqual(a.get_state(), GoalStatus.ABORTED)
        self.assertEqual(r.outcome, R.FAILED)
        self.assertIn("SIFT features", r.reason)
        self.assertEqual(len(self.commands()), 0, "a refused goal moved the robot")

        # the real reference: it drives; a cancel stops it within 0.2 s, then silence
        a.send_goal(self.goal())
        self.assertTrue(self.wait_driving(), "the goal never drove the robot")
        self.wait(2.0)
        t_cancel = rospy.get_time()
        a.cancel_goal()
        self.assertTrue(a.wait_for_result(rospy.Duration(10)))
        self.assertEqual(a.get_result().outcome, R.PREEMPTED)
        self.wait(3.0)
        after = self.commands(t_cancel)
        zeros = [t for t, m in after if m.linear.x == 0.0 and m.angular.z == 0.0]
        around = [("%+.3f" % (t - t_cancel), round(m.linear.x, 3), round(m.angular.z, 3))
                  for t, m in self.commands(t_cancel - 0.5)][:20]
        self.assertTrue(zeros, "no zero command after the cancel; commands from 0.5 s before it: %s" % around)
        self.assertLessEqual(zeros[0] - t_cancel, 0.2, "the stop came %.3f s after the cancel" % (zeros[0] - t_cancel))
        moving = [t for t, m in after if t < zeros[0] and abs(m.linear.x) > 0.0]
        late = [t for t, _ in after if t > zeros[0] + 0.1]
        self.assertEqual(late, [], "commands after the stop: %d" % len(late))
        rospy.loginfo("cancel: zero command %.3f s after it (%d moving commands between)", zeros[0] - t_cancel,
                      len(moving))

        # a second goal preempts the first
        b = actionlib.SimpleActionClient("navigate_to_reference", NavigateToReferenceAction)
        self.assertTrue(b.wait_for_server(rospy.Duration(10)))
        a.send_goal(self.goal())
        self.assertTrue(self.wait_driving(), "the goal never drove the robot")
        b.send_goal(self.goal())
        self.assertTrue(a.wait_for_result(rospy.Duration(10)))
        self.assertEqual(a.get_state(), GoalStatus.PREEMPTED)
        self.assertTrue(self.wait_driving(), "the second goal never drove the robot")
        # (the client hears ACTIVE with the server's next status, up to 0.2 s later)
        end = rospy.get_time() + 2.0
        while b.get_state() != GoalStatus.ACTIVE and rospy.get_time() < end:
            rospy.sleep(0.05)
        self.assertEqual(b.get_state(), GoalStatus.ACTIVE)
        b.cancel_goal()
        self.assertTrue(b.wait_for_result(rospy.Duration(10)))
        self.assertEqual(b.get_result().outcome, R.PREEMPTED)

        # capture a reference where the robot stands, move it away, send the capture: reached
        place = (4.2, 0.3, 0.1)
        rospy.wait_for_service("/simulator/set_pose", 10)
        set_pose = rospy.ServiceProxy("/simulator/set_pose", SetRobotPose)
        self.assertTrue(set_pose(Pose2D(*place)).success)
        self.wait(1.0)
        # the poster's corners as the user would click them (the simulator knows them)
        seen = rospy.ServiceProxy("/simulator/render_camera", RenderCamera)(Pose2D(*place))
        self.assertTrue(seen.success and len(seen.poster_corners) >= 8, "the poster is not in view from the place")
        region = ",".join("%.2f" % v for v in seen.poster_corners[:8])
        out = tempfile.mkdtemp()
        p = subprocess.run(["rosrun", "vs_nav_perception", "capture_reference", "--out", out, "--region", region,
                            "--size", "0.558,0.735"], capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 0, "capture_reference failed:\n%s%s" % (p.stdout, p.stderr))
        doc = yaml.safe_load(open(os.path.join(out, "reference.yaml")))
        self.assertEqual(len(doc["region"]), 8)
        self.assertGreater(doc["K"][0], 0)
        self.assertEqual(doc["poster_size"], [0.558, 0.735])
        # 1 m away, past the box, the poster in view (the long drive round the box is the
        # scenario tests')
        self.assertTrue(set_pose(Pose2D(3.3, 0.9, -0.35)).success)
        self.wait(1.0)
        # the captured folder as send_goal reads it (send_goal itself is robot_bringup's client)
        image, corners, size = reference.load(out)
        g = self.goal(image=image, region=corners)
        g.poster_size = size
        a.send_goal(g)
        self.assertTrue(a.wait_for_result(rospy.Duration(200)), "the captured goal did not end")
        r = a.get_result()
        self.assertEqual(r.outcome, R.GOAL_REACHED, r.reason)
        self.wait(0.5)
        x, y, th = self.truth
        err = math.hypot(x - place[0], y - place[1])
        dth = abs(math.degrees(math.atan2(math.sin(th - place[2]), math.cos(th - place[2]))))
        rospy.loginfo("captured place reached: %.3f m, %.2f deg by the truth (%s)", err, dth, r.reason)
        self.assertLess(err, 0.05)
        self.assertLess(dth, 2.0)


if __name__ == "__main__":
    rostest.rosrun("vs_nav_sim", "goal_action", GoalAction)
