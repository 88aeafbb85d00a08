#!/usr/bin/python3
"""The scoring of a run (vs_nav_sim.scoring, vs_nav_sim.geometry) on hand-made data with known
answers: final errors, the success rule, the footprint's clearance (a contact found or not at
known distances), path length, smoothness, latency, the stop after a fault, the whole result
document, the behaviour loop's measures, the posters in the camera's view."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))
from vs_nav_sim import geometry, scoring  # noqa: E402
from vs_nav_sim.world import Box, Cylinder, Poster, Robot, Wall, World  # noqa: E402


def room():
    """A 1 x 1 m box at (2, 0) (faces at x = 1.5 and 2.5, y = +-0.5), a cylinder r 0.3 at (4, 2),
    a wall along y = -2, the thesis poster at (6.44, 0, 0.9) facing -x; robot radius 0.25."""
    return World(name="room", robot=Robot(start=[0.0, 0.0, 0.0]),
                 walls=[Wall(start=[-1.0, -2.0], end=[7.0, -2.0])],
                 posters=[Poster(image="p.png", center=[6.44, 0.0, 0.9], yaw_deg=180, width=0.558, height=0.735)],
                 obstacles=[Box(center=[2.0, 0.0], size=[1.0, 1.0, 0.7]),
                            Cylinder(center=[4.0, 2.0], radius=0.3, height=1)])


def straight(x0, x1, y, t0=0.0, v=0.5, rate=50):
    """True poses driving along y from x0 to x1 at v m/s."""
    n = int(round(abs(x1 - x0) / v * rate))
    return [(t0 + k / rate, x0 + (x1 - x0) * k / n, y, 0.0) for k in range(n + 1)]


class Scoring(unittest.TestCase):
    def test_distances(self):
        rects, circles = geometry.shapes(room())
        self.assertEqual([r.name for r in rects], ["wall", "obstacle[0]"])
        self.assertEqual(circles[0].name, "obstacle[1]")
        self.assertAlmostEqual(geometry.distance(1.0, 0.0, rects, circles), 0.5)       # the box's face
        self.assertAlmostEqual(geometry.distance(2.0, 0.3, rects, circles), -0.2)      # inside: negative
        self.assertAlmostEqual(geometry.distance(3.0, 1.0, rects, circles), math.hypot(0.5, 0.5))  # its corner
        self.assertAlmostEqual(geometry.distance(4.0, 1.0, rects, circles), 0.7)       # the cylinder
        self.assertAlmostEqual(geometry.distance(0.0, -1.5, rects, circles), 0.45)     # the wall (0.1 thick)
        self.assertAlmostEqual(geometry.distance(0.0, -1.5, rects, circles, obstacles_only=True), math.hypot(1.5, 1.0))

    def test_obstacles_closer_than_the_gap_are_one(self):
        w = room()
        w.obstacles.append(Box(center=[2.0, 0.9], size=[1.0, 0.6, 0.7]))  # 0.1 m beside the first box
        rects, circles = geometry.shapes(w)
        groups = geometry.obstacle_groups(rects, circles, 0.5)
        self.assertEqual(sorted((len(r), len(c)) for r, c in groups), [(0, 1), (2, 0)])
        self.assertEqual(len(geometry.obstacle_groups(rects, circles, 0.05)), 3)

    def test_posters_in_view(self):
        posters = room().posters
        i, p, area = geometry.poster_in_view(posters, (5.0, 0.0, 0.0))
        self.assertEqual(i, 0)
        # 1.44 m away: 554 px/m * width / distance, the same for the height
        self.assertAlmostEqual(area, (554.0 * 0.558 / 1.44) * (554.0 * 0.735 / 1.44), delta=1.0)
        self.assertIsNone(geometry.poster_in_view(posters, (5.0, 0.0, math.pi)))    # facing away
        self.assertIsNone(geometry.poster_in_view(posters, (6.3, 0.0, 0.0)))        # too close to fit
        self.assertTrue(geometry.poster_findable(posters, (1.0, 1.0, math.pi)))
        self.assertFalse(geometry.poster_findable(posters, (6.3, 0.0, 0.0)))

    def test_final_errors_and_the_success_rule(self):
        gt = [(0.0, 0.0, 0.0, 0.0), (10.0, 4.95, 0.02, math.radians(3.0))]
        pos, head = scoring.final_errors(gt, (5.0, 0.0, 0.0))
        self.assertAlmostEqual(pos, math.hypot(0.05, 0.02))
        self.assertAlmostEqual(head, 3.0)
        _, head = scoring.final_errors([(0.0, 5.0, 0.0, math.radians(359.0))], (5.0, 0.0, math.radians(2.0)))
        self.assertAlmostEqual(head, 3.0)  # across +-180 deg
        self.assertTrue(all(math.isnan(v) for v in scoring.final_errors([], (5.0, 0.0, 0.0))))
        self.assertTrue(scoring.succeeded("GOAL_REACHED", False, 0.10, 5.0))
        self.assertFalse(scoring.succeeded("GOAL_REACHED", False, 0.1001, 1.0))
        self.assertFalse(scoring.succeeded("GOAL_REACHED", False, 0.05, 5.01))
        self.assertFalse(scoring.succeeded("GOAL_REACHED", True, 0.0, 0.0))
        self.assertFalse(scoring.succeeded("FAILED", False, 0.0, 0.0))

    def test_the_footprint_clears_or_touches_at_known_distances(self):
        rects, circles = geometry.shapes(room())
        # beside the box's face y = 0.5: 0.3 m from the centre clears the 0.25 m disc by 5 cm...
        c = scoring.clearance(straight(1.0, 3.0, 0.8), rects, circles, 0.25, 0.5)
        self.assertAlmostEqual(c["min_clearance"], 0.05)
        self.assertAlmostEqual(c["path_length"], 2.0)
        # ...at 0.2 m it overlaps by 5 cm: a contact by the truth
        touching = scoring.clearance(straight(1.0, 3.0, 0.7), rects, circles, 0.25, 0.5)
        self.assertAlmostEqual(touching["min_clearance"], -0.05)
        # within d0 = 0.5 of the box (walls excepted) from x = 1.1 to 2.9 (0.4 m beyond each corner): 90 % of 2 m
        self.assertAlmostEqual(c["time_within_d0_pct"], 90.0, delta=0.5)
        empty = scoring.clearance([], rects, circles, 0.25, 0.5)
        self.assertTrue(math.isnan(empty["min_clearance"]) and math.isnan(empty["time_within_d0_pct"]))

    def test_smoothness_and_latency(self):
        s = scoring.smoothness([0.1, 0.01, -0.1, -0.2, 0.0, 0.3, 0.3], [0.0, 0.4, 0.6, 0.6, 0.2])
        self.assertEqual(s["w_sign_changes"], 2)  # + -> - -> +; |w| <= 0.02 has no sign
        self.assertAlmostEqual(s["mean_abs_dw"], (0.09 + 0.11 + 0.1 + 0.2 + 0.3 + 0.0) / 6)
        self.assertEqual(s["lambda_switches"], 2)
        self.assertEqual(scoring.smoothness([], [])["mean_abs_dw"], 0.0)
        med, p95 = scoring.latency_ms([-1.0] + [k / 1000 for k in range(1, 21)])  # unknown ones left out
        self.assertEqual((med, p95), (11.0, 19.0))
        self.assertTrue(math.isnan(scoring.latency_ms([-1.0])[0]))

    def test_stop_after_a_fault(self):
        gt = straight(0.0, 2.0, 0.0) + [(4.0 + k / 50, 2.0, 0.0, 0.0) for k in range(1, 50)]  # stops at t = 4
        self.assertEqual(scoring.stop_after_fault([(3.0, "fault", "camera")], gt), 1.0)  # the last moving sample
        self.assertIsNone(scoring.stop_after_fault([(3.0, "fault refused", "camera")], gt))
        self.assertIsNone(scoring.stop_after_fault([(3.0, "fault", "camera")], straight(0.0, 2.0, 0.0)))  # never still
        self.assertEqual(scoring.stop_after_fault([(4.5, "fault", "laser")], gt), 0.0)  # already still
        self.assertIsNone(scoring.stop_after_fault([(5.0, "fault", "laser")], gt))  # no truth after it

    def test_thin_and_behaviour_at(self):
        kept = [p[0] for p in scoring.thin(straight(0.0, 1.0, 0.0, t0=100.0), 100.0)]  # 2 s at 50 Hz
        self.assertEqual(kept[0], 0.0)
        self.assertTrue(all(0.1 - 1e-9 <= b - a <= 0.12 + 1e-9 for a, b in zip(kept, kept[1:])), kept)
        self.assertEqual(scoring.thin([(100.123456, 1.234567, 0, 0)], 100.0), [[0.12, 1.2346, 0, 0]])
        states = [(1.0, "GOAL_DRIVEN"), (5.0, "COLLISION_AVOIDANCE")]
        self.assertEqual([scoring.behaviour_at(states, t) for t in (0.5, 1.0, 4.9, 9.0)],
                         ["OBJECT_RECOGNITION", "GOAL_DRIVEN", "GOAL_DRIVEN", "COLLISION_AVOIDANCE"])

    def run_record(self, end_x=5.0, behaviour="GOAL_REACHED"):
        gt = [(100.0 + t, x, y, th) for t, x, y, th in straight(0.0, end_x, 1.0)]
        done = gt[-1][0]
        states = [(100.0 + k / 10, "GOAL_DRIVEN", 0.5, 0.1 if k % 20 < 10 else -0.1, 0.0, 0.02)
                  for k in range(int(done - 100) * 10)]
        states.append((done, behaviour, 0.0, 0.0, 0.0, 0.02))
        return scoring.RunRecord(gt=gt, est=gt, states=states, behaviour=behaviour, failure="", done_at=done,
                                 events=[(101.0, "poster lost", "poster lost (x), estimated from the motion"),
                                         (100.5, "detected", "poster detected")],
                                 recovery_errors=[3.0, 1.0, 2.0])

    def test_the_result_of_a_run(self):
        r = scoring.score(self.run_record(), room(), (5.0, 1.0, 0.0), 100.0)
        self.assertTrue(r["success"])
        self.assertFalse(r["timeout"] or r["false_success"] or r["collision"])
        self.assertAlmostEqual(r["final_position_error"], 0.0)
        self.assertAlmostEqual(r["path_length"], 5.0)
        self.assertAlmostEqual(r["min_clearance"], 0.25)  # y = 1 passes 0.5 m from the box's face y = 0.5
        self.assertAlmostEqual(r["time"], 10.0)
        self.assertEqual(r["w_sign_changes"], 9)
        self.assertEqual(r["image_latency_median_ms"], 20.0)
        self.assertEqual(r["estimated_losses"], 1)
        self.assertEqual(r["recovery_error_median_px"], 2.0)
        self.assertEqual([e["t"] for e in r["events"]], [0.5, 1.0])  # in time order, from the beginning
        self.assertEqual(r["gt_path"][0], [0.0, 0.0, 1.0, 0.0, "GOAL_DRIVEN"])
        self.assertEqual({p[4] for p in r["gt_path"]}, {"GOAL_DRIVEN"})  # thinned: GOAL_REACHED's sample is not kept
        # 20 cm short of the goal while the navigator says reached: a false success
        r = scoring.score(self.run_record(end_x=4.8), room(), (5.0, 1.0, 0.0), 100.0)
        self.assertFalse(r["success"])
        self.assertTrue(r["false_success"])
        self.assertAlmostEqual(r["final_position_error"], 0.2)

    def test_a_run_the_navigator_never_joined_and_a_timeout(self):
        r = scoring.score(scoring.RunRecord(), room(), (5.0, 0.0, 0.0), 100.0)
        self.assertEqual(r["behaviour"], "NO_NAVIGATOR")
        self.assertEqual(r["failure"], "the navigator never published its state")
        self.assertFalse(r["timeout"] or r["success"])
        self.assertTrue(math.isnan(r["final_position_error"]))
        rec = self.run_record()
        rec.done_at, rec.behaviour = None, "GOAL_DRIVEN"
        r = scoring.score(rec, room(), (5.0, 1.0, 0.0), 100.0)
        self.assertTrue(r["timeout"])
        self.assertAlmostEqual(r["time"], rec.states[-1][0] - 100.0)

    def test_a_failed_search_with_a_poster_in_reach_is_said(self):
        rec = scoring.RunRecord(gt=[(0.0, 1.0, 1.0, math.pi)], behaviour="FAILED",
                                failure="poster not found after turning")
        self.assertTrue(scoring.score(rec, room(), (5.0, 0.0, 0.0), 0.0)["not_found_but_visible"])
        rec.gt = [(0.0, 6.3, 0.0, 0.0)]
        self.assertFalse(scoring.score(rec, room(), (5.0, 0.0, 0.0), 0.0)["not_found_but_visible"])

    def test_the_behaviour_loop(self):
        w = room()
        w.obstacles.append(Box(center=[2.0, 0.9], size=[1.0, 0.6, 0.7]))  # a bay with the first box: one obstacle
        episodes = [{"t": t, "kind": "transition", "text": "GOAL_DRIVEN -> COLLISION_AVOIDANCE: predicted"}
                    for t in (1.0, 2.0, 3.0, 4.0)]
        r = {"goal": [5.0, 0.0, 0.0], "time": 20.0, "gt_path": [[t, 1.0, 0.2 * t, 0.0, "x"] for t in range(6)],
             "events": episodes + [
                 {"t": 4.5, "kind": "transition", "text": "COLLISION_AVOIDANCE -> GOAL_DRIVEN: clear"},
                 {"t": 5.0, "kind": "model-free", "text": "inside"}]}
        scoring.loop_measures(r, w)
        self.assertEqual((r["avoidance_episodes"], r["max_episodes_one_obstacle"]), (4, 4))
        self.assertTrue(r["livelock"])  # more than 3 of one obstacle
        self.assertEqual(r["model_free_steps"], 1)
        self.assertAlmostEqual(r["time_per_metre"], 20.0 / 4.0)  # 4 m from the first pose to the goal
        r["events"] = episodes[:3]
        self.assertFalse(scoring.loop_measures(r, w)["livelock"])
        r["gt_path"] = []
        self.assertTrue(math.isnan(scoring.loop_measures(r, w)["time_per_metre"]))


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("vs_nav_sim", "scoring", Scoring)
