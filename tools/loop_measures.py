"""The behaviour loop of one run, from its result (events, ground-truth path) and its world:
avoidance episodes, the most any one obstacle needed, time per metre of straight-line
distance, and a flag when one obstacle needed more than LIVELOCK_EPISODES (a livelock that
happens to end is still a defect). Used by nav_bench on every run, old results included."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "vs_nav_sim", "scripts"))
from nav_monitor import distance_to_geometry, load_geometry  # noqa: E402

LIVELOCK_EPISODES = 3  # avoidance episodes of one obstacle in a run beyond which it is flagged


def _boundary(shape, step=0.05):
    """Points along a rectangle's (cx, cy, hx, hy, yaw, name) or a circle's (cx, cy, r, name) outline."""
    pts = []
    if len(shape) == 6:
        cx, cy, hx, hy, yaw, _ = shape
        c, s = math.cos(yaw), math.sin(yaw)
        corners = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
        for k in range(4):
            (ax, ay), (bx, by) = corners[k], corners[(k + 1) % 4]
            n = max(1, int(math.hypot(bx - ax, by - ay) / step))
            for i in range(n):
                u = i / n
                lx, ly = ax + u * (bx - ax), ay + u * (by - ay)
                pts.append((cx + c * lx - s * ly, cy + s * lx + c * ly))
    else:
        cx, cy, r, _ = shape
        n = max(8, int(2 * math.pi * r / step))
        pts = [(cx + r * math.cos(2 * math.pi * i / n), cy + r * math.sin(2 * math.pi * i / n)) for i in range(n)]
    return pts


def obstacle_groups(rects, circles, gap):
    """The world's obstacles (walls excepted) grouped when less than `gap` apart — what the robot
    cannot pass between is one obstacle to go round (a bay of boxes): lists of (rects, circles)."""
    shapes = [r for r in rects if r[5] != "wall"] + list(circles)
    parent = list(range(len(shapes)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    outlines = [_boundary(s) for s in shapes]
    for i in range(len(shapes)):
        for j in range(i + 1, len(shapes)):
            rj = [shapes[j]] if len(shapes[j]) == 6 else []
            cj = [shapes[j]] if len(shapes[j]) == 4 else []
            if min(distance_to_geometry(x, y, rj, cj) for x, y in outlines[i]) < gap:
                parent[find(i)] = find(j)
    groups = {}
    for i, s in enumerate(shapes):
        g = groups.setdefault(find(i), ([], []))
        (g[0] if len(s) == 6 else g[1]).append(s)
    return list(groups.values())


def _pose_at(gt_path, t):
    best = None
    for p in gt_path:
        if best is None or abs(p[0] - t) < abs(best[0] - t):
            best = p
    return best


def loop_measures(r, world_file, goal=None):
    """Adds avoidance_episodes, max_episodes_one_obstacle, livelock, time_per_metre and model_free_steps
    (times the navigator stepped model-free out of a concavity) to `r`."""
    _, rects, circles, radius = load_geometry(world_file)
    groups = obstacle_groups(rects, circles, 2 * radius)
    counts = [0] * len(groups)
    episodes = 0
    gt = r.get("gt_path") or []
    for e in r.get("events") or []:
        if e.get("kind") != "transition" or "-> COLLISION_AVOIDANCE" not in e.get("text", ""):
            continue
        episodes += 1
        p = _pose_at(gt, e["t"])
        if p is None or not groups:
            continue
        d = [distance_to_geometry(p[1], p[2], g[0], g[1]) for g in groups]
        counts[d.index(min(d))] += 1
    r["avoidance_episodes"] = episodes
    r["model_free_steps"] = sum(1 for e in r.get("events") or [] if e.get("kind") == "model-free")
    r["max_episodes_one_obstacle"] = max(counts) if counts else 0
    r["livelock"] = r["max_episodes_one_obstacle"] > LIVELOCK_EPISODES
    goal = goal or r.get("goal")
    if gt and goal:
        straight = math.hypot(goal[0] - gt[0][1], goal[1] - gt[0][2])
        r["time_per_metre"] = r.get("time", float("nan")) / straight if straight > 0.1 else float("nan")
    else:
        r["time_per_metre"] = float("nan")
    return r
