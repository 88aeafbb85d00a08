"""A world's true geometry for the scorer (as include/vs_nav_sim/world_geometry.h for the C++
side): walls and boxes as rectangles, cylinders as circles, the distance of a point to them,
obstacles grouped as the robot must go round them, and what the forward camera sees of the
posters: in its frustum, facing it, and not hidden behind a wall or an obstacle (3-D: the
solids with their heights, as include/vs_nav_sim/visibility.h casts against the rendered
triangles)."""
import math
from collections import namedtuple

from vs_nav_sim.world import Box

Rect = namedtuple("Rect", "cx cy hx hy yaw name")  # half sizes, yaw rad; name "wall" or "obstacle[i]"
Circle = namedtuple("Circle", "cx cy r name")
Solid = namedtuple("Solid", "shape height")  # a Rect or a Circle standing on the floor, height m

SIGHT_MARGIN = 0.02  # m a line of sight stops short of its target (visibility.h's kSightMargin)

# the simulator's forward camera (config/simulator.yaml, camera: K, size, mounting height);
# test_world_format.py holds it to that file
CAMERA = {"fx": 554.0, "fy": 554.0, "cx": 319.5, "cy": 239.5, "width": 640, "height": 480, "z": 0.9}


def wrap(a):
    """An angle in [-pi, pi]."""
    return math.remainder(a, 2 * math.pi)


def shapes(world):
    """The rectangles (walls, then boxes) and circles (cylinders) of a World."""
    rects, circles = [], []
    for wall in world.walls:
        (x0, y0), (x1, y1) = wall.start, wall.end
        length = math.hypot(x1 - x0, y1 - y0)
        rects.append(Rect((x0 + x1) / 2, (y0 + y1) / 2, length / 2, wall.thickness / 2,
                          math.atan2(y1 - y0, x1 - x0), "wall"))
    for i, o in enumerate(world.obstacles):
        if isinstance(o, Box):
            rects.append(Rect(o.center[0], o.center[1], o.size[0] / 2, o.size[1] / 2, math.radians(o.yaw_deg),
                              "obstacle[%d]" % i))
        else:
            circles.append(Circle(o.center[0], o.center[1], o.radius, "obstacle[%d]" % i))
    return rects, circles


def distance(x, y, rects, circles, obstacles_only=False):
    """Signed distance (m, negative inside) from a point to the nearest shape; inf when none."""
    best = float("inf")
    for cx, cy, hx, hy, yaw, name in rects:
        if obstacles_only and name == "wall":
            continue
        c, s = math.cos(yaw), math.sin(yaw)
        lx, ly = c * (x - cx) + s * (y - cy), -s * (x - cx) + c * (y - cy)
        dx, dy = max(abs(lx) - hx, 0.0), max(abs(ly) - hy, 0.0)
        if abs(lx) <= hx and abs(ly) <= hy:
            d = -min(hx - abs(lx), hy - abs(ly))
        else:
            d = math.hypot(dx, dy)
        best = min(best, d)
    for cx, cy, r, _ in circles:
        best = min(best, math.hypot(x - cx, y - cy) - r)
    return best


def outline(shape, step=0.05):
    """Points along a Rect's or a Circle's outline, about `step` m apart."""
    if isinstance(shape, Rect):
        cx, cy, hx, hy, yaw, _ = shape
        c, s = math.cos(yaw), math.sin(yaw)
        corners = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
        pts = []
        for k in range(4):
            (ax, ay), (bx, by) = corners[k], corners[(k + 1) % 4]
            n = max(1, int(math.hypot(bx - ax, by - ay) / step))
            for i in range(n):
                u = i / n
                lx, ly = ax + u * (bx - ax), ay + u * (by - ay)
                pts.append((cx + c * lx - s * ly, cy + s * lx + c * ly))
        return pts
    cx, cy, r, _ = shape
    n = max(8, int(2 * math.pi * r / step))
    return [(cx + r * math.cos(2 * math.pi * i / n), cy + r * math.sin(2 * math.pi * i / n)) for i in range(n)]


def obstacle_groups(rects, circles, gap):
    """The obstacles (walls excepted) grouped when less than `gap` apart — what the robot
    cannot pass between is one obstacle to go round (a bay of boxes): lists of (rects, circles)."""
    found = [r for r in rects if r.name != "wall"] + list(circles)
    parent = list(range(len(found)))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    outlines = [outline(s) for s in found]
    for i in range(len(found)):
        for j in range(i + 1, len(found)):
            rj = [found[j]] if isinstance(found[j], Rect) else []
            cj = [found[j]] if isinstance(found[j], Circle) else []
            if min(distance(x, y, rj, cj) for x, y in outlines[i]) < gap:
                parent[root(i)] = root(j)
    groups = {}
    for i, s in enumerate(found):
        g = groups.setdefault(root(i), ([], []))
        (g[0] if isinstance(s, Rect) else g[1]).append(s)
    return list(groups.values())


def poster_corners(p):
    """A Poster's corners TL, TR, BR, BL (as a camera facing it sees them), map."""
    viewer = math.radians(p.yaw_deg) + math.pi
    rx, ry = math.sin(viewer), -math.cos(viewer)  # the viewer's right
    (cx, cy, cz), hw, hh = p.center, p.width / 2, p.height / 2
    return [(cx - hw * rx, cy - hw * ry, cz + hh), (cx + hw * rx, cy + hw * ry, cz + hh),
            (cx + hw * rx, cy + hw * ry, cz - hh), (cx - hw * rx, cy - hw * ry, cz - hh)]


def project(pose, point, camera=CAMERA):
    """Pixel of a map point in the forward camera of a robot at pose (x, y, yaw rad); None behind."""
    x, y, th = pose
    dx, dy, dz = point[0] - x, point[1] - y, point[2] - camera["z"]
    fwd = dx * math.cos(th) + dy * math.sin(th)
    left = -dx * math.sin(th) + dy * math.cos(th)
    if fwd <= 0.05:
        return None
    return (camera["cx"] - camera["fx"] * left / fwd, camera["cy"] - camera["fy"] * dz / fwd)


def solids(world):
    """The World's walls, boxes and cylinders as Solids (the footprint and the height): what
    can hide a poster."""
    rects, circles = shapes(world)
    heights = [wall.height for wall in world.walls] + [o.size[2] for o in world.obstacles if isinstance(o, Box)]
    return [Solid(r, h) for r, h in zip(rects, heights)] + \
        [Solid(c, o.height) for c, o in zip(circles, (o for o in world.obstacles if not isinstance(o, Box)))]


def _interval(lo, hi, p, d):
    """The parameters t with lo <= p + t d <= hi, as (t0, t1) (empty when t0 > t1)."""
    if abs(d) < 1e-15:
        return (-math.inf, math.inf) if lo <= p <= hi else (math.inf, -math.inf)
    a, b = (lo - p) / d, (hi - p) / d
    return (a, b) if a <= b else (b, a)


def blocks(solid, a, b):
    """Whether the segment a -> b (map points x, y, z) meets the solid."""
    d = [b[k] - a[k] for k in range(3)]
    t0, t1 = _interval(0.0, solid.height, a[2], d[2])
    t0, t1 = max(t0, 0.0), min(t1, 1.0)
    shape = solid.shape
    if isinstance(shape, Rect):
        c, s = math.cos(shape.yaw), math.sin(shape.yaw)
        px, py = a[0] - shape.cx, a[1] - shape.cy
        for lo_hi, p, q in ((shape.hx, c * px + s * py, c * d[0] + s * d[1]),
                            (shape.hy, -s * px + c * py, -s * d[0] + c * d[1])):
            u0, u1 = _interval(-lo_hi, lo_hi, p, q)
            t0, t1 = max(t0, u0), min(t1, u1)
    else:  # a vertical cylinder: |horizontal position - centre| <= r
        px, py = a[0] - shape.cx, a[1] - shape.cy
        qa = d[0] ** 2 + d[1] ** 2
        qb = 2 * (px * d[0] + py * d[1])
        qc = px ** 2 + py ** 2 - shape.r ** 2
        if qa < 1e-15:
            if qc > 0:
                return False
        else:
            disc = qb * qb - 4 * qa * qc
            if disc < 0:
                return False
            r = math.sqrt(disc)
            t0, t1 = max(t0, (-qb - r) / (2 * qa)), min(t1, (-qb + r) / (2 * qa))
    return t0 <= t1


def in_sight(solids_, eye, target, margin=SIGHT_MARGIN):
    """Nothing of `solids_` on the segment eye -> target, its last `margin` m excepted (the
    target's own surface, the wall a poster is mounted on); a target closer than that is."""
    length = math.dist(eye, target)
    if length <= margin:
        return True
    k = (length - margin) / length
    end = [eye[i] + k * (target[i] - eye[i]) for i in range(3)]
    return not any(blocks(sd, eye, end) for sd in solids_)


def poster_unoccluded(solids_, p, eye, margin=SIGHT_MARGIN):
    """The poster's four corners and its centre all in sight from eye."""
    return all(in_sight(solids_, eye, q, margin) for q in [tuple(p.center)] + poster_corners(p))


def posters_in_view(posters, pose, camera=CAMERA, world=None):
    """Every poster wholly in the forward camera's view from pose (x, y, yaw rad): its four
    corners in the image, its printed face towards the camera and, given the `world`,
    nothing of its walls and obstacles between the camera and its corners or centre — as
    (index, poster, area px²), in the posters' order (Simulation::posterCornersInView's rule)."""
    occluders = solids(world) if world is not None else []
    eye = (pose[0], pose[1], camera["z"])
    out = []
    for i, p in enumerate(posters):
        yaw = math.radians(p.yaw_deg)
        if (eye[0] - p.center[0]) * math.cos(yaw) + (eye[1] - p.center[1]) * math.sin(yaw) <= 0:
            continue  # seen from behind
        px = [project(pose, c, camera) for c in poster_corners(p)]
        if any(q is None or not (0 <= q[0] <= camera["width"] - 1 and 0 <= q[1] <= camera["height"] - 1) for q in px):
            continue
        if occluders and not poster_unoccluded(occluders, p, eye):
            continue
        area = 0.5 * abs(sum(px[k][0] * px[(k + 1) % 4][1] - px[(k + 1) % 4][0] * px[k][1] for k in range(4)))
        out.append((i, p, area))
    return out


def poster_in_view(posters, pose, camera=CAMERA, world=None):
    """The poster wholly in the forward camera's view from pose with the largest image
    (occlusion by the `world`'s walls and obstacles when it is given), as (index, poster,
    area px²), or None: the one the detector takes as the goal's when no region is given."""
    seen = posters_in_view(posters, pose, camera, world)
    return max(seen, key=lambda v: v[2]) if seen else None


def poster_findable(posters, pose, camera=CAMERA, world=None):
    """Some heading from pose's position shows a poster wholly (unoccluded when the `world`
    is given)."""
    for p in posters:
        bearing = math.atan2(p.center[1] - pose[1], p.center[0] - pose[0])
        if poster_in_view([p], (pose[0], pose[1], bearing), camera, world):
            return True
    return False
