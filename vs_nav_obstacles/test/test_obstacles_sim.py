#!/usr/bin/python3
"""LaserObstacles on simulated scans of one box: one obstacle, its spline on the box."""
import math
import unittest

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
import rostest
from visualization_msgs.msg import MarkerArray
from vs_nav_msgs.msg import ObstacleArray

# the box of test/worlds/box_ahead.yaml (map = base_link: the robot stays at the start)
CX, CY, SX, SY, YAW = 2.0, 0.1, 0.5, 0.6, math.radians(20)


def box_distance(x, y):
    """Distance from (x, y) to the box's boundary."""
    c, s = math.cos(-YAW), math.sin(-YAW)
    lx, ly = c * (x - CX) - s * (y - CY), s * (x - CX) + c * (y - CY)
    qx, qy = abs(lx) - SX / 2, abs(ly) - SY / 2
    outside = math.hypot(max(qx, 0.0), max(qy, 0.0))
    return outside if outside > 0 else -max(qx, qy)


class ObstaclesInSim(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_obstacles_sim")

    def test_one_obstacle_on_the_box(self):
        msgs = []
        markers = []
        rospy.Subscriber("/obstacles", ObstacleArray, msgs.append)
        rospy.Subscriber("/obstacles/markers", MarkerArray, markers.append)
        t_end = rospy.get_time() + 90.0
        while len(msgs) < 30 and not rospy.is_shutdown():
            if rospy.get_time() > t_end:
                break
            rospy.sleep(0.1)
        self.assertGreaterEqual(len(msgs), 30, "fewer than 30 /obstacles messages")
        worst = 0.0
        for m in msgs[2:]:
            self.assertEqual(m.status, "ok")
            self.assertEqual(m.header.frame_id, "base_link")
            self.assertEqual(len(m.obstacles), 1, "expected exactly one obstacle, got %d" % len(m.obstacles))
            o = m.obstacles[0]
            self.assertGreaterEqual(len(o.curve), 2)
            for p in o.curve:
                worst = max(worst, box_distance(p.x, p.y))
            # the closest point is on the box's near corner side, about 1.6 m away
            self.assertAlmostEqual(o.distance, math.hypot(o.closest.x, o.closest.y), places=6)
            self.assertLess(o.distance, 1.9)
            self.assertGreater(o.distance, 1.4)
        rospy.loginfo("worst spline-to-box distance %.4f m over %d scans", worst, len(msgs) - 2)
        self.assertLess(worst, 0.03)
        self.assertTrue(markers, "no markers")
        self.assertEqual(markers[-1].markers[0].action, 3)  # DELETEALL first

    def test_a_laser_without_tf_gives_no_obstacles_and_says_why(self):
        msgs, diagnostics = [], {}
        rospy.Subscriber("/no_tf/obstacles", ObstacleArray, msgs.append)
        rospy.Subscriber("/diagnostics", DiagnosticArray, lambda m: diagnostics.update({s.name: s for s in m.status}))
        t_end = rospy.get_time() + 60.0
        state = None
        while rospy.get_time() < t_end and not rospy.is_shutdown():
            state = diagnostics.get("laser_obstacles_no_tf: state")
            if len(msgs) >= 5 and state is not None and state.level == DiagnosticStatus.ERROR:
                break
            rospy.sleep(0.1)
        self.assertGreaterEqual(len(msgs), 5, "the nodelet without tf published nothing")
        for m in msgs:
            self.assertEqual(len(m.obstacles), 0)
            self.assertIn("no_such_base", m.status)
        self.assertIsNotNone(state, "no /diagnostics of laser_obstacles_no_tf")
        self.assertEqual(state.level, DiagnosticStatus.ERROR, state.message)
        self.assertIn("no obstacles", state.message)


if __name__ == "__main__":
    rostest.rosrun("vs_nav_obstacles", "obstacles_in_sim", ObstaclesInSim)
