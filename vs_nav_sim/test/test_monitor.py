#!/usr/bin/python3
"""The monitor's bookkeeping (vs_nav_sim.monitor) through its callbacks, with stand-in messages
and no master: the poster's losses, recoveries and re-detections, the estimate scored against
a re-detection on the same frame, the time the poster was not tracked, the odometry placed at
the world's start, nothing counted after the navigator is done; a route run's bookkeeping
(RouteBookkeeping): the waypoint changes and hand-overs, an intermediate stop waypoint's
GOAL_REACHED not ending the run, a new waypoint's reference no loss, the action's result, an
earlier goal's FAILED (repeated by the idle navigator before the route begins) not its end."""
import math
import os
import sys
import unittest
from types import SimpleNamespace as NS

PKG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, os.path.join(PKG, "src"))
from vs_nav_msgs.msg import Target  # noqa: E402
from vs_nav_sim.monitor import Monitor  # noqa: E402

TRACKING, ESTIMATED, LOST = Target.TRACKING, Target.ESTIMATED, Target.LOST
WORLD = os.path.join(PKG, "worlds", "thesis_experiment.yaml")


class Stamp:
    def __init__(self, t):
        self.t = t

    def to_sec(self):
        return self.t

    def to_nsec(self):
        return int(round(self.t * 1e9))


def target(t, status, corners=(0.0,) * 8, reason="", goal_id=1):
    return NS(header=NS(stamp=Stamp(t)), status=status, corners=list(corners), reason=reason, size_source="given",
              poster_size=[0.558, 0.735], goal_id=goal_id)


def detection(t, found=True, corners=(0.0,) * 8, goal_id=1):
    return NS(header=NS(stamp=Stamp(t)), found=found, corners=list(corners), ms_total=60.0, inliers=12, matches=30,
              goal_id=goal_id)


def state(t, behaviour, waypoint=-1, waypoints=0, transition=""):
    return NS(header=NS(stamp=Stamp(t)), behaviour=behaviour, failure="", cmd=NS(linear=NS(x=0.0), angular=NS(z=0.0)),
              lambda_=0.0, image_latency=0.02, missing="", request_detection=False, last_transition=transition,
              last_transition_time=t, model_free=False, controller="IJP", positioning_step=0, goal_check="",
              emergency_stop=False, goal_pose=NS(x=0.0, y=0.0, theta=0.0), goal_pose_known=False, feature_error=0.0,
              route_waypoint=waypoint, route_waypoints=waypoints)


def truth(t, x, y, yaw=0.0):
    q = NS(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))
    return NS(header=NS(stamp=Stamp(t)), pose=NS(pose=NS(position=NS(x=x, y=y), orientation=q)))


class MonitorBookkeeping(unittest.TestCase):
    def setUp(self):
        self.m = Monitor(WORLD, (5.0, 0.0, 0.0), 180.0)
        self.m.on_detection(detection(1.0))  # the first detection
        self.m.on_target(target(1.0, TRACKING))

    def kinds(self):
        return [e[1] for e in self.m.record.events]

    def test_a_loss_estimated_redetected_and_recovered(self):
        m = self.m
        estimate = [100.0, 100.0, 200.0, 100.0, 200.0, 200.0, 100.0, 200.0]
        m.on_target(target(2.0, ESTIMATED, reason="out of view"))
        m.on_detection(detection(2.02, corners=[v + 3.0 for v in estimate]))  # within 0.05 s of the loss: not again
        m.on_target(target(3.0, ESTIMATED, corners=estimate))
        # on the same frame: 3 px right, 4 px down at every corner -> 5 px
        m.on_detection(detection(3.0, corners=[v + (3.0 if i % 2 == 0 else 4.0) for i, v in enumerate(estimate)]))
        m.on_detection(detection(3.5))  # a second detection of the same loss: not counted again
        m.on_target(target(4.0, TRACKING))
        rec = m.record
        self.assertEqual((rec.target_losses, rec.re_detections, rec.recoveries), (1, 1, 1))
        self.assertEqual(len(rec.recovery_errors), 1)
        self.assertAlmostEqual(rec.recovery_errors[0], 5.0)
        self.assertEqual(self.kinds(), ["detected", "poster size", "poster lost", "re-detected", "poster re-acquired"])
        self.assertEqual(rec.events[2][2], "poster lost (out of view), estimated from the motion")
        self.assertEqual(rec.events[4][2], "poster re-acquired after 2.0 s")
        self.assertAlmostEqual(rec.untracked_time, 2.0)  # 2.0 to 4.0 s
        self.assertEqual(len(rec.detections_untracked), 3)  # the three while not tracked
        r = m.result(0.0)
        self.assertEqual((r["target_losses"], r["recoveries"], r["re_detections"], r["estimated_losses"]), (1, 1, 1, 1))

    def test_a_loss_never_recovered(self):
        m = self.m
        m.on_target(target(2.0, LOST))
        m.on_target(target(3.0, ESTIMATED))  # still lost, only the estimate came back
        self.assertEqual((m.record.target_losses, m.record.recoveries), (1, 0))
        self.assertEqual(m.record.events[-1][2], "poster lost (not tracked)")

    def test_nothing_counts_after_the_navigator_is_done(self):
        m = self.m
        m.on_state(state(1.5, "GOAL_DRIVEN"))
        m.on_state(state(2.0, "GOAL_REACHED"))
        m.on_target(target(3.0, LOST))
        m.on_target(target(4.0, TRACKING))
        self.assertEqual(m.record.done_at, 2.0)
        self.assertEqual((m.record.target_losses, m.record.recoveries, m.record.untracked_time), (0, 0, 0.0))

    def test_the_odometry_is_placed_at_the_worlds_start(self):
        m = self.m
        m.start = (1.0, 2.0, math.pi / 2)  # the world's robot.start, yaw in rad
        q = NS(x=0.0, y=0.0, z=math.sin(math.pi / 4), w=math.cos(math.pi / 4))  # 90 deg
        m.on_odom(NS(header=NS(stamp=Stamp(1.0)), pose=NS(pose=NS(position=NS(x=1.0, y=0.0), orientation=q))))
        t, x, y, th = m.record.est[-1]
        self.assertAlmostEqual(x, 1.0)
        self.assertAlmostEqual(y, 3.0)
        self.assertAlmostEqual(abs(th), math.pi)


ROUTE = [{"pose": [2.0, 0.0, 0.0], "mode": "stop", "switch_distance": 0.0},
         {"pose": [3.0, 0.0, 0.0], "mode": "pass", "switch_distance": 0.5},
         {"pose": [5.0, 0.0, 0.0], "mode": "stop", "switch_distance": 0.0}]


class RouteBookkeeping(unittest.TestCase):
    def drive(self, m):
        """The robot along y = 0 at 0.5 m/s from t = 1 (x = 0), a 3-waypoint route: waypoint 0
        at 5 s (x = 2, GOAL_REACHED there for a cycle), handed over at 6; the pass waypoint 1
        handed over at 7.5 (x = 2.75); the end at x = 5 (t = 12.5), GOAL_REACHED at 13."""
        for k in range(0, 651):
            t = 1.0 + k / 50
            x = min(2.0, 0.5 * (t - 1.0)) if t < 6.0 else min(5.0, 2.0 + 0.5 * (t - 6.0))
            m.on_gt(truth(t, x, 0.0))
        m.on_state(state(1.0, "OBJECT_RECOGNITION"))  # before the route: -1
        m.on_state(state(1.5, "GOAL_DRIVEN", 0, 3))
        m.on_detection(detection(1.6))                  # waypoint 0's poster (goal 1)
        m.on_target(target(1.6, TRACKING))
        m.on_state(state(5.0, "GOAL_REACHED", 0, 3))   # an intermediate stop: not the end
        m.on_state(state(6.0, "ODOMETRIC_LEG", 1, 3, "GOAL_REACHED -> ODOMETRIC_LEG: waypoint 1"))
        m.on_target(target(6.1, LOST, goal_id=2))       # the next reference: not a loss
        m.on_detection(detection(6.5, goal_id=2))
        m.on_target(target(6.5, TRACKING, goal_id=2))
        m.on_target(target(7.0, ESTIMATED, goal_id=2))  # lost on leg 1
        m.on_target(target(7.2, TRACKING, goal_id=2))
        m.on_state(state(7.5, "ODOMETRIC_LEG", 2, 3, "GOAL_DRIVEN -> ODOMETRIC_LEG: waypoint 2"))
        m.on_state(state(9.0, "SEARCH", 2, 3, "ODOMETRIC_LEG -> SEARCH: leg ended"))
        m.on_detection(detection(10.0, goal_id=3))
        m.on_target(target(10.0, TRACKING, goal_id=3))
        m.on_state(state(10.1, "GOAL_DRIVEN", 2, 3, "SEARCH -> GOAL_DRIVEN: detected"))

    def test_a_route_run(self):
        m = Monitor(WORLD, (5.0, 0.0, 0.0), 180.0, route=ROUTE)
        self.drive(m)
        self.assertIsNone(m.record.done_at)  # waypoint 0's GOAL_REACHED was a hand-over
        m.on_state(state(13.0, "GOAL_REACHED", 2, 3))
        self.assertEqual(m.record.done_at, 13.0)
        rec = m.record
        self.assertEqual(rec.route_waypoints, [(1.0, -1), (1.5, 0), (6.0, 1), (7.5, 2)])
        self.assertEqual(rec.route_size, 3)
        self.assertEqual((rec.target_losses, rec.recoveries), (1, 1))  # the hand-over's LOST is none
        kinds = [(round(t, 2), k) for t, k, _ in rec.events if k in ("hand-over", "detected", "poster lost")]
        self.assertEqual(kinds, [(1.6, "detected"), (6.0, "hand-over"), (6.5, "detected"), (7.0, "poster lost"),
                                 (7.5, "hand-over"), (10.0, "detected")])
        r = m.result(1.0)
        self.assertTrue(r["success"], r["route_failure"])
        self.assertEqual(r["waypoints_reached"], 3)
        self.assertEqual(r["leg_losses"], [0, 1, 0])
        self.assertEqual(r["leg_searches"], [0, 0, 1])
        self.assertAlmostEqual(r["pass_position_errors"][0], 0.25)  # x = 2.75 at 7.5 s
        self.assertEqual([w["handover_t"] for w in r["route"]], [5.0, 6.5, 12.0])

    def test_the_routes_result_ends_the_run(self):
        m = Monitor(WORLD, (5.0, 0.0, 0.0), 180.0, route=ROUTE)
        self.drive(m)
        result = NS(outcome=1, reason="waypoint 2: poster not found", reached=2, failed_waypoint=2,
                    reached_at=[4.0, 6.0], leg_duration=[4.0, 2.0], losses=[0, 1], searches=[0, 0],
                    position_error=0.01, heading_error=0.01, duration=9.0)
        m.on_route_result(NS(result=result))
        self.assertEqual(m.record.done_at, 10.1)  # the last state's stamp
        self.assertEqual(m.record.route_result["outcome"], "FAILED")
        self.assertEqual(m.record.route_result["failed_waypoint"], 2)
        r = m.result(1.0)
        self.assertFalse(r["success"])
        self.assertEqual(r["waypoints_reached"], 2)
        self.assertIn("waypoint 2 (stop) not reached", r["route_failure"])

    def test_an_earlier_goals_failed_is_not_this_routes_end(self):
        # a monitor started on a running navigator (the soak's laps after a failed one): the idle
        # navigator repeats the earlier goal's FAILED, with no route (-1), until the route begins
        m = Monitor(WORLD, (5.0, 0.0, 0.0), 180.0, route=ROUTE)
        m.on_state(state(0.5, "FAILED", -1, 0))
        self.assertIsNone(m.record.done_at)
        self.drive(m)
        self.assertIsNone(m.record.done_at)
        m.on_state(state(13.0, "GOAL_REACHED", 2, 3))
        self.assertEqual(m.record.done_at, 13.0)
        self.assertTrue(m.result(1.0)["success"], m.result(1.0)["route_failure"])
        # FAILED during the route, and after it (the navigator back to -1), still end it
        for t, k in ((11.0, 2), (11.0, -1)):
            m = Monitor(WORLD, (5.0, 0.0, 0.0), 180.0, route=ROUTE)
            m.on_state(state(0.5, "FAILED", -1, 0))
            self.drive(m)
            m.on_state(state(t, "FAILED", k, 3 if k >= 0 else 0))
            self.assertEqual(m.record.done_at, 11.0, k)
        # a single goal: FAILED ends it whatever the route fields say
        m = Monitor(WORLD, (5.0, 0.0, 0.0), 180.0)
        m.on_state(state(0.5, "FAILED", -1, 0))
        self.assertEqual(m.record.done_at, 0.5)

    def test_a_single_goal_ignores_the_route_fields(self):
        m = Monitor(WORLD, (5.0, 0.0, 0.0), 180.0)
        m.on_state(state(1.0, "GOAL_DRIVEN", 0, 3))
        m.on_state(state(2.0, "GOAL_REACHED", 0, 3))
        self.assertEqual(m.record.done_at, 2.0)
        self.assertEqual(m.record.route_waypoints, [])
        self.assertNotIn("waypoints", m.result(0.0))


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("vs_nav_sim", "monitor", "__main__")  # every class of this file
