"""The simulator's world file (vs_nav_sim/README.md, "World files") as plain objects: walls,
posters, boxes, cylinders, the robot, the floor. The simulator reads the same files in C++
(include/vs_nav_sim/world.h, src/core/world.cpp); every default below is world.h's and
world.cpp's, and test/test_world_format.py holds them to it. As there, unknown keys are
errors and an error names the file and the field. Values are kept as the file gives them
(degrees, ints as ints): what computes with them computes with the file's numbers."""
import math
import os
from dataclasses import MISSING, dataclass, field, fields

import yaml


class WorldError(ValueError):
    """A world or scenario file that cannot be used: the message names the file and the field."""


def _spec(kind, default=MISSING, key=None):
    """A field of the format: how it is read (`kind`), its default (none: required), its
    key in the file when that is not the field's name."""
    return field(default=default, metadata={"kind": kind, "key": key})


@dataclass
class Wall:
    start: list = _spec("xy", key="from")  # m, map: the wall's centre line
    end: list = _spec("xy", key="to")
    height: float = _spec("length", 2.5)
    thickness: float = _spec("length", 0.1)
    color: list = _spec("color", (0.85, 0.84, 0.80))
    texture: str = _spec("texture", "")  # "", "noise" or an image (resolved)
    texture_size: float = _spec("length", 1.0)


@dataclass
class Poster:
    image: str = _spec("path")
    center: list = _spec("xyz")  # m, map: the printed face's centre
    yaw_deg: float = _spec("number")  # where the printed face looks
    width: float = _spec("length")
    height: float = _spec("length")


@dataclass
class Box:
    center: list = _spec("xy")
    size: list = _spec("size")  # sx, sy, sz (m)
    yaw_deg: float = _spec("number", 0.0)
    color: list = _spec("color", (0.8, 0.5, 0.2))


@dataclass
class Cylinder:
    center: list = _spec("xy")
    radius: float = _spec("length")
    height: float = _spec("length")
    color: list = _spec("color", (0.8, 0.5, 0.2))


@dataclass
class Robot:
    start: list = _spec("pose")  # [x, y, yaw_deg]
    radius: float = _spec("length", 0.25)  # the collision disc
    height: float = _spec("length", 1.0)


@dataclass
class Floor:
    color: list = _spec("color", (0.55, 0.52, 0.48))
    texture: str = _spec("texture", "")
    texture_size: float = _spec("length", 1.0)


OBSTACLE_TYPES = {"box": Box, "cylinder": Cylinder}


@dataclass
class World:
    name: str
    robot: Robot
    file: str = ""  # absolute, when read from a file
    seed: int = 0
    walls: list = field(default_factory=list)
    posters: list = field(default_factory=list)
    obstacles: list = field(default_factory=list)  # Box and Cylinder in the file's order (indices count)
    floor: Floor = field(default_factory=Floor)
    background: list = (0.80, 0.82, 0.85)  # what the cameras see where nothing is


class _Reader:
    """Reads one file's values, failing with the file and the field (as world.cpp's Ctx)."""

    def __init__(self, origin, base_dir):
        self.origin, self.base = origin, base_dir

    def fail(self, where, what):
        raise WorldError("%s: %s: %s" % (self.origin, where or "(top level)", what))

    def number(self, v, where):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            self.fail(where, "must be a number, got %r" % (v,))
        if not math.isfinite(v):
            self.fail(where, "must be finite")
        return v

    def numbers(self, v, n, where):
        if not isinstance(v, list) or len(v) != n:
            self.fail(where, "must be a list of %d numbers" % n)
        return [self.number(x, "%s[%d]" % (where, i)) for i, x in enumerate(v)]

    def positive(self, v, where):
        if not self.number(v, where) > 0:
            self.fail(where, "must be > 0, got %r" % (v,))
        return v

    def path(self, v, where):
        if not isinstance(v, str) or not v:
            self.fail(where, "must be an image file's path")
        return v if os.path.isabs(v) else os.path.normpath(os.path.join(self.base, v))

    def value(self, kind, v, where):
        if kind == "number":
            return self.number(v, where)
        if kind == "length":
            return self.positive(v, where)
        if kind in ("xy", "xyz", "pose"):
            return self.numbers(v, {"xy": 2, "xyz": 3, "pose": 3}[kind], where)
        if kind == "size":
            return [self.positive(x, "%s[%d]" % (where, i)) for i, x in enumerate(self.numbers(v, 3, where))]
        if kind == "color":
            c = self.numbers(v, 3, where)
            if not all(0.0 <= x <= 1.0 for x in c):
                self.fail(where, "must be in [0, 1]")
            return c
        if kind == "texture" and v in ("noise", ""):
            return v
        return self.path(v, where)  # an image: "path" or "texture"

    def mapping(self, doc, where, allowed):
        if not isinstance(doc, dict):
            self.fail(where, "must be a mapping")
        for k in doc:
            if k not in allowed:
                self.fail(_join(where, str(k)), "unknown key (allowed: %s)" % ", ".join(sorted(allowed)))

    def read(self, cls, doc, where, extra=()):
        """An instance of one of the format's dataclasses from its mapping; `extra`: keys
        allowed beside its fields (an obstacle's type)."""
        specs = {f.metadata["key"] or f.name: f for f in fields(cls)}
        self.mapping(doc, where, set(specs) | set(extra))
        values = {}
        for key, f in specs.items():
            if key in doc:
                values[f.name] = self.value(f.metadata["kind"], doc[key], _join(where, key))
            elif f.default is MISSING:
                self.fail(_join(where, key), "missing")
        return cls(**values)

    def items(self, doc, key):
        v = doc.get(key)
        if v is not None and not isinstance(v, list):
            self.fail(key, "must be a list")
        return list(enumerate(v or []))


def _join(a, b):
    return "%s.%s" % (a, b) if a else b


def read_document(path):
    """A world (or scenario) file's YAML mapping, as it is; errors name the file."""
    try:
        with open(path, encoding="utf-8") as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        raise WorldError("%s: cannot open: %s" % (path, e.strerror))
    except UnicodeDecodeError as e:
        raise WorldError("%s: not UTF-8 text: %s" % (path, e))
    except yaml.YAMLError as e:
        raise WorldError("%s: YAML does not parse: %s" % (path, e))
    if not isinstance(doc, dict):
        raise WorldError("%s: (top level): must be a mapping" % path)
    return doc


def parse_world(doc, origin, base_dir):
    """A World from a world file's mapping; `origin` names it in errors, relative image
    paths are resolved against `base_dir`."""
    r = _Reader(origin, base_dir)
    r.mapping(doc, "", {"name", "seed", "walls", "posters", "obstacles", "robot", "floor", "background"})
    name = doc.get("name")
    if not isinstance(name, str) or not name:
        r.fail("name", "missing")
    if "robot" not in doc:
        r.fail("robot", "missing")
    w = World(name=name, robot=r.read(Robot, doc["robot"], "robot"))
    if "seed" in doc:
        w.seed = r.number(doc["seed"], "seed")
        if not 0 <= w.seed <= 2 ** 53 or w.seed != math.floor(w.seed):
            r.fail("seed", "must be a non-negative integer (at most 2^53)")
    for i, n in r.items(doc, "walls"):
        wall = r.read(Wall, n, "walls[%d]" % i)
        if math.hypot(wall.end[0] - wall.start[0], wall.end[1] - wall.start[1]) < 1e-3:
            r.fail("walls[%d]" % i, "from and to are the same point")
        w.walls.append(wall)
    w.posters = [r.read(Poster, n, "posters[%d]" % i) for i, n in r.items(doc, "posters")]
    for i, n in r.items(doc, "obstacles"):
        where = "obstacles[%d]" % i
        if not isinstance(n, dict):
            r.fail(where, "must be a mapping")
        if "type" not in n:
            r.fail(where + ".type", "missing (box or cylinder)")
        if not isinstance(n["type"], str) or n["type"] not in OBSTACLE_TYPES:
            r.fail(where + ".type", "unknown obstacle type %r (box or cylinder)" % (n["type"],))
        w.obstacles.append(r.read(OBSTACLE_TYPES[n["type"]], n, where, extra=("type",)))
    if "floor" in doc:
        w.floor = r.read(Floor, doc["floor"], "floor")
    if "background" in doc:
        w.background = r.value("color", doc["background"], "background")
    return w


def load_world(path):
    """Reads and checks a world file (relative paths inside are relative to it)."""
    w = parse_world(read_document(path), path, os.path.dirname(os.path.abspath(path)))
    w.file = os.path.abspath(path)
    return w


def absolute_paths(doc, base_dir):
    """A world document's image paths made absolute (they are relative to its file): for a
    copy written elsewhere."""
    def fix(d, key):
        v = d.get(key)
        if isinstance(v, str) and v != "noise" and not os.path.isabs(v):
            d[key] = os.path.normpath(os.path.join(base_dir, v))
    for p in doc.get("posters", []) or []:
        fix(p, "image")
    for w in doc.get("walls", []) or []:
        fix(w, "texture")
    if isinstance(doc.get("floor"), dict):
        fix(doc["floor"], "texture")
    return doc
