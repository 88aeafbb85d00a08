#!/usr/bin/python3
"""vs_nav's six nodelets loaded, run and unloaded 50 times in one manager (wall clock, no
simulator): every unload stops and joins the nodelet's threads, so that after the last one
the manager has no more threads than after the first, is idle (no CPU: an unload that left
a thread spinning is what orphaned a benchmark's manager at 100 % of a core), and has not
grown by more than a bound in memory. Between a load and its unload good inputs flow (a
camera with its poster, a stereo pair, scans, odometry), so each nodelet's threads and
callbacks are running when it is unloaded."""
import math
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from vs_nav_msgs.msg import Detection, ObstacleArray

from nodelet_manager import NODELETS, Manager
from good_inputs import Feeder, good_messages

CYCLES = 50
RUN = 0.3                # s between a load and its unload
IDLE_WINDOW = 3.0        # s the manager is watched once everything is unloaded
MAX_IDLE_CPU = 0.25      # of one core over IDLE_WINDOW (a spinning thread is 1.0)
# MB from the first cycle to the last. The allocator's per-thread arenas make the RSS wander
# (seen: +38, +77, +81 MB over 50 cycles, up and down: 158 193 188 182 235 every 10th): a
# leak of 3 MB a cycle (the detector's reference twice over) fails this, a smaller one is
# not told from that noise here
MAX_RSS_GROWTH = 150.0


class NodeletCycles(unittest.TestCase):
    def test_load_run_unload_50_times(self):
        rospy.init_node("test_nodelet_cycles")
        counts = {"/obstacles": 0, "/laser_odom": 0, "/vo/odom": 0, "/detection": 0, "/cmd_vel": 0}
        kinds = {"/obstacles": ObstacleArray, "/laser_odom": Odometry, "/vo/odom": Odometry,
                 "/detection": Detection, "/cmd_vel": Twist}
        for topic, kind in kinds.items():
            rospy.Subscriber(topic, kind, lambda m, t=topic: counts.__setitem__(t, counts[t] + 1))
        manager = Manager()
        self.assertEqual(manager.loaded(), [], "nodelets left loaded before the cycles")
        feeder = Feeder(good_messages())
        threads_loaded = []
        threads_unloaded = []
        rss = []
        start = time.time()
        for k in range(CYCLES):
            manager.load_all()
            self.assertEqual(manager.loaded(), sorted(n for n, _, _ in NODELETS), "cycle %d" % k)
            threads_loaded.append(manager.threads())
            rospy.sleep(RUN)
            manager.unload_all()
            self.assertEqual(manager.loaded(), [], "cycle %d: still loaded" % k)
            threads_unloaded.append(manager.threads())
            rss.append(manager.rss_mb())
            self.assertTrue(manager.alive(), "cycle %d: the manager died" % k)
        feeder.stop = True
        feeder.thread.join(2.0)
        wall = time.time() - start
        # unloaded: idle
        rospy.sleep(0.5)
        cpu0, t0 = manager.cpu_seconds(), time.time()
        time.sleep(IDLE_WINDOW)
        idle = (manager.cpu_seconds() - cpu0) / (time.time() - t0)
        print("nodelet cycles: %d in %.1f s; threads loaded %d-%d, unloaded after the first %d, after the last %d;"
              " RSS %.0f MB after the first, %.0f MB after the last (every 10th: %s); idle CPU %.1f %% of a core; outputs %s" % (
                  CYCLES, wall, min(threads_loaded), max(threads_loaded), threads_unloaded[0], threads_unloaded[-1],
                  rss[0], rss[-1], " ".join("%.0f" % x for x in rss[::10]), 100 * idle, counts))
        # a thread may still be ending just after an unload (a join elsewhere): the count after
        # the last cycle, once settled, is the one that must not have grown
        settled = manager.threads()
        self.assertLessEqual(settled, threads_unloaded[0], "threads left behind by unloads: %s, now %d" % (
            threads_unloaded, settled))
        self.assertGreater(min(threads_loaded), threads_unloaded[0], "loading started no thread: not measured")
        self.assertLess(idle, MAX_IDLE_CPU, "the manager is busy with nothing loaded")
        self.assertLess(rss[-1] - rss[0], MAX_RSS_GROWTH, "memory grows with every cycle: %s" % rss[::10])
        for topic, n in counts.items():
            self.assertGreater(n, 0, "%s never came: the nodelets did not run between load and unload" % topic)
        self.assertTrue(all(math.isfinite(x) for x in rss))


if __name__ == "__main__":
    rostest.rosrun("vs_nav_sim", "nodelet_cycles", NodeletCycles)
