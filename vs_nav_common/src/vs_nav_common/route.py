"""A route: the waypoints vs_nav drives through in order, each a reference folder (as
capture_reference writes it, read by reference.py), how the route passes it and where it lies
from the waypoint before, as the odometry measured it when the route was taught. One YAML
file (capture_reference --route FILE --append writes it; editable by hand; the format field
by field: docs/robot.md, "Routes"):

    start_odom: [x, y, yaw_deg]       # optional: the odometry where teaching started
    waypoints:
      - reference: room1              # the folder: relative to this file's folder, or absolute
        mode: stop                    # stop | pass (default stop)
        from_previous: [x, y, yaw_deg]  # m, m, DEGREES, in the previous waypoint's frame
        switch_distance: 0.6          # m, pass only, [0, 3]
        switch_ratio: 0.8             # pass only, [0, 2]: also hand over once the poster looks
                                      #   this large against its reference (linear size)
        position_tolerance: 0.0       # m, stop only, [0, 0.5]
        heading_tolerance: 0.0        # rad, stop only, [0, 0.5]
        name: hall                    # default: the folder's name
        taught_odom: [x, y, yaw_deg]  # the odometry at capture (the next append's origin)

load() checks everything before it returns (a route is never started half-valid): every
error names the file, the waypoint (0-based, as the action's feedback and failed_waypoint)
and the field. send_goal --route reads it and to_goal() makes the action's goal."""
import math
import os
from dataclasses import dataclass, field
from typing import List, Optional

import yaml

from vs_nav_common import reference

TOP_KEYS = ("start_odom", "waypoints")
WAYPOINT_KEYS = ("reference", "name", "mode", "from_previous", "switch_distance", "switch_ratio", "position_tolerance",
                 "heading_tolerance", "taught_odom")
MODES = ("stop", "pass")
MAX_TOLERANCE = 0.5  # m / rad: the navigator's goal check (vs_nav_control goal_session.cpp)
MAX_SWITCH_DISTANCE = 3.0  # m: the navigator's route check (vs_nav_control route_session.cpp)
MAX_SWITCH_RATIO = 2.0  # the same's kMaxSwitchRatio
MAX_LEG = 100.0  # m: from_previous farther is refused there too
MIN_IMAGE = (64, 48)  # px, the navigator's smallest reference (goal_session.cpp)
HEADER = ("# a vs_nav route (written by capture_reference --route; editable by hand): the waypoints in order.\n"
          "# The format field by field: docs/robot.md, \"Routes\". from_previous, taught_odom, start_odom:\n"
          "# [x m, y m, yaw DEGREES].\n")


class _Dumper(yaml.SafeDumper):
    """Block mappings, flow lists: `from_previous: [0.5, 1.2, 90.0]` under `- reference: ...`."""


_Dumper.add_representer(list, lambda d, v: d.represent_sequence(
    "tag:yaml.org,2002:seq", v, flow_style=not any(isinstance(x, (dict, list)) for x in v)))


class RouteError(ValueError):
    """A route file that cannot be used; `errors` holds every reason, one line each
    ("FILE: waypoint K (NAME): FIELD: why"), and the message is those lines."""

    def __init__(self, errors):
        self.errors = [errors] if isinstance(errors, str) else list(errors)
        super().__init__("\n".join(self.errors))


@dataclass
class Waypoint:
    name: str
    folder: str                      # absolute
    image: object                    # BGR numpy array
    region: List[float]              # px, TL TR BR BL; [] the whole image
    poster_size: List[float]         # m, [w, h]; [] not given
    mode: str = "stop"               # "stop" | "pass"
    from_previous: Optional[List[float]] = None  # [x m, y m, yaw deg]; None unknown
    switch_distance: float = 0.0     # m, pass; 0 the navigator's default
    switch_ratio: float = 0.0        # pass: the poster's image size against its reference's; 0 not used
    position_tolerance: float = 0.0  # m, stop; 0 the navigator's
    heading_tolerance: float = 0.0   # rad, stop; 0 the navigator's
    taught_odom: Optional[List[float]] = field(default=None)  # [x m, y m, yaw deg] at capture; None unknown


# ---- poses [x, y, yaw_deg] -------------------------------------------------------------------

def yaw_of(q):
    """The yaw (rad) of a quaternion with fields x, y, z, w (geometry_msgs/Quaternion)."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def relative(a, b):
    """Pose b in pose a's frame, inverse(a) * b; both and the result [x, y, yaw_deg] (yaw in (-180, 180])."""
    th = math.radians(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    c, s = math.cos(th), math.sin(th)
    dyaw = math.degrees(math.atan2(math.sin(math.radians(b[2] - a[2])), math.cos(math.radians(b[2] - a[2]))))
    return [c * dx + s * dy, -s * dx + c * dy, dyaw]


def compose(a, b):
    """a * b: pose b (in a's frame) in a's parent frame; [x, y, yaw_deg] (yaw in (-180, 180])."""
    th = math.radians(a[2])
    c, s = math.cos(th), math.sin(th)
    yaw = math.radians(a[2] + b[2])
    return [a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1],
            math.degrees(math.atan2(math.sin(yaw), math.cos(yaw)))]


# ---- checks -----------------------------------------------------------------------------------

def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _pose_problem(v):
    """'' when v is [x, y, yaw_deg], 3 finite numbers, else why not."""
    if isinstance(v, (list, tuple)) and len(v) == 3 and all(_is_number(x) for x in v):
        return ""
    return "must be [x m, y m, yaw degrees], 3 finite numbers, got %r" % (v,)


def _label(entry, k):
    """'waypoint K (NAME)' for the error lines: the name, else the folder's name."""
    name = None
    if isinstance(entry, dict):
        if isinstance(entry.get("name"), (str, int, float)) and not isinstance(entry.get("name"), bool) and \
                str(entry.get("name")):
            name = str(entry["name"])
        elif isinstance(entry.get("reference"), str) and entry["reference"].strip():
            name = os.path.basename(os.path.normpath(entry["reference"]))
    return "waypoint %d (%s)" % (k, name or "?")


def _folder_of(ref, base):
    return os.path.abspath(os.path.join(base, os.path.expanduser(ref)))


def _check_entry(path, entry, k, base, load_reference=True):
    """(Waypoint or None, [error lines]) for waypoint k's mapping `entry` of route file `path`
    (its folder `base`). Without load_reference, the reference folder is neither required nor
    read (the fields of a waypoint about to be captured)."""
    where = "%s: %s" % (path, _label(entry, k))
    if not isinstance(entry, dict):
        return None, ["%s: must be a mapping (reference: FOLDER, mode: stop, ...), got %r" % (where, entry)]
    errors = []

    def bad(fieldname, why):
        errors.append("%s: %s: %s" % (where, fieldname, why))

    for key in entry:
        if key not in WAYPOINT_KEYS:
            bad(key, "unknown key (known: %s)" % ", ".join(WAYPOINT_KEYS))
    mode = entry.get("mode", "stop")
    if mode not in MODES:
        bad("mode", "must be stop or pass, got %r" % (mode,))
        mode = None
    name = entry.get("name")
    if "name" in entry and (not isinstance(name, (str, int, float)) or isinstance(name, bool) or not str(name)):
        bad("name", "must be a non-empty text (omit it for the folder's name), got %r" % (name,))
        name = None
    from_previous = entry.get("from_previous")
    if from_previous is not None:
        why = _pose_problem(from_previous)
        if why:
            bad("from_previous", why + " (omit it when unknown)")
            from_previous = None
        elif math.hypot(from_previous[0], from_previous[1]) > MAX_LEG:
            bad("from_previous", "%.1f m away: more than %.0f m from the previous waypoint"
                % (math.hypot(from_previous[0], from_previous[1]), MAX_LEG))
            from_previous = None
        else:
            from_previous = [float(v) for v in from_previous]
    elif "from_previous" in entry:
        pass  # `from_previous:` with nothing: unknown, as omitted
    taught = entry.get("taught_odom")
    if taught is not None:
        why = _pose_problem(taught)
        if why:
            bad("taught_odom", why)
            taught = None
        else:
            taught = [float(v) for v in taught]
    values = {}
    for key, only, hi, unit in (("switch_distance", "pass", MAX_SWITCH_DISTANCE, "m"),
                                ("switch_ratio", "pass", MAX_SWITCH_RATIO, "(of the reference's size)"),
                                ("position_tolerance", "stop", MAX_TOLERANCE, "m"),
                                ("heading_tolerance", "stop", MAX_TOLERANCE, "rad")):
        values[key] = 0.0
        if key not in entry:
            continue
        v = entry[key]
        if mode is not None and mode != only:
            bad(key, "only for a %s waypoint (this one is %s)" % (only, mode))
        elif not _is_number(v) or v < 0 or v > hi:
            bad(key, "must be a number in [0, %s] %s (0: the navigator's default), got %r" % (hi, unit, v))
        else:
            values[key] = float(v)
    ref = entry.get("reference")
    folder, image, region, size = None, None, [], []
    if not load_reference:
        pass
    elif "reference" not in entry or ref is None:
        bad("reference", "missing (the waypoint's reference folder, as capture_reference writes it)")
    elif not isinstance(ref, str) or not ref.strip():
        bad("reference", "must be a folder's path, got %r" % (ref,))
    else:
        folder = _folder_of(ref, base)
        if not os.path.isdir(folder):
            bad("reference", "%s is not a folder (reference.png + reference.yaml, as capture_reference writes)"
                % folder)
        elif not os.path.isfile(os.path.join(folder, "reference.yaml")):
            bad("reference", "%s has no reference.yaml (a folder as capture_reference writes)" % folder)
        else:
            try:
                image, region, size = reference.load(folder)
            except reference.ReferenceError as e:
                bad("reference", str(e))
            if image is not None:
                h, w = image.shape[:2]
                meta = os.path.join(folder, "reference.yaml")
                if w < MIN_IMAGE[0] or h < MIN_IMAGE[1]:
                    bad("reference", "the image is %dx%d, smaller than %dx%d" % (w, h, MIN_IMAGE[0], MIN_IMAGE[1]))
                why = reference.check_region(region, w, h)
                if why:
                    bad("region", "%s (in %s)" % (why, meta))
                why = reference.check_poster_size(size)
                if why:
                    bad("poster_size", "%s (in %s)" % (why, meta))
    if errors:
        return None, errors
    return Waypoint(name=str(name) if name is not None else (os.path.basename(folder) if folder else ""),
                    folder=folder or "", image=image, region=list(region), poster_size=list(size), mode=mode,
                    from_previous=from_previous, switch_distance=values["switch_distance"],
                    switch_ratio=values["switch_ratio"],
                    position_tolerance=values["position_tolerance"], heading_tolerance=values["heading_tolerance"],
                    taught_odom=taught), []


def _read(path, missing_ok=False):
    """The route file's top-level mapping, its structure checked (not its waypoints);
    {} when the file is absent and missing_ok."""
    if missing_ok and not os.path.exists(path):
        return {}
    try:
        with open(path, encoding="utf-8") as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        raise RouteError("%s: cannot read the route file: %s" % (path, e.strerror or e))
    except UnicodeDecodeError as e:
        raise RouteError("%s: not UTF-8 text: %s" % (path, e))
    except yaml.YAMLError as e:
        raise RouteError("%s: not YAML: %s" % (path, str(e).replace("\n", " ")))
    if doc is None:
        doc = {}
    if not isinstance(doc, dict):
        raise RouteError("%s: a route must be a mapping with a `waypoints:` list, got %s" % (path, type(doc).__name__))
    errors = ["%s: %s: unknown key (known: %s)" % (path, k, ", ".join(TOP_KEYS)) for k in doc if k not in TOP_KEYS]
    if doc.get("start_odom") is not None and _pose_problem(doc["start_odom"]):
        errors.append("%s: start_odom: %s" % (path, _pose_problem(doc["start_odom"])))
    wps = doc.get("waypoints")
    if wps is not None and not isinstance(wps, list):
        errors.append("%s: waypoints: must be a list of waypoints (- reference: FOLDER ...), got %r" % (path, wps))
    if errors:
        raise RouteError(errors)
    return doc


def _check_all(path, doc, complete):
    """Every waypoint of `doc` checked; the Waypoints. `complete`: a route to drive (at least one
    waypoint, the last one stop), else one being taught (a pass waypoint may be the last so far)."""
    base = os.path.dirname(os.path.abspath(path))
    entries = doc.get("waypoints") or []
    errors, out = [], []
    if complete and not entries:
        errors.append("%s: waypoints: no waypoints (a route needs at least one: - reference: FOLDER)" % path)
    for k, e in enumerate(entries):
        w, errs = _check_entry(path, e, k, base)
        errors += errs
        out.append(w)
    if complete and entries and out[-1] is not None and out[-1].mode != "stop":
        errors.append("%s: %s: mode: the last waypoint must be stop (a route ends standing at its last waypoint)"
                      % (path, _label(entries[-1], len(entries) - 1)))
    if errors:
        raise RouteError(errors)
    return out


def load(path):
    """The route's Waypoints, every one checked (RouteError with every reason otherwise)."""
    path = os.path.expanduser(path)
    return _check_all(path, _read(path), complete=True)


# ---- writing ----------------------------------------------------------------------------------

def _entry_of(w, base):
    """A waypoint's mapping as the file holds it, from a Waypoint or a mapping; the reference
    relative to `base` when the folder is under it."""
    if isinstance(w, Waypoint):
        e = {"reference": w.folder}
        if w.name and w.name != os.path.basename(w.folder):
            e["name"] = w.name
        e["mode"] = w.mode
        if w.from_previous is not None:
            e["from_previous"] = list(w.from_previous)
        for key in ("switch_distance", "switch_ratio", "position_tolerance", "heading_tolerance"):
            if getattr(w, key):
                e[key] = getattr(w, key)
        if w.taught_odom is not None:
            e["taught_odom"] = list(w.taught_odom)
    elif isinstance(w, dict):
        e = dict(w)
    else:
        raise RouteError("a waypoint to write must be a Waypoint or a mapping, got %r" % (w,))
    ref = e.get("reference")
    if isinstance(ref, str) and ref.strip():
        folder = _folder_of(ref, base)
        under = os.path.commonpath([folder, base]) == base
        e["reference"] = os.path.relpath(folder, base) if under else folder
    for key in ("from_previous", "taught_odom"):
        if isinstance(e.get(key), (list, tuple)) and not _pose_problem(e[key]):
            e[key] = [round(float(e[key][0]), 4), round(float(e[key][1]), 4), round(float(e[key][2]), 3)]
    order = {k: i for i, k in enumerate(WAYPOINT_KEYS)}
    return dict(sorted(e.items(), key=lambda kv: order.get(kv[0], len(order))))


def write(path, entries, start_odom=None):
    """Writes the route file (atomically: the old one stays when a waypoint is refused).
    `entries`: Waypoints or mappings of the file's keys (reference: a folder, absolute or
    relative to the route file's folder). Every waypoint is checked as load() does, except
    that the route may be one being taught: no waypoint yet, or a pass one last."""
    path = os.path.expanduser(path)
    base = os.path.dirname(os.path.abspath(path))
    doc = {}
    if start_odom is not None:
        why = _pose_problem(start_odom)
        if why:
            raise RouteError("%s: start_odom: %s" % (path, why))
        doc["start_odom"] = [round(float(start_odom[0]), 4), round(float(start_odom[1]), 4),
                             round(float(start_odom[2]), 3)]
    doc["waypoints"] = [_entry_of(w, base) for w in entries]
    _check_all(path, doc, complete=False)
    os.makedirs(base, exist_ok=True)
    tmp = path + ".tmp%d" % os.getpid()
    try:
        with open(tmp, "w") as f:
            f.write(HEADER)
            yaml.dump(doc, f, Dumper=_Dumper, default_flow_style=False, sort_keys=False)
        os.replace(tmp, path)
    except OSError as e:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise RouteError("%s: cannot write the route file: %s" % (path, e.strerror or e))


def append(path, folder, from_previous=None, mode="stop", **fields):
    """Adds the waypoint `folder` (a reference folder) at the end of route file `path`
    (created when absent) and rewrites it; the others are kept as they are. `fields`: the
    file's other waypoint keys (name, switch_distance, position_tolerance, heading_tolerance,
    taught_odom). Returns the new Waypoint (its index: len(load...) - 1)."""
    path = os.path.expanduser(path)
    doc = _read(path, missing_ok=True)
    entry = {"reference": os.path.abspath(os.path.expanduser(folder)), "mode": mode}
    if from_previous is not None:
        entry["from_previous"] = list(from_previous)
    entry.update(fields)
    entries = list(doc.get("waypoints") or []) + [entry]
    write(path, entries, doc.get("start_odom"))
    return _check_all(path, _read(path), complete=False)[-1]


def check_new(path, mode="stop", **fields):
    """Checks, before a capture, that a waypoint with these fields could be appended to `path`
    (the file, when present, readable and its waypoints valid); RouteError otherwise. Returns
    the index the new waypoint would have."""
    path = os.path.expanduser(path)
    doc = _read(path, missing_ok=True)
    entries = doc.get("waypoints") or []
    _check_all(path, doc, complete=False)
    entry = dict(fields, mode=mode)
    _, errors = _check_entry(path, entry, len(entries), os.path.dirname(os.path.abspath(path)), load_reference=False)
    if errors:
        raise RouteError(errors)
    return len(entries)


def set_start(path, odom):
    """Records `start_odom` ([x, y, yaw_deg]: the odometry where the route will start) in the
    route file (created when absent). Refused once the route has waypoints (the first one's
    from_previous was measured from the start already recorded, or from none)."""
    path = os.path.expanduser(path)
    doc = _read(path, missing_ok=True)
    entries = doc.get("waypoints") or []
    if entries:
        raise RouteError("%s: start_odom: the route has %d waypoint(s) already: the start is recorded before the "
                         "first one (or edit from_previous of waypoint 0 by hand)" % (path, len(entries)))
    write(path, entries, odom)


def from_previous_now(path, odom):
    """(from_previous or None, where it is measured from) for a waypoint captured now, the robot's
    odometry `odom` [x, y, yaw_deg]: inverse(origin) * odom, the origin the previous waypoint's
    taught_odom, or start_odom for the first. None when that origin is not known."""
    path = os.path.expanduser(path)
    doc = _read(path, missing_ok=True)
    entries = doc.get("waypoints") or []
    if entries:
        last = entries[-1] if isinstance(entries[-1], dict) else {}
        origin = last.get("taught_odom")
        what = "waypoint %d's taught_odom" % (len(entries) - 1)
    else:
        origin = doc.get("start_odom")
        what = "start_odom"
    if origin is None or _pose_problem(origin):
        return None, what
    return relative([float(v) for v in origin], odom), what


# ---- the action's goal ------------------------------------------------------------------------

def to_goal(waypoints):
    """vs_nav_msgs/NavigateRouteGoal for the Waypoints (images bgr8, from_previous in radians)."""
    from cv_bridge import CvBridge
    from vs_nav_msgs.msg import NavigateRouteGoal, RouteWaypoint
    bridge = CvBridge()
    goal = NavigateRouteGoal()
    for w in waypoints:
        m = RouteWaypoint()
        m.name = w.name
        m.reference = bridge.cv2_to_imgmsg(w.image, "bgr8")
        m.region = [float(v) for v in w.region]
        m.poster_size = [float(v) for v in w.poster_size]
        m.mode = RouteWaypoint.PASS if w.mode == "pass" else RouteWaypoint.STOP
        m.from_previous = [] if w.from_previous is None else \
            [float(w.from_previous[0]), float(w.from_previous[1]), math.radians(w.from_previous[2])]
        m.switch_distance = float(w.switch_distance)
        m.switch_ratio = float(w.switch_ratio)
        m.position_tolerance = float(w.position_tolerance)
        m.heading_tolerance = float(w.heading_tolerance)
        goal.waypoints.append(m)
    return goal
