#!/usr/bin/python3
"""The monitor's bookkeeping (vs_nav_sim.monitor) through its callbacks, with stand-in messages
and no master: the poster's losses, recoveries and re-detections, the estimate scored against
a re-detection on the same frame, the time the poster was not tracked, the odometry placed at
the world's start, nothing counted after the navigator is done."""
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


def target(t, status, corners=(0.0,) * 8, reason=""):
    return NS(header=NS(stamp=Stamp(t)), status=status, corners=list(corners), reason=reason, size_source="given",
              poster_size=[0.558, 0.735])


def detection(t, found=True, corners=(0.0,) * 8):
    return NS(header=NS(stamp=Stamp(t)), found=found, corners=list(corners), ms_total=60.0, inliers=12, matches=30)


def state(t, behaviour):
    return NS(header=NS(stamp=Stamp(t)), behaviour=behaviour, failure="", cmd=NS(linear=NS(x=0.0), angular=NS(z=0.0)),
              lambda_=0.0, image_latency=0.02, missing="", request_detection=False, last_transition="",
              last_transition_time=0.0, model_free=False, controller="IJP", positioning_step=0, goal_check="",
              emergency_stop=False, goal_pose=NS(x=0.0, y=0.0, theta=0.0), goal_pose_known=False, feature_error=0.0)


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


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("vs_nav_sim", "monitor", MonitorBookkeeping)
