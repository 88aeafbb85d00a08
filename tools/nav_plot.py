#!/usr/bin/python3
"""Top-down picture and timeline of one navigation run (as in the thesis's Fig. 3.12).

    tools/nav_plot.py RUN.json WORLD.yaml OUT.png

RUN.json is nav_monitor.py's result. Draws the walls and obstacles of the world (true
geometry), the poster, the B-splines the robot built at the key moments (placed by the
true pose of their scan), the true path coloured by behaviour, the path the wheel odometry
believed (dashed), start and goal; prints the timeline.

A route run (its result has `route`, vs_nav_sim.scoring.score_route) is drawn as a route:
the rooms' walls with their doors marked and measured (gaps between collinear walls), the
obstacles, each poster named by the waypoints whose reference shows it, the true path
coloured by the waypoint the robot was driving to (its leg), each waypoint's pose marked and
numbered (stop: a square, pass: a circle with its switch distance dashed; a waypoint the
truth says was missed in red), where the poster was lost (x) and found again (o), coloured by
leg, and the hand-overs' errors in the title.
"""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

try:
    import vs_nav_sim  # noqa: F401 (the devel space's, catkin_python_setup)
except ImportError:  # a source tree without a built devel space
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "vs_nav_sim", "src"))
from vs_nav_sim import geometry, scoring  # noqa: E402
from vs_nav_sim.world import load_world  # noqa: E402

COLOURS = {"OBJECT_RECOGNITION": "#7f7f7f", "SEARCH": "#bcbd22", "GOAL_DRIVEN": "#1f77b4",
           "COLLISION_AVOIDANCE": "#d62728", "TARGET_REACQUISITION": "#ff7f0e", "GOAL_REACHED": "#2ca02c",
           "FAILED": "#000000", "ODOMETRIC_LEG": "#8c564b"}
DOOR_WIDTHS = (0.5, 2.0)  # m: a gap between collinear walls this wide is drawn as a door


def rect_corners(cx, cy, hx, hy, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return [(cx + c * x - s * y, cy + s * x + c * y) for x, y in ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))]


def doors(world):
    """The doors of a world: gaps of DOOR_WIDTHS between walls on one line (parallel within
    2 deg, their centre lines within half a thickness + 2 cm apart), nothing of that line in
    between. Each once, as ((x0, y0), (x1, y1), width m): the facing wall ends."""
    walls = [(tuple(w.start), tuple(w.end), w.thickness) for w in world.walls]
    found = {}
    for a0, a1, ta in walls:
        la = math.hypot(a1[0] - a0[0], a1[1] - a0[1])
        if la < 1e-9:
            continue
        ux, uy = (a1[0] - a0[0]) / la, (a1[1] - a0[1]) / la
        line = []  # the walls on wall a's line: (from, to, the end at from, the end at to), along it
        for b0, b1, tb in walls:
            lb = math.hypot(b1[0] - b0[0], b1[1] - b0[1])
            if lb < 1e-9 or abs((b1[0] - b0[0]) * uy - (b1[1] - b0[1]) * ux) / lb > math.sin(math.radians(2)):
                continue
            if max(abs((q[0] - a0[0]) * uy - (q[1] - a0[1]) * ux) for q in (b0, b1)) > max(ta, tb) / 2 + 0.02:
                continue
            s0, s1 = ((q[0] - a0[0]) * ux + (q[1] - a0[1]) * uy for q in (b0, b1))
            line.append((s0, s1, b0, b1) if s0 <= s1 else (s1, s0, b1, b0))
        line.sort()
        reach, reach_end = line[0][1], line[0][3]  # how far the walls so far cover the line
        for f, t, f_end, t_end in line[1:]:
            if DOOR_WIDTHS[0] <= f - reach <= DOOR_WIDTHS[1]:
                key = tuple(sorted((tuple(round(v, 3) for v in reach_end), tuple(round(v, 3) for v in f_end))))
                found.setdefault(key, (reach_end, f_end, f - reach))
            if t > reach:
                reach, reach_end = t, t_end
    return list(found.values())


def leg_colour(k):
    """The colour of leg k (the drive to waypoint k); grey before the route began."""
    return plt.get_cmap("tab10")(k % 10) if k >= 0 else "#7f7f7f"


def draw_route(ax, r, world, gt):
    """A route run's path by leg, its waypoints, the posters named by their waypoints."""
    legs = r["route"]
    seen = set()
    for a, b in zip(gt, gt[1:]):
        k = a[5] if len(a) > 5 else -1
        ax.plot([a[1], b[1]], [a[2], b[2]], color=leg_colour(k), lw=2.6, solid_capstyle="round",
                label=None if k in seen else ("leg %d: to waypoint %d" % (k, k)) if k >= 0 else "before the route")
        seen.add(k)
    shows = {}
    for k, w in enumerate(legs):
        x, y, yaw_deg = w["pose"]
        yaw = math.radians(yaw_deg)
        seen_poster = geometry.poster_in_view(world.posters, (x, y, yaw))
        if seen_poster is not None:
            shows.setdefault(seen_poster[0], []).append(k)
        missed = w.get("handover_t") is not None and not w.get("reached")
        col = leg_colour(k)
        edge = "#d62728" if missed else "k"
        if w["mode"] == "pass":
            ax.plot(x, y, marker="o", ms=13, mfc="white", mec=col, mew=2.5, zorder=8)
            ax.add_patch(Circle((x, y), w.get("switch_distance") or scoring.SWITCH_DEFAULT, fill=False, ec=col,
                                ls="--", lw=1.0))
        else:
            ax.plot(x, y, marker="s", ms=12, color=col, mec=edge, mew=1.5 if not missed else 2.5, zorder=8)
        ax.arrow(x, y, 0.45 * math.cos(yaw), 0.45 * math.sin(yaw), head_width=0.08, color=col, zorder=8)
        err = ("%.1f cm / %.1f°" % (100 * w["position_error"], w["heading_error_deg"])) \
            if w.get("position_error") is not None else "not reached"
        ax.annotate("%d %s\n%s%s" % (k, w["mode"], err, " MISSED" if missed else ""), (x, y),
                    textcoords="offset points", xytext=(8, 8), fontsize=8, fontweight="bold",
                    color=edge if missed else "k", zorder=9)
    return shows


def timeline(r):
    lines = []
    for e in r["events"]:
        lines.append("  %6.1f s  %s" % (e["t"], e["text"]))
    return "\n".join(lines)


def plot(r, world_file, out):
    world = load_world(world_file)
    rects, circles = geometry.shapes(world)
    radius = world.robot.radius
    route = r.get("route")
    fig, ax = plt.subplots(figsize=(11, 7.5) if not route else (13, 9))
    for cx, cy, hx, hy, yaw, name in rects:
        ax.add_patch(Polygon(rect_corners(cx, cy, hx, hy, yaw), closed=True,
                             facecolor="#555555" if name == "wall" else "#c8a37a", edgecolor="k", lw=0.6))
    for cx, cy, rr, _ in circles:
        ax.add_patch(Circle((cx, cy), rr, facecolor="#8fb3d9", edgecolor="k", lw=0.6))
    gt = r.get("gt_path", [])
    shows = draw_route(ax, r, world, gt) if route else {}
    if route:
        for i, (e0, e1, width) in enumerate(doors(world)):
            ax.plot([e0[0], e1[0]], [e0[1], e1[1]], ":", color="#555555", lw=1.5, label="door" if i == 0 else None)
            ax.annotate("door %.2f m" % width, ((e0[0] + e1[0]) / 2, (e0[1] + e1[1]) / 2), fontsize=7,
                        textcoords="offset points", xytext=(4, 4), color="#333333")
    for i, p in enumerate(world.posters):
        yaw = math.radians(p.yaw_deg)
        dx, dy = -math.sin(yaw) * p.width / 2, math.cos(yaw) * p.width / 2
        x, y = p.center[0], p.center[1]
        ax.plot([x - dx, x + dx], [y - dy, y + dy], color="#9467bd", lw=5, solid_capstyle="butt", zorder=5)
        name = "poster" if not route else ("poster of waypoint%s %s" % (
            "s" if len(shows.get(i, [])) > 1 else "", ", ".join(str(k) for k in shows[i])) if i in shows else "poster")
        ax.annotate(name, (x, y), textcoords="offset points", xytext=(-40, 8), color="#9467bd")
    # splines at key moments
    cmap = plt.get_cmap("viridis")
    ns = max(1, len(r.get("splines", [])) - 1)
    for i, s in enumerate(r.get("splines", [])):
        col = cmap(i / ns)
        for k, c in enumerate(s["curves"]):
            xs, ys = zip(*c)
            ax.plot(xs, ys, color=col, lw=1.4, alpha=0.9,
                    label=("B-splines at %.1f s (%s)" % (s["t"], s["label"])) if k == 0 else None)
    # the true path, coloured by behaviour (a route's: by leg, above)
    seen = set()
    for a, b in zip(gt if not route else [], gt[1:]):
        beh = a[4]
        ax.plot([a[1], b[1]], [a[2], b[2]], color=COLOURS.get(beh, "m"), lw=2.6,
                label=("true path: " + beh) if beh not in seen else None, solid_capstyle="round")
        seen.add(beh)
    est = r.get("est_path", [])
    if est:
        ax.plot([p[1] for p in est], [p[2] for p in est], "--", color="#444444", lw=1.0,
                label="wheel odometry's belief")
    if gt:
        x0, y0, th0 = gt[0][1], gt[0][2], gt[0][3]
        ax.add_patch(Circle((x0, y0), radius, fill=False, ec="k", lw=1))
        ax.arrow(x0, y0, 0.4 * math.cos(th0), 0.4 * math.sin(th0), head_width=0.08, color="k")
        x1, y1, th1 = gt[-1][1], gt[-1][2], gt[-1][3]
        ax.add_patch(Circle((x1, y1), radius, fill=False, ec=COLOURS.get(gt[-1][4], "k"), lw=1.5))
    if not route:
        gx, gy, gyaw = r["goal"]
        ax.plot(gx, gy, marker="*", ms=16, color="#2ca02c", mec="k", zorder=6, label="goal (reference image)")
        ax.arrow(gx, gy, 0.4 * math.cos(math.radians(gyaw)), 0.4 * math.sin(math.radians(gyaw)), head_width=0.06,
                 color="#2ca02c")
    for e in r["events"]:
        if e["kind"] in ("poster lost", "poster re-acquired", "collision"):
            p = min(gt, key=lambda g: abs(g[0] - e["t"])) if gt else None
            if p:
                col = leg_colour(p[5]) if route and len(p) > 5 and e["kind"] != "collision" else "k"
                ax.plot(p[1], p[2], "x" if e["kind"] != "poster re-acquired" else "o", color=col, ms=9 if route else 8,
                        mew=2 if route else 1, mfc="none", zorder=7)
                ax.annotate(e["kind"] if not route else e["kind"].replace("poster ", ""), (p[1], p[2]),
                            textcoords="offset points", xytext=(5, -12), fontsize=8 if not route else 7)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, map)")
    ax.set_ylabel("y (m, map)")
    if route:
        stops = [v for v in r.get("stop_position_errors") or [] if v is not None]
        ok = "reached" if r.get("success") else "NOT reached"
        ax.set_title("%s: route of %d waypoints %s (%d/%d by the ground truth at the hand-overs), stop waypoints "
                     "%s, min clearance %.2f m, %d collisions, %.0f s%s" % (
                         r.get("world"), r.get("waypoints", len(route)), ok, r.get("waypoints_reached", 0),
                         r.get("waypoints", len(route)),
                         ("within %.1f cm" % (100 * max(stops))) if stops else "-",
                         r.get("min_clearance", float("nan")),
                         len(r.get("collisions") or []), r.get("time", 0),
                         ("\n" + r["route_failure"]) if r.get("route_failure") else ""), fontsize=10)
    else:
        ok = "reached" if r.get("success") else ("NOT reached: " + str(r.get("behaviour")))
        ax.set_title("%s: goal %s, final error %.1f cm / %.2f deg (ground truth), min clearance %.2f m, %.0f s" % (
            r.get("world"), ok, 100 * r.get("final_position_error", float("nan")),
            r.get("final_heading_error_deg", float("nan")), r.get("min_clearance", float("nan")), r.get("time", 0)))
    ax.legend(loc="upper left", fontsize=7, framealpha=0.85)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    import json
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    run = json.load(open(sys.argv[1]))
    plot(run, sys.argv[2], sys.argv[3])
    print(timeline(run))
