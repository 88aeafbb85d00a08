#!/usr/bin/python3
"""Watches one navigation run in the simulator and scores it against the ground truth.

    rosrun vs_nav_sim nav_monitor.py --world W.yaml --goal X Y YAW_DEG [--timeout S]
        [--out run.json] [--snapshots DIR] [--fault SENSOR@SECONDS ...]
    rosrun vs_nav_sim nav_monitor.py --world W.yaml --waypoint X Y YAW_DEG stop|pass SWITCH_M ... [...]

Subscribes to what the navigator, the tracker, the detector and the laser pipeline publish
and to the simulator's ground truth (only this scorer and the tests may), and ends when the
navigator reports GOAL_REACHED or FAILED, or after --timeout s of sim time. Writes a JSON
document: the metrics of the scenario benchmark (vs_nav_sim/README.md, "Scenario
benchmark"), the timeline of events, the true and estimated paths coloured by behaviour,
the obstacle splines at key moments (in map, placed by the true pose of their scan) and,
with --snapshots, the tracker's overlay (tracked corners green, estimated orange) at the
key moments. --fault camera@20 silences the camera 20 s into the run (fault tests).
A route (--waypoint once per waypoint, in order; the goal is the last unless --goal says)
is scored waypoint by waypoint at the navigator's hand-overs (vs_nav_sim.scoring.score_route).
Exit status 0 when the run succeeded (GOAL_REACHED within 10 cm and 5 deg by the truth,
no collision; a route: every waypoint reached in order by the truth at its hand-over, stop
within 10 cm / 5 deg, pass within its switch distance + 0.1 m, no collision), 1 otherwise.
The monitor and the scoring: the vs_nav_sim Python package.
"""
import argparse
import json
import math
import os
import sys

try:
    import vs_nav_sim  # noqa: F401 (the devel space's, catkin_python_setup)
except ImportError:  # run from a source tree without a built devel space (tools/nav_bench.py)
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))
import rospy  # noqa: E402
from vs_nav_sim import scenario  # noqa: E402
from vs_nav_sim.monitor import Monitor  # noqa: E402
from vs_nav_sim.world import WorldError  # noqa: E402


def waypoint(w):
    """A --waypoint's five words as Scenario.route's dict."""
    x, y, yaw, mode, switch = w
    if mode not in ("stop", "pass"):
        raise ValueError("the mode is stop or pass, got %r" % mode)
    return {"pose": [float(x), float(y), float(yaw)], "mode": mode, "switch_distance": float(switch)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--world", required=True)
    ap.add_argument("--goal", nargs=3, type=float, metavar=("X", "Y", "YAW_DEG"),
                    help="the goal (required without --waypoint)")
    ap.add_argument("--waypoint", nargs=5, action="append", default=[], type=str,
                    metavar=("X", "Y", "YAW_DEG", "MODE", "SWITCH_M"),
                    help="a route's waypoint, in order: pose (m, m, deg), stop or pass, switch distance (m)")
    ap.add_argument("--timeout", type=float, default=180.0, help="s of sim time")
    ap.add_argument("--d0", type=float, default=0.5, help="m, the envelope distance (time within d0)")
    ap.add_argument("--out", help="JSON result file")
    ap.add_argument("--snapshots", help="directory for camera snapshots at key moments")
    ap.add_argument("--fault", action="append", default=[], type=scenario.fault,
                    help="SENSOR@SECONDS: silence a sensor")
    ap.add_argument("--expect-stop-within", type=float, metavar="S",
                    help="s: the run succeeds when the robot stands still this soon after the first fault, "
                    "without a collision (a fault vs_nav cannot drive through, e.g. manager:kill); it ends once "
                    "the robot has stood still 2 s after the fault")
    ap.add_argument("--trace", help="text file: the navigator's state (behaviour, controller, positioning step, "
                    "command, goal pose, feature error, missing inputs) when it changes, else every 0.5 s")
    args = ap.parse_args(rospy.myargv()[1:])
    try:
        route = [waypoint(w) for w in args.waypoint]
    except ValueError as e:
        ap.error("--waypoint: %s" % e)
    goal = args.goal or (route[-1]["pose"] if route else None)
    if goal is None:
        ap.error("--goal X Y YAW_DEG (or --waypoint ...) is required")
    try:
        m = Monitor(args.world, (goal[0], goal[1], math.radians(goal[2])), args.timeout, args.d0,
                    args.snapshots, args.fault, route=route, expect_stop_within=args.expect_stop_within)
    except WorldError as e:
        sys.exit("nav_monitor: %s" % e)
    # the scorer may start before the launch file sets /use_sim_time: rospy reads it once
    import rosgraph
    rosgraph.Master("/nav_monitor").setParam("/use_sim_time", True)
    rospy.init_node("nav_monitor", anonymous=True, disable_signals=False)
    r = m.run()
    if args.out:
        with open(args.out, "w") as f:
            json.dump(r, f, indent=1, allow_nan=True)
    if args.trace:
        with open(args.trace, "w") as f:
            f.write("\n".join(m.trace) + "\n")
    print("nav_monitor: %s%s, final error %.3f m %.2f deg, %d collisions, %.1f s" % (
        r["behaviour"], " (timeout)" if r["timeout"] else "", r["final_position_error"],
        r["final_heading_error_deg"], len(r["collisions"]), r["time"]))
    if route:
        print("nav_monitor: route: %d/%d waypoints reached%s" % (
            r["waypoints_reached"], r["waypoints"], (": " + r["route_failure"]) if r["route_failure"] else ""))
    sys.exit(0 if r["success"] else 1)


if __name__ == "__main__":
    main()
