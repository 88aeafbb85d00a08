#!/usr/bin/python3
"""The navigator respawned mid-goal (wall clock, no simulator): what a `nodelet load` that
dies and is respawned by roslaunch does to the manager, an unload and a load of the same
nodelet. The goal being driven must end ABORTED with the reason, the last command a
standstill; the new navigator must take a new goal and drive it."""
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Twist
from vs_nav_msgs.msg import GoalReference, NavigateToReferenceAction, NavigateToReferenceFeedback, NavigateToReferenceGoal

from good_inputs import REGION, Feeder, good_messages
from nodelet_manager import NODELETS, Manager

NAVIGATOR = next(n for n in NODELETS if n[0] == "navigator")


class NavigatorRespawn(unittest.TestCase):
    def setUp(self):
        rospy.init_node("test_navigator_respawn")
        self.cmds = []
        self.feedback = []
        rospy.Subscriber("/cmd_vel", Twist, lambda m: self.cmds.append((rospy.get_time(), m)))
        self.manager = Manager()
        self.assertEqual(self.manager.loaded(), [], "nodelets left loaded by the tests before")
        rospy.set_param("/navigator/wait_for_goal", True)  # a robot's: idle until a goal comes
        self.manager.load_all()
        self.goods = good_messages()
        # the tracked poster the feeder gives the navigator is its current goal's
        rospy.Subscriber("/landmark/goal", GoalReference,
                         lambda m: setattr(self.goods["target"], "goal_id", m.goal_id))
        self.feeder = Feeder(self.goods)

    def tearDown(self):
        self.feeder.stop = True
        self.manager.unload_all()

    def drive(self, what):
        """A goal (the reference photograph, its region) sent and driven: ACTIVE, past waiting
        for the detector, commanding forward motion."""
        client = actionlib.SimpleActionClient("/navigate_to_reference", NavigateToReferenceAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(20)), "%s: no action server" % what)
        feedback = []
        goal = NavigateToReferenceGoal(reference=self.goods["image"], region=REGION)
        since = rospy.get_time()
        client.send_goal(goal, feedback_cb=lambda f: feedback.append(f))
        end = rospy.get_time() + 20
        while rospy.get_time() < end and not any(c.linear.x > 0 for t, c in self.cmds if t > since):
            rospy.sleep(0.1)
        self.assertEqual(client.get_state(), GoalStatus.ACTIVE, "%s: %s" % (what, client.get_goal_status_text()))
        self.assertTrue(any(c.linear.x > 0 for t, c in self.cmds if t > since), "%s: the navigator does not drive (%s)"
                        % (what, feedback[-1].behaviour if feedback else "no feedback"))
        self.assertTrue(all(isinstance(f, NavigateToReferenceFeedback) for f in feedback))
        return client

    def test_a_goal_ends_aborted_when_its_navigator_goes_and_a_new_one_takes_the_next(self):
        first = self.drive("the first goal")
        # the loader's death and respawn: the nodelet unloaded, then loaded again
        name, kind, remaps = NAVIGATOR
        since = rospy.get_time()
        self.manager.unload(name)
        self.assertTrue(first.wait_for_result(rospy.Duration(5)), "the goal never ended")
        self.assertEqual(first.get_state(), GoalStatus.ABORTED, first.get_goal_status_text())
        self.assertIn("unloaded", first.get_goal_status_text())
        result = first.get_result()
        self.assertIsNotNone(result)
        self.assertEqual(result.outcome, result.FAILED)
        rospy.sleep(0.5)
        after = [c for t, c in self.cmds if t > since]
        self.assertTrue(after, "no last command")
        self.assertEqual((after[-1].linear.x, after[-1].angular.z), (0.0, 0.0), "the last command moves")
        self.manager.load(name, kind, remaps)
        second = self.drive("the goal after the respawn")
        second.cancel_goal()
        self.assertTrue(second.wait_for_result(rospy.Duration(5)))
        self.assertEqual(second.get_state(), GoalStatus.PREEMPTED)


if __name__ == "__main__":
    rostest.rosrun("vs_nav_sim", "navigator_respawn", NavigatorRespawn)
