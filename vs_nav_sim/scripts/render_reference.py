#!/usr/bin/python3
"""Render a goal's reference photograph with the running simulator (the simulator's stand-in
for taking the photograph at the goal): write it as a reference folder (--out:
DIR/reference.png + DIR/reference.yaml with the poster's region, the camera's K and D, the
pose it was rendered at, optionally the poster's printed size) and/or send it to vs_nav as
a goal through its action (--send: the feedback printed, exit 0 only on GOAL_REACHED, as
send_goal).

  rosrun vs_nav_sim render_reference.py --pose 5.0,0.0,0.0 --out DIR [--size 0.558,0.735]
  rosrun vs_nav_sim render_reference.py --pose 5.0,0.0,0.0 --send

navigate.launch runs it with --send (so every simulated run goes through the action) and
gives the pose and size as private parameters (~pose [x, y, yaw], ~poster_size [w, h] or
[]), or a scenario loaded under ~scenario (its goal [x, y, yaw_deg] wins; its poster_size is
used when none is given).

A route scenario (`route:`) is taught as a user teaches one: a reference rendered at each
waypoint's pose (the region: the one poster render_camera reports wholly and unoccluded in
view; its printed size, as a user measures it, unless the scenario says `poster_size:
unknown`), `from_previous` the true relative pose between waypoints with the simulated wheel
odometry's errors over that motion (route_odometry_error: scale, drift, random walk of
config/simulator.yaml's odometry, seeded by the run's start), all written as a route file
(--out DIR, default a temporary folder: DIR/route.yaml + DIR/wpKK/) and sent through the
action navigate_route as send_goal --route sends it.
A running simulator is needed.
"""
import argparse
import math
import os
import random
import sys
import tempfile

import rospy
from cv_bridge import CvBridge
from geometry_msgs.msg import Pose2D
from vs_nav_common import goal_client, reference, route
from vs_nav_msgs.srv import RenderCamera
from vs_nav_sim.scenario import load_scenario, parse_scenario
from vs_nav_sim.world import WorldError


def largest_poster(corners):
    """The largest poster wholly in view (what a user would mark), 8 numbers, or None."""
    quads = [corners[k:k + 8] for k in range(0, len(corners) - 7, 8)]

    def area(q):
        return 0.5 * abs(sum(q[2 * i] * q[2 * ((i + 1) % 4) + 1] - q[2 * ((i + 1) % 4)] * q[2 * i + 1] for i in range(4)))

    return max(quads, key=area) if quads else None


# the simulator's wheel odometry (config/simulator.yaml, odometry:): what teaching a route
# with it measures between two waypoints
ODOMETRY = {"linear_scale": 1.01, "angular_scale": 1.02, "heading_drift": 0.005, "linear_noise": 0.01,
            "angular_noise": 0.01}


def route_odometry_error(rel, rng, odo=ODOMETRY):
    """`rel` (x, y, yaw rad: one waypoint in the previous one's frame, true) as the wheel
    odometry measures it when the robot drives it (turn towards it, straight, turn to its
    heading): distances scaled and random-walked, rotations scaled and random-walked, the
    heading drifting per metre."""
    x, y, yaw = rel
    d = math.hypot(x, y)
    a1 = math.atan2(y, x) if d > 1e-6 else 0.0
    a2 = math.atan2(math.sin(yaw - a1), math.cos(yaw - a1))

    def turn(a):
        return a * odo["angular_scale"] + rng.gauss(0.0, odo["angular_noise"] * math.sqrt(abs(a)))

    m1 = turn(a1)
    md = d * odo["linear_scale"] + rng.gauss(0.0, odo["linear_noise"] * math.sqrt(d))
    drift = odo["heading_drift"] * d
    # the drift bends the straight leg: half of it on the way, all of it at the end
    mx, my = md * math.cos(m1 + drift / 2), md * math.sin(m1 + drift / 2)
    myaw = m1 + drift + turn(a2)
    return [mx, my, math.atan2(math.sin(myaw), math.cos(myaw))]


def render(service, pose):
    """(BGR image, region or [], camera_info) of the forward camera at pose (x, y, yaw rad)."""
    x, y, yaw = pose
    r = rospy.ServiceProxy(service, RenderCamera)(Pose2D(x=x, y=y, theta=yaw))
    if not r.success:
        sys.exit("render_reference: the simulator refused: %s" % r.message)
    region = largest_poster(list(r.poster_corners))
    if region is None:  # as a user who marks nothing: the whole image
        rospy.logwarn("render_reference: no poster wholly in view from %s: the reference is the whole image", pose)
        region = []
    return CvBridge().imgmsg_to_cv2(r.image, "bgr8"), region, r.camera_info


def deg(pose):
    """(x, y, yaw rad) as route.py's [x, y, yaw_deg]"""
    return [pose[0], pose[1], math.degrees(pose[2])]


def teach_route(sc, service, out):
    """The scenario's route as a route file in `out` (see the module's text); its path. Each
    waypoint's poster size is given as a user measures it (the world's poster its reference
    shows), unless the scenario says `poster_size: unknown` (measured from the motion)."""
    from vs_nav_sim import geometry
    from vs_nav_sim.world import load_world
    world = load_world(sc.world) if sc.poster_size != "unknown" else None
    rng = random.Random("%s %s" % (sc.name, sc.start))
    entries, prev = [], None
    for k, (w, pose) in enumerate(zip(sc.route, sc.route_poses())):
        img, region, info = render(service, pose)
        wsize = []
        if world is not None:
            seen = geometry.poster_in_view(world.posters, pose, world=world)
            if seen:
                wsize = [seen[1].width, seen[1].height]
        folder = os.path.join(out, "wp%02d" % k)
        reference.write(folder, img, region, info, "vs_nav_sim render_reference.py (route)",
                        extra={"rendered_at": {"x": pose[0], "y": pose[1], "yaw": pose[2]}}, poster_size=wsize)
        e = {"reference": folder, "mode": w["mode"], "name": "wp%02d" % k}
        if w["mode"] == "pass" and w["switch_distance"] > 0:
            e["switch_distance"] = w["switch_distance"]
        if prev is not None:
            rel = route.relative(deg(prev), deg(pose))
            fp = route_odometry_error([rel[0], rel[1], math.radians(rel[2])], rng)
            e["from_previous"] = [fp[0], fp[1], math.degrees(fp[2])]
        entries.append(e)
        prev = pose
    path = os.path.join(out, "route.yaml")
    route.write(path, entries)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pose", default="", help="x,y,yaw: the goal pose in map (m, m, rad)")
    ap.add_argument("--out", default="", help="folder to write (created if needed)")
    ap.add_argument("--send", action="store_true", help="send it as a goal (action navigate_to_reference)")
    ap.add_argument("--size", default="", help="w,h: the poster's printed size in m (optional; [] = not given)")
    ap.add_argument("--service", default="/simulator/render_camera", help="the simulator's render service")
    ap.add_argument("--timeout", type=float, default=30.0, help="s to wait for the service and the action server")
    ap.add_argument("--route-out", default="", help="a route scenario: the folder of the route file taught "
                    "(default: a new temporary folder)")
    a = ap.parse_args(rospy.myargv()[1:])
    rospy.init_node("render_reference", anonymous=True)
    try:  # the command line, else the private parameters, a scenario's goal winning (navigate.launch)
        pose = reference.numbers(a.pose, 3, "--pose")
        size = reference.numbers(a.size, 2, "--size")
        if not pose and rospy.has_param("~pose"):
            pose = reference.numbers(str(rospy.get_param("~pose")), 3, "~pose")
        if not size and rospy.has_param("~poster_size"):
            size = reference.numbers(str(rospy.get_param("~poster_size")), 2, "~poster_size")
        sc = None
        if rospy.has_param("~scenario"):  # the scenario file, loaded by the launch file
            if rospy.has_param("~scenario_file"):  # its world's path is relative to it
                sc = load_scenario(rospy.get_param("~scenario_file"))
            else:
                sc = parse_scenario(rospy.get_param("~scenario"), "the scenario (~scenario)", "")
            pose = [float(v) for v in sc.goal_pose()]
            if not size and isinstance(sc.poster_size, list):  # `unknown` or silent: not given
                size = [float(v) for v in sc.poster_size]
    except (reference.ReferenceError, WorldError) as e:
        sys.exit("render_reference: %s" % e)
    if len(pose) != 3:
        sys.exit("render_reference: --pose x,y,yaw is needed (or ~pose, or a scenario under ~scenario)")
    if size and not all(s > 0 for s in size):
        sys.exit("render_reference: the poster size must be positive, got %s" % size)
    if not a.out and not a.send:
        sys.exit("render_reference: nothing to do: give --out DIR and/or --send")
    try:
        rospy.wait_for_service(a.service, a.timeout)
    except rospy.ROSException:
        sys.exit("render_reference: no service %s after %.0f s (is the simulator running?)" % (a.service, a.timeout))
    if sc is not None and sc.is_route():
        out = a.route_out or a.out or tempfile.mkdtemp(prefix="vs_nav_route_")
        try:
            path = teach_route(sc, a.service, out)
            wps = route.load(path)
        except (route.RouteError, reference.ReferenceError) as e:
            sys.exit("render_reference: %s" % e)
        print("render_reference: taught %s (%d waypoints)" % (path, len(wps)), flush=True)
        if a.send:
            sys.exit(goal_client.navigate_route(route.to_goal(wps), "render_reference", wait=a.timeout, quiet=True))
        return
    x, y, yaw = pose
    img, region, info = render(a.service, pose)
    if a.out:
        try:
            png = reference.write(a.out, img, region, info, "vs_nav_sim render_reference.py",
                                  extra={"rendered_at": {"x": x, "y": y, "yaw": yaw}}, poster_size=size)
        except reference.ReferenceError as e:
            sys.exit("render_reference: %s" % e)
        print("render_reference: wrote %s (%dx%d), region %s" % (png, img.shape[1], img.shape[0],
                                                                   [round(v, 2) for v in region]), flush=True)
    if a.send:
        sys.exit(goal_client.navigate(img, region, size, "render_reference", wait=a.timeout, quiet=True))


if __name__ == "__main__":
    main()
