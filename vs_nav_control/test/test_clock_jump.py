#!/usr/bin/python3
"""The Navigator with use_sim_time and /clock jumping back 10 s (a bag looping): this test is
the clock (100 Hz) and every input (odometry, a tracked poster ahead, no obstacle, stamped by
that clock). Waits are on the wall clock: rospy's sleep refuses a clock going back."""
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import Image
from vs_nav_msgs.msg import (GoalReference, GoalReferenceStatus, NavigateToReferenceAction, NavigateToReferenceGoal,
                             NavigatorState, ObstacleArray, Target)

DESIRED = [(-0.2, -0.25), (0.2, -0.25), (0.2, 0.25), (-0.2, 0.25)]  # test_navigator_inputs.py's
NAMESPACES = ("goal", "launch_reference")


class World(threading.Thread):
    """The clock from 1000 s, and every navigator's inputs stamped by it; jump(s) sets it back."""

    def __init__(self):
        super().__init__(daemon=True)
        self.t = 1000.0
        self.back = 0.0
        self.goal_id = {ns: 0 for ns in NAMESPACES}
        self.clock = rospy.Publisher("/clock", Clock, queue_size=10)
        self.pubs = {ns: (rospy.Publisher("/%s/odom" % ns, Odometry, queue_size=5),
                          rospy.Publisher("/%s/target" % ns, Target, queue_size=5),
                          rospy.Publisher("/%s/obstacles" % ns, ObstacleArray, queue_size=5)) for ns in NAMESPACES}
        self.stop = False

    def jump(self, seconds):
        self.back = seconds

    def run(self):
        k = 0
        while not self.stop:
            if self.back:
                self.t -= self.back
                self.back = 0.0
            self.t += 0.01
            stamp = rospy.Time.from_sec(self.t)
            self.clock.publish(Clock(clock=stamp))
            if k % 5 == 0:  # 20 Hz
                for ns, (odom, target, obstacles) in self.pubs.items():
                    o = Odometry()
                    o.header.stamp, o.header.frame_id = stamp, "odom"
                    o.pose.pose.orientation.w = 1.0
                    odom.publish(o)
                    a = ObstacleArray(status="ok")
                    a.header.stamp, a.header.frame_id = stamp, "base_link"
                    obstacles.publish(a)
                    m = Target(status=Target.TRACKING, H_N=[0.5, 0, 0, 0, 0.5, 0, 0, 0, 1], G=[0.5, 0, 0, 0, 0.5, 0, 0, 0, 1],
                               corners_normalized=[c * 0.5 for xy in DESIRED for c in xy], corners=[300.0] * 8,
                               goal_id=self.goal_id[ns])
                    m.header.stamp, m.header.frame_id = stamp, "camera_optical"
                    target.publish(m)
            k += 1
            time.sleep(0.01)


def wall_wait(pred, timeout):
    end = time.time() + timeout
    while time.time() < end:
        if pred():
            return True
        time.sleep(0.05)
    return pred()


class ClockJump(unittest.TestCase):
    def test_a_goal_fails_saying_so_and_the_next_is_driven(self):
        rospy.init_node("test_clock_jump")
        world = World()
        world.start()
        cmds = {ns: [] for ns in NAMESPACES}
        for ns in NAMESPACES:
            rospy.Subscriber("/%s/cmd_vel" % ns, Twist, lambda m, ns=ns: cmds[ns].append((time.time(), m)))
        states = []
        rospy.Subscriber("/goal/navigator/state", NavigatorState, states.append)
        logs = []
        rospy.Subscriber("/rosout", Log, logs.append, queue_size=100)
        # the detector's part: every reference accepted, and the tracked poster is that goal's
        status = rospy.Publisher("/goal/landmark/goal_status", GoalReferenceStatus, queue_size=2, latch=True)

        def accept(m):
            world.goal_id["goal"] = m.goal_id
            status.publish(GoalReferenceStatus(goal_id=m.goal_id, accepted=True, features=100))
        rospy.Subscriber("/goal/landmark/goal", GoalReference, accept)

        def driving(ns, since):
            return any(c.linear.x > 0.05 for t, c in cmds[ns] if t > since)

        client = actionlib.SimpleActionClient("/goal/navigate_to_reference", NavigateToReferenceAction)
        self.assertTrue(wall_wait(lambda: client.wait_for_server(rospy.Duration(0.5)), 30), "no action server")
        goal = NavigateToReferenceGoal(reference=Image(height=480, width=640, encoding="mono8", step=640,
                                                       data=bytes(640 * 480)))
        client.send_goal(goal)
        t0 = time.time()
        self.assertTrue(wall_wait(lambda: driving("goal", t0), 20), "the goal is not driven")
        self.assertTrue(wall_wait(lambda: driving("launch_reference", t0), 20), "the launch's reference is not driven")
        # the bag loops: 10 s back
        world.jump(10.0)
        t1 = time.time()
        self.assertTrue(wall_wait(lambda: client.get_state() != GoalStatus.ACTIVE, 5), "the goal goes on")
        self.assertEqual(client.get_state(), GoalStatus.ABORTED)
        self.assertIn("clock jumped back", client.get_goal_status_text())
        time.sleep(0.5)
        after = [c for t, c in cmds["goal"] if t > t1]
        self.assertTrue(after and (after[-1].linear.x, after[-1].angular.z) == (0.0, 0.0), "the last command moves")
        self.assertTrue(any("clock jumped back" in m.msg and m.level >= Log.WARN for m in logs), "no warning said it")
        # nothing waits forever: the launch's reference drives on, a new goal is driven
        t2 = time.time()
        self.assertTrue(wall_wait(lambda: driving("launch_reference", t2), 10),
                        "the launch's reference does not drive after the jump")
        # actionlib's server recalls a goal stamped before its last one: the navigator gives it
        # new servers a second after the jump, and says so; a goal from then on is driven
        said = lambda: any("action servers restarted" in m.msg and m.name == "/goal/navigator" for m in logs)  # noqa: E731
        self.assertTrue(wall_wait(said, 10), "the navigator never said its action servers were new")
        time.sleep(0.5)  # the new servers' topics connected to this client
        client.send_goal(goal)
        t3 = time.time()
        self.assertTrue(wall_wait(lambda: driving("goal", t3), 20), "a goal after the jump is not driven (%s: %s; "
                        "the navigator: %s)" % (client.get_state(), client.get_goal_status_text(), states[-1:] and (
                            states[-1].behaviour, states[-1].missing, states[-1].controller)))
        self.assertEqual(client.get_state(), GoalStatus.ACTIVE)
        client.cancel_goal()
        world.stop = True


if __name__ == "__main__":
    rostest.rosrun("vs_nav_control", "clock_jump", ClockJump)
