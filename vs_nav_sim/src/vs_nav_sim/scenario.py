"""A navigation scenario (vs_nav_sim/README.md, "Scenario files"): a world, a start and a goal
or a route of waypoints, how the benchmark runs and randomizes it, the faults it injects. The simulator reads the same
files in C++ (include/vs_nav_sim/scenario.h, src/core/scenario.cpp: the defaults below are
its, held to it by test/test_world_format.py). Values are kept as the file gives them."""
import math
import os
import random
import re
from dataclasses import dataclass, field

from vs_nav_sim import geometry
from vs_nav_sim.world import WorldError, absolute_paths, load_world, read_document

UNKNOWN = "unknown"  # poster_size: no size is given, the tracker measures it
KEYS = {"name", "description", "world", "start", "goal", "route", "poster_size", "runs", "timeout_s", "randomize",
        "faults", "expect_stop_within_s"}
MODES = ("stop", "pass")  # a waypoint's mode; the first is the default
WAYPOINT_KEYS = {"pose", "mode", "switch_distance"}
RANDOMIZE = {"start": {"dx", "dy", "dyaw_deg"}, "obstacles": {"index", "dx", "dy"}}


@dataclass
class Scenario:
    world: str  # the world file
    start: list  # [x, y, yaw_deg] in map
    goal: list   # [x, y, yaw_deg]: where the reference is rendered (a route's: its last waypoint's pose)
    name: str = ""  # a file's: its name without .yaml unless it says
    file: str = ""  # absolute, when read from a file
    poster_size: object = None  # [w, h] m, UNKNOWN, or None (silent)
    runs: int = 10
    timeout_s: float = 180  # s of sim time
    randomize: dict = field(default_factory=dict)  # start: {dx, dy, dyaw_deg}, obstacles: [{index, dx, dy}]
    faults: list = field(default_factory=list)  # "SENSOR@S"
    # s: the run succeeds when the robot stands still this soon after the first fault, without
    # a collision (a fault vs_nav cannot drive through: its manager killed); None: reach the goal
    expect_stop_within_s: object = None
    description: str = ""
    # a route scenario's waypoints, in order, each {"pose": [x, y, yaw_deg], "mode": "stop" |
    # "pass", "switch_distance": m (0: the navigator's)}, every key present; [] for one goal
    route: list = field(default_factory=list)

    def goal_pose(self):
        """The goal as (x, y, yaw rad)."""
        return (self.goal[0], self.goal[1], math.radians(self.goal[2]))

    def is_route(self):
        """Whether the scenario is a route (`route:`) rather than a single goal."""
        return bool(self.route)

    def route_poses(self):
        """The poses to reach in order as (x, y, yaw rad): the route's waypoints, or the goal."""
        poses = [w["pose"] for w in self.route] if self.route else [self.goal]
        return [(x, y, math.radians(yaw)) for x, y, yaw in poses]


# SENSOR[:KIND[=VALUE]][@START][+DURATION] (the simulator's faults.h parses the same, and
# refuses what this lets through). A process fault (PROCESS_FAULTS) is the monitor's to do, not
# the simulator's: manager:kill, vs_nav's nodelet manager killed (SIGKILL)
FAULT_KINDS = {"silent": None, "drop": (0.0, 1.0), "delay": (0.0, 5.0), "outliers": (0.0, 1.0), "jump": None,
               "freeze": None, "resize": (0.1, 10.0), "kill": None}
FAULT_SENSORS = {"silent": ("camera", "stereo", "laser", "odom"), "drop": ("camera", "stereo", "laser", "odom"),
                 "delay": ("camera", "stereo", "laser", "odom"), "outliers": ("laser",), "jump": ("odom",),
                 "freeze": ("odom",), "resize": ("camera",), "kill": ("manager",)}
PROCESS_FAULTS = ("manager:kill",)


def is_process_fault(what):
    """Whether a fault's `what` (fault()'s first) is a process fault, the monitor's to do."""
    return what.split("+")[0] in PROCESS_FAULTS
_FAULT = re.compile(r"^(?P<what>(?P<sensor>[a-z_]+)(:(?P<kind>[a-z]+)(=(?P<value>[^@+]+))?)?)"
                    r"(@(?P<start>[^+]+))?(?P<dur>\+[^+]+)?$")


def fault(text):
    """(what, start s) from "SENSOR[:KIND[=VALUE]][@START][+DURATION]": what (the text
    without @START, as the simulator's inject_fault takes it) begins START s into the run.
    "camera@9": the camera silent from 9 s, for good (vs_nav_sim/README.md, "Faults")."""
    m = _FAULT.match(str(text).strip())
    if not m:
        raise WorldError("a fault is SENSOR[:KIND[=VALUE]][@START][+DURATION], got %r" % (text,))
    kind = m.group("kind") or "silent"
    if kind not in FAULT_KINDS:
        raise WorldError("fault %r: unknown kind %r (%s)" % (text, kind, ", ".join(FAULT_KINDS)))
    if m.group("sensor") not in FAULT_SENSORS[kind]:
        raise WorldError("fault %r: %s is for %s" % (text, kind, ", ".join(FAULT_SENSORS[kind])))
    rng = FAULT_KINDS[kind]
    if rng is None and m.group("value") is not None:
        raise WorldError("fault %r: %s takes no value" % (text, kind))
    if rng is not None:
        try:
            v = float(m.group("value"))
        except (TypeError, ValueError):
            raise WorldError("fault %r: %s needs =VALUE in [%g, %g]" % (text, kind, rng[0], rng[1])) from None
        if not (rng[0] <= v <= rng[1]) or (kind == "delay" and v <= 0):
            raise WorldError("fault %r: %s's VALUE must be in [%g, %g]" % (text, kind, rng[0], rng[1]))
    try:
        start = float(m.group("start")) if m.group("start") is not None else 0.0
        dur = float(m.group("dur")[1:]) if m.group("dur") else math.inf
    except ValueError:
        raise WorldError("fault %r: START and DURATION are numbers of seconds" % (text,)) from None
    if not (math.isfinite(start) and start >= 0) or not dur > 0:
        raise WorldError("fault %r: START must be >= 0 s and DURATION > 0 s" % (text,))
    return m.group("what") + (m.group("dur") or ""), start


def _pose(v, where):
    if not (isinstance(v, list) and len(v) == 3 and all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v)):
        raise WorldError("%s: must be [x, y, yaw_deg]" % where)
    return v


def _number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _waypoint(w, where):
    """One `route:` entry, normalized: [x, y, yaw_deg] is a stop; a mapping has pose, and
    optionally mode (stop or pass) and switch_distance (m >= 0, pass only)."""
    if isinstance(w, list):
        return {"pose": _pose(w, where), "mode": MODES[0], "switch_distance": 0.0}
    if not isinstance(w, dict):
        raise WorldError("%s: must be [x, y, yaw_deg] or {pose: [x, y, yaw_deg], mode, switch_distance}" % where)
    for k in w:
        if k not in WAYPOINT_KEYS:
            raise WorldError("%s: unknown key '%s'" % (where, k))
    if "pose" not in w:
        raise WorldError("%s.pose: missing" % where)
    mode = w.get("mode", MODES[0])
    if mode not in MODES:
        raise WorldError("%s.mode: must be stop or pass (got '%s')" % (where, mode))
    d = w.get("switch_distance", 0.0)
    if "switch_distance" in w:
        if mode != "pass":
            raise WorldError("%s.switch_distance: only a pass waypoint has one" % where)
        if not _number(d):
            raise WorldError("%s.switch_distance: must be a number (m)" % where)
        if not (math.isfinite(d) and d >= 0):
            raise WorldError("%s.switch_distance: must be a finite number >= 0 m" % where)
    return {"pose": _pose(w["pose"], where + ".pose"), "mode": mode, "switch_distance": float(d)}


def _route(r, path):
    if not (isinstance(r, list) and r):
        raise WorldError("%s: route: must be a list of at least one waypoint" % path)
    route = [_waypoint(w, "%s: route[%d]" % (path, i)) for i, w in enumerate(r)]
    if route[-1]["mode"] != "stop":
        raise WorldError("%s: route[%d].mode: the last waypoint must be a stop (a route ends stopping)" % (
            path, len(route) - 1))
    return route


def _randomize(r, path):
    """The randomize mapping, checked: its keys, the distances >= 0, each obstacle's index."""
    r = r or {}
    if not isinstance(r, dict):
        raise WorldError("%s: randomize: must be a mapping" % path)
    for k in r:
        if k not in RANDOMIZE:
            raise WorldError("%s: randomize: unknown key '%s'" % (path, k))
    if not isinstance(r.get("obstacles") or [], list):
        raise WorldError("%s: randomize.obstacles: must be a list of {index, dx, dy}" % path)
    parts = [("start", "randomize.start", r.get("start") or {})]
    parts += [("obstacles", "randomize.obstacles[%d]" % i, j) for i, j in enumerate(r.get("obstacles") or [])]
    for kind, where, d in parts:
        if not isinstance(d, dict):
            raise WorldError("%s: %s: must be a mapping" % (path, where))
        for k, v in d.items():
            if k not in RANDOMIZE[kind]:
                raise WorldError("%s: %s: unknown key '%s'" % (path, where, k))
            ok = isinstance(v, int) if k == "index" else (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0)
            if isinstance(v, bool) or not ok:
                raise WorldError("%s: %s.%s: must be %s" % (path, where, k,
                                                           "an index" if k == "index" else "a finite number >= 0"))
        if kind == "obstacles" and "index" not in d:
            raise WorldError("%s: %s.index: missing" % (path, where))
    return r


def parse_scenario(doc, path, base_dir):
    """A Scenario from a scenario file's mapping; `path` names it in errors, `world` is
    relative to `base_dir`."""
    if not isinstance(doc, dict):
        raise WorldError("%s: a scenario is a YAML mapping" % path)
    bad = set(doc) - KEYS
    if bad:
        raise WorldError("%s: unknown keys %s" % (path, sorted(str(k) for k in bad)))
    for k in ("world", "start"):
        if k not in doc:
            raise WorldError("%s: '%s' is required" % (path, k))
    if "goal" in doc and "route" in doc:
        raise WorldError("%s: give either 'goal' or 'route', not both" % path)
    if "goal" not in doc and "route" not in doc:
        raise WorldError("%s: 'goal' or 'route' is required" % path)
    route = _route(doc["route"], path) if "route" in doc else []
    ps = doc.get("poster_size")
    if ps is not None and ps != UNKNOWN and not (
            isinstance(ps, list) and len(ps) == 2 and all(isinstance(v, (int, float)) and v > 0 for v in ps)):
        raise WorldError("%s: poster_size must be [width, height] in m or 'unknown'" % path)
    s = Scenario(name=doc.get("name") or "", world=os.path.normpath(os.path.join(base_dir, str(doc["world"]))),
                 start=_pose(doc["start"], path + ": start"),
                 goal=list(route[-1]["pose"]) if route else _pose(doc["goal"], path + ": goal"), route=route,
                 poster_size=ps, description=doc.get("description") or "",
                 randomize=_randomize(doc.get("randomize"), path), faults=doc.get("faults") or [])
    s.runs = doc.get("runs", s.runs)
    if not (isinstance(s.runs, int) and s.runs >= 1):
        raise WorldError("%s: runs must be >= 1" % path)
    s.timeout_s = doc.get("timeout_s", s.timeout_s)
    if not (isinstance(s.timeout_s, (int, float)) and s.timeout_s > 0):
        raise WorldError("%s: timeout_s must be > 0" % path)
    if not isinstance(doc.get("faults") or [], list):
        raise WorldError("%s: faults must be a list of SENSOR@SECONDS" % path)
    for i, f in enumerate(s.faults):
        try:
            what, _ = fault(f)
        except WorldError as e:
            raise WorldError("%s: faults[%d]: %s" % (path, i, e)) from None
        if is_process_fault(what) and "+" in what:
            raise WorldError("%s: faults[%d]: %s is for good (no +DURATION)" % (path, i, what.split("+")[0]))
    e = doc.get("expect_stop_within_s")
    if e is not None:
        if not (_number(e) and math.isfinite(e) and e > 0):
            raise WorldError("%s: expect_stop_within_s must be > 0 s" % path)
        if not s.faults:
            raise WorldError("%s: expect_stop_within_s needs a fault to stop after" % path)
        s.expect_stop_within_s = float(e)
    return s


def waypoint_views(s, w=None):
    """For each pose to reach (the route's waypoints, or the goal) the indices of the world's
    posters wholly in the camera's view there, unoccluded (geometry.posters_in_view)."""
    w = w or load_world(s.world)
    return [[i for i, _, _ in geometry.posters_in_view(w.posters, pose, world=w)] for pose in s.route_poses()]


def check_route_views(s, w=None):
    """A route scenario's references are posters: each waypoint must show exactly one poster
    wholly and unoccluded (none: nothing to servo on; two: which one is the reference?).
    Raises WorldError naming the file and the waypoint; a single goal is not checked."""
    if not s.is_route():
        return
    for k, seen in enumerate(waypoint_views(s, w)):
        if len(seen) != 1:
            raise WorldError("%s: route[%d]: the reference at %s must show exactly one poster wholly and "
                             "unoccluded, it shows %s" % (s.file or s.name, k, s.route[k]["pose"],
                                                         "none" if not seen else "posters %s" % seen))


def load_scenario(path):
    """Reads and checks a scenario file (a route's waypoints each showing one poster)."""
    s = parse_scenario(read_document(path), path, os.path.dirname(os.path.abspath(path)))
    s.file = os.path.abspath(path)
    s.name = s.name or os.path.splitext(os.path.basename(path))[0]
    check_route_views(s)
    return s


def scenario_files(paths):
    """Scenario files from files and directories (a directory's *.yaml, sorted by name)."""
    files = []
    for p in paths:
        if os.path.isdir(p):
            files += sorted(os.path.join(p, f) for f in os.listdir(p) if f.endswith(".yaml"))
        else:
            files.append(p)
    return files


def goal_poster_size(s):
    """The poster size the goal gives ([w, h] m, or None) and where it comes from: the
    scenario's; silent, the size of the world's poster the reference shows."""
    if s.poster_size == UNKNOWN:
        return None, "not given"
    if s.poster_size is not None:
        return list(s.poster_size), "the scenario"
    w = load_world(s.world)
    seen = geometry.poster_in_view(w.posters, s.goal_pose(), world=w)
    if seen is None:
        return None, "not given (no poster wholly in the reference view)"
    i, p, _ = seen
    return [p.width, p.height], "the world's poster %d seen in the reference" % i


def run_world(s, k, seed):
    """The world document of run k: the scenario's start, randomized from run 1 on (the start,
    and the obstacles the scenario names), seeded with `seed`; image paths absolute."""
    n = len(load_world(s.world).obstacles)  # checked: the copy is the simulator's to read
    for j in s.randomize.get("obstacles") or []:
        if not 0 <= j["index"] < n:
            raise WorldError("%s: randomize.obstacles: index %d but the world has %d obstacles" % (
                s.file, j["index"], n))
    rng = random.Random(seed)
    world = absolute_paths(read_document(s.world), os.path.dirname(s.world))
    r = s.randomize
    st = r.get("start", {}) or {}
    x, y, yaw = s.start
    if k > 0:  # run 0 is the nominal scenario
        x += rng.uniform(-1, 1) * st.get("dx", 0.0)
        y += rng.uniform(-1, 1) * st.get("dy", 0.0)
        yaw += rng.uniform(-1, 1) * st.get("dyaw_deg", 0.0)
        for j in r.get("obstacles", []) or []:
            o = world["obstacles"][j["index"]]
            o["center"] = [o["center"][0] + rng.uniform(-1, 1) * j.get("dx", 0.0),
                           o["center"][1] + rng.uniform(-1, 1) * j.get("dy", 0.0)]
    world["robot"] = dict(world.get("robot") or {}, start=[round(x, 4), round(y, 4), round(yaw, 3)])
    world["seed"] = seed
    return world
