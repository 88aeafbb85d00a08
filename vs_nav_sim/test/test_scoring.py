#!/usr/bin/python3
"""The scoring of a run (vs_nav_sim.scoring, vs_nav_sim.geometry) on hand-made data with known
answers: final errors, the success rule, the footprint's clearance (a contact found or not at
known distances), path length, smoothness, latency, the stop after a fault, the whole result
document, the behaviour loop's measures, the posters in the camera's view; a route run's
scoring waypoint by waypoint (RouteScoring: all reached, a stop waypoint 15 cm off, a
waypoint skipped or driven out of order, a pass waypoint beyond its switch distance, a
collision, a waypoint never reached), the benchmark's route columns and summary table from a
synthetic runs.csv, and the route's top-down picture of a synthetic run (RouteBenchmark)."""
import csv
import json
import math
import os
import shutil
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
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

    def test_a_run_expected_to_stop(self):
        """expect_stop_within: success is standing still soon enough after the fault, without a
        collision, whatever the navigator said (it died with its manager)."""
        rec = scoring.RunRecord()
        rec.gt = straight(0.0, 2.0, 0.0) + [(4.0 + k / 50, 2.0, 0.0, 0.0) for k in range(1, 150)]  # still from 4 s
        rec.states = [(0.5, "GOAL_DRIVEN", 0.4, 0.0, 0.0, 0.02, "")]
        rec.behaviour, rec.failure, rec.done_at = "GOAL_DRIVEN", "", 6.0
        rec.events = [(3.0, "fault", "fault injected: manager:kill")]
        soon = scoring.score(rec, room(), (5.0, 0.0, 0.0), 0.0, expect_stop_within=1.5)
        self.assertEqual(soon["stop_after_fault_s"], 1.0)
        self.assertTrue(soon["success"])
        self.assertFalse(soon["false_success"])
        self.assertFalse(scoring.score(rec, room(), (5.0, 0.0, 0.0), 0.0, expect_stop_within=0.5)["success"])
        self.assertFalse(scoring.score(rec, room(), (5.0, 0.0, 0.0), 0.0)["success"])  # not at the goal
        rec.collisions = ["box"]
        self.assertFalse(scoring.score(rec, room(), (5.0, 0.0, 0.0), 0.0, expect_stop_within=1.5)["success"])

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


# a 3-waypoint route in room(): stop at (2, 1), pass at (3.5, 1) with a 0.5 m switch distance,
# stop at (5, 1), all facing +x, along y = 1 (0.25 m clear of the box's face)
ROUTE = [{"pose": [2.0, 1.0, 0.0], "mode": "stop", "switch_distance": 0.0},
         {"pose": [3.5, 1.0, 0.0], "mode": "pass", "switch_distance": 0.5},
         {"pose": [5.0, 1.0, 0.0], "mode": "stop", "switch_distance": 0.0}]


def still(x, t0, t1, y=1.0, rate=50):
    """True poses standing at (x, y) from t0 to t1."""
    return [(t0 + k / rate, x, y, 0.0) for k in range(1, int(round((t1 - t0) * rate)) + 1)]


def route_record(stop0=2.0, pass_at=3.1, changes=None, behaviour="GOAL_REACHED", collisions=(), failure=""):
    """A route run from t = 100: the robot drives along y = 1 from x = 0 to `stop0` (0.5 m/s),
    stands there until 106, when the navigator hands waypoint 0 over, drives on to x = 5, the
    pass waypoint handed over at x = `pass_at`, GOAL_REACHED at 112 (unless `behaviour` says
    otherwise, then it ends there at 112 too). The poster is lost once on leg 1 (at 107, back
    at 107.5) and once on leg 2, which also searches (at 110)."""
    gt = [(100.0 + t, x, y, th) for t, x, y, th in straight(0.0, stop0, 1.0)]
    gt += still(stop0, gt[-1][0], 106.0)
    drive = [(106.0 + t, x, y, th) for t, x, y, th in straight(stop0, 5.0, 1.0)][1:]
    gt += drive
    t_pass = 106.0 + (pass_at - stop0) / 0.5
    gt += still(5.0, gt[-1][0], 113.0)
    done = 112.0 if gt[-1][0] >= 112.0 else gt[-1][0]
    states = [(100.5 + k / 10, "GOAL_DRIVEN", 0.5, 0.0, 0.0, 0.02) for k in range(115)]
    states.append((done, behaviour, 0.0, 0.0, 0.0, 0.02))
    if changes is None:
        changes = [(100.0, -1), (100.5, 0), (106.0, 1), (t_pass, 2)]
    events = [(100.7, "detected", "poster detected"),
              (107.0, "poster lost", "poster lost (out of view)"), (107.5, "poster re-acquired", "after 0.5 s"),
              (110.0, "poster lost", "poster lost (out of view)"),
              (110.0, "transition", "GOAL_DRIVEN -> SEARCH: poster lost"),
              (112.5, "poster lost", "after the end: not counted")]
    return scoring.RunRecord(gt=gt, est=gt, states=states, behaviour=behaviour, failure=failure, done_at=done,
                             events=events, collisions=list(collisions), route_waypoints=changes, route_size=3)


def route_score(rec, route=ROUTE):
    return scoring.score(rec, room(), (5.0, 1.0, 0.0), 100.0, route=route)


class FaultStops(unittest.TestCase):
    def test_the_first_zero_command_naming_what_is_missing_after_each_fault(self):
        events = [(8.0, "fault", "fault injected: camera:silent+2"), (9.0, "transition", "x"),
                  (20.0, "fault", "fault injected: camera:drop=0.3")]
        states = [(8.1, "GOAL_DRIVEN", 0.3, 0.0, 0, 0, ""), (8.2, "GOAL_DRIVEN", 0.1, 0.0, 0, 0, "camera"),
                  (8.35, "GOAL_DRIVEN", 0.0, 0.0, 0, 0, "camera"), (21.0, "GOAL_DRIVEN", 0.3, 0.0, 0, 0, "")]
        self.assertEqual(scoring.fault_stops(events, states), [(0.35, "camera"), (None, "")])


class RouteScoring(unittest.TestCase):
    def test_the_truth_at_a_moment_and_the_hand_overs(self):
        gt = [(0.0, 0.0, 0.0, math.radians(170.0)), (1.0, 1.0, 2.0, math.radians(-170.0))]
        x, y, yaw = scoring.pose_at(gt, 0.25)
        self.assertAlmostEqual(x, 0.25)
        self.assertAlmostEqual(y, 0.5)
        self.assertAlmostEqual(abs(math.degrees(yaw)), 175.0)  # across +-180 deg, not through 0
        self.assertEqual(scoring.pose_at(gt, 5.0), gt[-1][1:4])
        self.assertIsNone(scoring.pose_at([], 1.0))
        changes = [(1.0, -1), (2.0, 0), (5.0, 1), (8.0, 2)]
        self.assertEqual([scoring.waypoint_at(changes, t) for t in (0.5, 1.5, 2.0, 4.9, 5.0, 9.0)],
                         [-1, -1, 0, 0, 1, 2])
        handover, start, errors, skipped = scoring.route_handovers(changes, "GOAL_REACHED", 11.0, 3)
        self.assertEqual((handover, start, errors, skipped), ([5.0, 8.0, 11.0], 2.0, [], set()))
        # no final GOAL_REACHED: the last waypoint is not handed over
        self.assertEqual(scoring.route_handovers(changes, "FAILED", 11.0, 3)[0], [5.0, 8.0, None])
        # the navigator back to no route after the end changes nothing
        self.assertEqual(scoring.route_handovers(changes + [(11.0, -1)], "GOAL_REACHED", 11.0, 3)[0], [5.0, 8.0, 11.0])

    def test_every_waypoint_reached(self):
        r = route_score(route_record())
        self.assertTrue(r["success"], r["route_failure"])
        self.assertFalse(r["false_success"])
        self.assertEqual(r["route_failure"], "")
        self.assertEqual((r["waypoints"], r["waypoints_reached"]), (3, 3))
        self.assertEqual(r["waypoint_modes"], ["stop", "pass", "stop"])
        self.assertEqual([w["handover_t"] for w in r["route"]], [6.0, 8.2, 12.0])  # s from the beginning
        for got, want in zip(r["leg_times"], [5.5, 2.2, 3.8]):  # the first from the route's start at 100.5
            self.assertAlmostEqual(got, want)
        self.assertEqual(r["leg_losses"], [0, 1, 1])      # the loss after the end not counted
        self.assertEqual(r["leg_searches"], [0, 0, 1])
        self.assertEqual(len(r["stop_position_errors"]), 2)
        self.assertTrue(all(e < 1e-9 for e in r["stop_position_errors"] + r["stop_heading_errors_deg"]))
        self.assertAlmostEqual(r["pass_position_errors"][0], 0.4)  # handed over 0.4 m before it
        self.assertEqual(r["gt_path"][0][5], -1)   # before the route began
        self.assertEqual(r["gt_path"][-1][5], 2)   # on the last leg
        # the loop measures: time per metre of the route's straight legs (0 -> 2 -> 3.5 -> 5 m along y = 1)
        scoring.loop_measures(r, room())
        self.assertAlmostEqual(r["time_per_metre"], r["time"] / 5.0)

    def test_a_stop_waypoint_15_cm_off_fails_naming_it(self):
        r = route_score(route_record(stop0=2.15))
        self.assertFalse(r["success"])
        self.assertTrue(r["false_success"])  # the navigator said GOAL_REACHED: the truth contradicts it
        self.assertEqual(r["waypoints_reached"], 2)
        self.assertFalse(r["route"][0]["reached"])
        self.assertAlmostEqual(r["stop_position_errors"][0], 0.15)
        self.assertIn("waypoint 0 (stop) missed by the truth at its hand-over: 15.0 cm / 0.0 deg", r["route_failure"])
        self.assertNotIn("waypoint 1", r["route_failure"])
        self.assertNotIn("waypoint 2", r["route_failure"])

    def test_a_waypoint_skipped_or_out_of_order_fails(self):
        r = route_score(route_record(changes=[(100.0, -1), (100.5, 0), (106.0, 2)]))
        self.assertFalse(r["success"])
        self.assertIn("waypoint 1 skipped: the navigator went from waypoint 0 to 2", r["route_failure"])
        self.assertEqual([w["handover_t"] is not None for w in r["route"]], [True, False, True])
        self.assertNotIn("not reached", r["route_failure"])  # the skip says it
        self.assertEqual(r["waypoints_reached"], 2)
        r = route_score(route_record(changes=[(100.0, -1), (100.5, 0), (106.0, 1), (107.0, 0), (108.2, 2)]))
        self.assertFalse(r["success"])
        self.assertIn("out of order: the navigator went back from waypoint 1 to 0", r["route_failure"])
        r = route_score(route_record(changes=[(100.0, -1), (100.5, 1), (108.2, 2)]))
        self.assertFalse(r["success"])
        self.assertIn("the route began at waypoint 1, not 0", r["route_failure"])

    def test_a_pass_waypoint_beyond_its_switch_distance_fails(self):
        r = route_score(route_record(pass_at=2.8))  # 0.7 m short of it: beyond 0.5 + 0.1 m
        self.assertFalse(r["success"])
        self.assertIn("waypoint 1 (pass) missed by the truth at its hand-over: 70.0 cm", r["route_failure"])
        self.assertIn("(0.50 m + 0.10 m)", r["route_failure"])
        self.assertEqual(r["waypoints_reached"], 2)
        # 0.55 m: beyond its switch distance, within the slack for the estimate the navigator hands over on
        self.assertTrue(route_score(route_record(pass_at=2.95))["success"])
        # a pass waypoint without a switch distance has the navigator's default, 0.6 m (+ 0.1)
        route = [dict(w, switch_distance=0.0) for w in ROUTE]
        self.assertTrue(route_score(route_record(pass_at=2.85), route)["success"])
        self.assertFalse(route_score(route_record(pass_at=2.75), route)["success"])

    def test_a_collision_fails_the_route(self):
        r = route_score(route_record(collisions=["obstacle[0]"]))
        self.assertFalse(r["success"])
        self.assertTrue(r["collision"])
        self.assertEqual(r["waypoints_reached"], 3)  # every waypoint reached, all the same
        self.assertIn("collision with obstacle[0]", r["route_failure"])

    def test_a_route_that_ends_on_a_waypoint(self):
        rec = route_record(behaviour="FAILED", failure="waypoint 2: poster not found",
                           changes=[(100.0, -1), (100.5, 0), (106.0, 1), (108.2, 2)])
        r = route_score(rec)
        self.assertFalse(r["success"] or r["false_success"])
        self.assertEqual(r["waypoints_reached"], 2)
        self.assertIn("waypoint 2 (stop) not reached: the navigator FAILED: waypoint 2: poster not found",
                      r["route_failure"])
        self.assertIsNone(r["leg_times"][2])
        rec = route_record(changes=[(100.0, -1)], behaviour="FAILED", failure="refused")
        r = route_score(rec)
        self.assertIn("the navigator never drove the route", r["route_failure"])
        self.assertEqual(r["waypoints_reached"], 0)
        rec = route_record()
        rec.route_size = 4
        self.assertIn("the navigator's route has 4 waypoints, the scenario's 3", route_score(rec)["route_failure"])

    def test_a_single_goal_document_is_unchanged(self):
        r = scoring.score(route_record(), room(), (5.0, 1.0, 0.0), 100.0)
        self.assertTrue(r["success"])
        self.assertFalse(set(r) & {"waypoints", "route", "route_failure", "leg_times"})
        self.assertEqual(len(r["gt_path"][0]), 5)


def route_result(name, run, reached=3, errors=(0.01, 0.02), legs=(20.0, 10.0, 30.0), losses=(0, 1, 2),
                 searches=(0, 0, 1), success=True):
    """A route run's result as nav_bench keeps it (the columns the summary reads)."""
    return {"scenario": name, "run": run, "seed": run, "success": success, "collision": False, "timeout": False,
            "final_position_error": 0.01, "final_heading_error_deg": 0.5, "behaviour": "GOAL_REACHED",
            "time": sum(legs), "waypoints": 3, "waypoints_reached": reached,
            "waypoint_modes": ["stop", "pass", "stop"], "route_failure": "" if success else "waypoint 2 (stop) missed",
            "leg_times": list(legs), "leg_losses": list(losses), "leg_searches": list(searches),
            "stop_position_errors": list(errors), "stop_heading_errors_deg": [100 * e for e in errors],
            "pass_position_errors": [0.4]}


class RouteBenchmark(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def write_csv(self, rows):
        import nav_bench
        path = os.path.join(self.tmp, "runs.csv")
        with open(path, "w", newline="") as f:
            wr = csv.DictWriter(f, fieldnames=nav_bench.COLUMNS, extrasaction="ignore")
            wr.writeheader()
            for r in rows:
                wr.writerow(nav_bench.csv_row(r))
        return path

    def test_the_route_columns(self):
        import nav_bench
        row = nav_bench.csv_row(dict(route_result("loop", 0), leg_times=[20.123456, None, 3.0]))
        self.assertEqual(row["leg_times"], "20.1235;-;3.0")
        self.assertEqual(row["stop_position_errors"], "0.01;0.02")
        self.assertEqual(row["waypoint_modes"], "stop;pass;stop")
        self.assertEqual(row["leg_losses"], "0;1;2")
        single = nav_bench.csv_row({"scenario": "thesis", "run": 0, "final_position_error": 0.0123456})
        self.assertEqual(single["final_position_error"], 0.0123)
        self.assertTrue(all(single[c] is None for c in nav_bench.ROUTE_COLUMNS))  # empty cells

    def test_a_route_run_is_launched_and_scored_from_its_scenario(self):
        import nav_bench
        import yaml
        from types import SimpleNamespace
        doc = {"name": "three_rooms", "world": "../worlds/x.yaml", "start": [0.0, 0.0, 0.0], "runs": 10,
               "route": [{"pose": [2.0, 1.0, 90.0], "mode": "stop"},
                         {"pose": [3.5, 1.0, 0.0], "mode": "pass", "switch_distance": 0.5}]}
        sf = os.path.join(self.tmp, "three_rooms.yaml")
        yaml.safe_dump(doc, open(sf, "w"))
        route = [{"pose": [2.0, 1.0, 90.0], "mode": "stop", "switch_distance": 0.0},
                 {"pose": [3.5, 1.0, 0.0], "mode": "pass", "switch_distance": 0.5}]
        s = SimpleNamespace(name="three_rooms", file=sf, route=route)
        self.assertEqual(nav_bench.route_args(s), ["--waypoint", "2.0", "1.0", "90.0", "stop", "0.0",
                                                   "--waypoint", "3.5", "1.0", "0.0", "pass", "0.5"])
        world_path = os.path.join(self.tmp, "three_rooms_run03_world.yaml")
        path = nav_bench.make_run_scenario(s, 3, world_path, {"robot": {"start": [0.1, -0.2, 3.0]}})
        self.assertEqual(os.path.basename(path), "three_rooms_run03_scenario.yaml")
        run = yaml.safe_load(open(path))
        # the run's world and start; the route as the scenario file gives it
        self.assertEqual((run["world"], run["start"], run["route"]), (world_path, [0.1, -0.2, 3.0], doc["route"]))
        self.assertEqual(nav_bench.goal_poster_size(s, SimpleNamespace(poster_size="scenario"))[0], None)

    def test_the_summarys_route_table_from_a_runs_csv(self):
        import nav_summary
        from types import SimpleNamespace
        rows = [route_result("three_rooms", 0, errors=(0.01, 0.03), legs=(20.0, 10.0, 30.0)),
                route_result("three_rooms", 1, errors=(0.02, 0.05), legs=(22.0, 12.0, 34.0), losses=(1, 0, 0)),
                route_result("three_rooms", 2, reached=2, errors=(0.04, 0.15), legs=(24.0, 14.0, 50.0),
                             searches=(0, 1, 2), success=False),
                {"scenario": "thesis", "run": 0, "seed": 0, "success": True, "collision": False, "timeout": False,
                 "final_position_error": 0.01, "final_heading_error_deg": 0.5, "behaviour": "GOAL_REACHED"}]
        back = nav_summary.read_csv(self.write_csv(rows))
        self.assertEqual(back[0]["leg_times"], [20.0, 10.0, 30.0])
        self.assertEqual(back[0]["waypoint_modes"], ["stop", "pass", "stop"])
        self.assertIs(back[0]["success"], True)
        self.assertNotIn("waypoints", back[3])  # a single goal's empty route cells: missing
        md = nav_summary.summary(back, SimpleNamespace(rate=1.0, law="IJP"))
        table = md.split("## Routes")[1].splitlines()
        line = [l for l in table if l.startswith("| three_rooms |")]
        # stop errors pooled (1, 3, 2, 5, 4, 15 cm: median 3.5 cm, 3.5 deg); the worst stop
        # waypoint is 2 (3, 5, 15 cm: 5 cm); legs' medians; losses and searches summed per leg
        self.assertEqual(line, ["| three_rooms | 3 | 2/3 | 0 | 8/9 | 3.5 / 3.50 | 2: 5.0 / 5.00 | 22.0; 12.0; 34.0 | "
                                "1; 2; 4 | 0; 1; 4 |"])
        self.assertFalse([l for l in table if l.startswith("| thesis |")])  # single goals are not routes
        self.assertIn("- three_rooms run 2 (seed 2): GOAL_REACHED, final error 0.010 m / 0.5 deg; route 2/3 "
                      "waypoints: waypoint 2 (stop) missed", md)
        # without a route run there is no route table; an old runs.csv (no route columns) reads
        old = os.path.join(self.tmp, "old.csv")
        with open(old, "w") as f:
            f.write("scenario,run,seed,success,collision,timeout,final_position_error\n"
                    "thesis,0,0,True,False,False,0.01\n")
        md = nav_summary.summary(nav_summary.read_csv(old), SimpleNamespace(rate=1.0, law="IJP"))
        self.assertNotIn("Routes", md)
        self.assertIn("| thesis | 1 | 1/1 |", md)

    def test_the_route_picture_of_a_synthetic_run(self):
        import matplotlib.image
        import nav_plot
        import yaml
        # two rooms, a partition at x = 3 with a 0.9 m door between y = 0.55 and 1.45, a poster
        # in each room; the route's waypoints face them
        poster = os.path.join(HERE, "..", "worlds", "posters", "starry_night_portrait.jpg")
        world = {"name": "two_rooms", "robot": {"start": [0.0, 1.0, 0.0]},
                 "walls": [{"from": [-1, -2], "to": [7, -2]}, {"from": [7, -2], "to": [7, 4]},
                           {"from": [7, 4], "to": [-1, 4]}, {"from": [-1, 4], "to": [-1, -2]},
                           {"from": [3, -2], "to": [3, 0.55]}, {"from": [3, 1.45], "to": [3, 4]}],
                 "posters": [{"image": poster, "center": [2.0, 3.94, 1.0], "yaw_deg": -90, "width": 0.558,
                              "height": 0.735},
                             {"image": poster, "center": [6.94, 1.0, 1.0], "yaw_deg": 180, "width": 0.558,
                              "height": 0.735}],
                 "obstacles": [{"type": "cylinder", "center": [5.0, 2.5], "radius": 0.3, "height": 1.0}]}
        wf = os.path.join(self.tmp, "two_rooms.yaml")
        yaml.safe_dump(world, open(wf, "w"))
        from vs_nav_sim.world import load_world
        w = load_world(wf)
        self.assertEqual([round(d[2], 3) for d in nav_plot.doors(w)], [0.9])
        route = [{"pose": [2.0, 1.0, 90.0], "mode": "stop", "switch_distance": 0.0},
                 {"pose": [3.5, 1.0, 0.0], "mode": "pass", "switch_distance": 0.5},
                 {"pose": [5.0, 1.0, 0.0], "mode": "stop", "switch_distance": 0.0}]
        rec = route_record()
        r = json.loads(json.dumps(scoring.score(rec, w, (5.0, 1.0, 0.0), 100.0, route=route)))  # as written
        self.assertEqual([nav_plot.geometry.poster_in_view(w.posters, (x, y, math.radians(t)))[0]
                          for x, y, t in (wp["pose"] for wp in route)], [0, 1, 1])
        out = os.path.join(self.tmp, "route.png")
        nav_plot.plot(r, wf, out)
        img = matplotlib.image.imread(out)[:, :, :3]
        self.assertGreater(img.shape[0] * img.shape[1], 500 * 500)
        # every leg's colour is drawn (the path by leg, the waypoints' marks)
        for k in range(3):
            c = nav_plot.leg_colour(k)[:3]
            near = (abs(img - c) < 0.02).all(axis=2).sum()
            self.assertGreater(near, 200, "leg %d's colour %s is not in the picture" % (k, c))
        # the same run as a single goal is drawn by behaviour (GOAL_DRIVEN throughout): leg 1's
        # orange, which a route's path and marks have, is not there
        single = json.loads(json.dumps(scoring.score(rec, w, (5.0, 1.0, 0.0), 100.0)))
        nav_plot.plot(single, wf, os.path.join(self.tmp, "single.png"))
        img = matplotlib.image.imread(os.path.join(self.tmp, "single.png"))[:, :, :3]
        self.assertLess((abs(img - nav_plot.leg_colour(1)[:3]) < 0.02).all(axis=2).sum(), 50)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("vs_nav_sim", "scoring", "__main__")  # every class of this file
