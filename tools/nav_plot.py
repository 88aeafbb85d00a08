#!/usr/bin/python3
"""Top-down picture and timeline of one navigation run (as in the thesis's Fig. 3.12).

    tools/nav_plot.py RUN.json WORLD.yaml OUT.png

RUN.json is nav_monitor.py's result. Draws the walls and obstacles of the world (true
geometry), the poster, the B-splines the robot built at the key moments (placed by the
true pose of their scan), the true path coloured by behaviour, the path the wheel odometry
believed (dashed), start and goal; prints the timeline.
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
from vs_nav_sim import geometry  # noqa: E402
from vs_nav_sim.world import load_world  # noqa: E402

COLOURS = {"OBJECT_RECOGNITION": "#7f7f7f", "SEARCH": "#bcbd22", "GOAL_DRIVEN": "#1f77b4",
           "COLLISION_AVOIDANCE": "#d62728", "TARGET_REACQUISITION": "#ff7f0e", "GOAL_REACHED": "#2ca02c",
           "FAILED": "#000000"}


def rect_corners(cx, cy, hx, hy, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return [(cx + c * x - s * y, cy + s * x + c * y) for x, y in ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))]


def timeline(r):
    lines = []
    for e in r["events"]:
        lines.append("  %6.1f s  %s" % (e["t"], e["text"]))
    return "\n".join(lines)


def plot(r, world_file, out):
    world = load_world(world_file)
    rects, circles = geometry.shapes(world)
    radius = world.robot.radius
    fig, ax = plt.subplots(figsize=(11, 7.5))
    for cx, cy, hx, hy, yaw, name in rects:
        ax.add_patch(Polygon(rect_corners(cx, cy, hx, hy, yaw), closed=True,
                             facecolor="#555555" if name == "wall" else "#c8a37a", edgecolor="k", lw=0.6))
    for cx, cy, rr, _ in circles:
        ax.add_patch(Circle((cx, cy), rr, facecolor="#8fb3d9", edgecolor="k", lw=0.6))
    for p in world.posters:
        yaw = math.radians(p.yaw_deg)
        dx, dy = -math.sin(yaw) * p.width / 2, math.cos(yaw) * p.width / 2
        x, y = p.center[0], p.center[1]
        ax.plot([x - dx, x + dx], [y - dy, y + dy], color="#9467bd", lw=5, solid_capstyle="butt", zorder=5)
        ax.annotate("poster", (x, y), textcoords="offset points", xytext=(-40, 8), color="#9467bd")
    # splines at key moments
    cmap = plt.get_cmap("viridis")
    ns = max(1, len(r.get("splines", [])) - 1)
    for i, s in enumerate(r.get("splines", [])):
        col = cmap(i / ns)
        for k, c in enumerate(s["curves"]):
            xs, ys = zip(*c)
            ax.plot(xs, ys, color=col, lw=1.4, alpha=0.9,
                    label=("B-splines at %.1f s (%s)" % (s["t"], s["label"])) if k == 0 else None)
    # the true path, coloured by behaviour
    gt = r.get("gt_path", [])
    seen = set()
    for a, b in zip(gt, gt[1:]):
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
    gx, gy, gyaw = r["goal"]
    ax.plot(gx, gy, marker="*", ms=16, color="#2ca02c", mec="k", zorder=6, label="goal (reference image)")
    ax.arrow(gx, gy, 0.4 * math.cos(math.radians(gyaw)), 0.4 * math.sin(math.radians(gyaw)), head_width=0.06,
             color="#2ca02c")
    for e in r["events"]:
        if e["kind"] in ("poster lost", "poster re-acquired", "collision"):
            p = min(gt, key=lambda g: abs(g[0] - e["t"])) if gt else None
            if p:
                ax.plot(p[1], p[2], "x" if e["kind"] != "poster re-acquired" else "o", color="k", ms=8, zorder=7)
                ax.annotate(e["kind"], (p[1], p[2]), textcoords="offset points", xytext=(5, -12), fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, map)")
    ax.set_ylabel("y (m, map)")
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
