#!/usr/bin/python3
"""The world and scenario files as the Python side reads them: every shipped file loads, the
defaults are the C++ reader's (parsed from world.h, world.cpp and scenario.h), the camera is
config/simulator.yaml's, a bad file is refused naming the file and the field, a run's world
is randomized within the scenario's bounds and repeatable."""
import dataclasses
import glob
import math
import os
import re
import sys
import tempfile
import unittest

import yaml

PKG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, os.path.join(PKG, "src"))
from vs_nav_sim import geometry, scenario, world  # noqa: E402
from vs_nav_sim.world import Box, Cylinder, Floor, Robot, Wall, WorldError  # noqa: E402

WORLDS = sorted(glob.glob(os.path.join(PKG, "worlds", "*.yaml")) +
                glob.glob(os.path.join(PKG, "test", "worlds", "*.yaml")) +
                glob.glob(os.path.join(PKG, "..", "vs_nav_obstacles", "test", "worlds", "*.yaml")))
SCENARIOS = sorted(glob.glob(os.path.join(PKG, "scenarios", "*.yaml")) + glob.glob(os.path.join(PKG, "scenarios", "faults", "*.yaml")) +
                   glob.glob(os.path.join(PKG, "test", "*.yaml")))


def source(name):
    return open(os.path.join(PKG, name)).read()


def members(header):
    """{struct: {member: default text}} of a header's `T name = v;` and `T name{a, b};`."""
    out = {}
    for struct, body in re.findall(r"^struct (\w+) \{(.*?)^\};", header, re.S | re.M):
        for name, v, braced in re.findall(r"^\s*[\w:]+\s+(\w+)\s*(?:=\s*([-\d.]+)|\{([-\d., ]+)\})\s*;", body, re.M):
            out.setdefault(struct, {})[name] = v or braced
    return out


def numbers(text):
    v = [float(x) for x in text.split(",")]
    return v[0] if len(v) == 1 else v


def default(cls, name):
    f = next(f for f in dataclasses.fields(cls) if f.name == name)
    return list(f.default) if isinstance(f.default, tuple) else f.default


def write(d, name, text):
    path = os.path.join(d, name)
    with open(path, "w") as f:
        f.write(text)
    return path


MINIMAL = "name: w\nrobot: {start: [0, 0, 0]}\n"


class WorldFormat(unittest.TestCase):
    def test_every_shipped_world_loads(self):
        self.assertGreaterEqual(len(WORLDS), 12)
        for f in WORLDS:
            w = world.load_world(f)
            self.assertTrue(w.name, f)
            self.assertEqual(w.file, os.path.abspath(f))
            for p in w.posters:
                self.assertTrue(os.path.isfile(p.image), "%s: %s" % (f, p.image))

    def test_every_shipped_scenario_loads_with_its_world(self):
        self.assertGreaterEqual(len(SCENARIOS), 12)
        for i, f in enumerate(SCENARIOS):
            s = scenario.load_scenario(f)
            self.assertEqual(s.name, os.path.splitext(os.path.basename(f))[0])
            self.assertTrue(os.path.isabs(s.world) and os.path.isfile(s.world), s.world)
            w = world.load_world(s.world)
            for j in s.randomize.get("obstacles") or []:
                self.assertLess(j["index"], len(w.obstacles), f)
            doc = scenario.run_world(s, 1, 1 + 1000 * i)
            world.parse_world(doc, f, "/")  # a run's world is a world

    def test_the_defaults_are_world_h_and_world_cpp(self):
        h = members(source("include/vs_nav_sim/world.h"))
        self.assertEqual(default(Wall, "height"), numbers(h["Wall"]["height"]))
        self.assertEqual(default(Wall, "thickness"), numbers(h["Wall"]["thickness"]))
        self.assertEqual(default(Wall, "texture_size"), numbers(h["Surface"]["texture_size"]))
        self.assertEqual(default(Floor, "texture_size"), numbers(h["Surface"]["texture_size"]))
        self.assertEqual(math.radians(default(Box, "yaw_deg")), numbers(h["Obstacle"]["yaw"]))
        self.assertEqual(default(Box, "color"), numbers(h["Obstacle"]["color"]))
        self.assertEqual(default(Cylinder, "color"), numbers(h["Obstacle"]["color"]))
        self.assertEqual(default(Robot, "radius"), numbers(h["RobotSpec"]["radius"]))
        self.assertEqual(default(Robot, "height"), numbers(h["RobotSpec"]["height"]))
        self.assertEqual(default(world.World, "background"), numbers(h["World"]["background"]))
        self.assertEqual(default(world.World, "seed"), numbers(h["World"]["seed"]))
        # world.cpp's optional fields and their defaults: all of them, and no other
        cpp = source("src/core/world.cpp")
        found = re.findall(r'optional\(c, ([^,]+), "(\w+)", [^,]+, ([-\d.]+)\)', cpp)
        optional = {(parent, key): float(v) for parent, key, v in found}
        self.assertEqual(optional, {
            ("n", "height"): default(Wall, "height"), ("n", "thickness"): default(Wall, "thickness"),
            ("n", "texture_size"): default(Wall, "texture_size"), ("n", "yaw_deg"): default(Box, "yaw_deg"),
            ('root["robot"]', "radius"): default(Robot, "radius"),
            ('root["robot"]', "height"): default(Robot, "height")})
        colours = dict(re.findall(r"surface\(c, ([^,]+), [^,]+, Color\{([^}]*)\}\)", cpp))
        self.assertEqual(numbers(colours["n"]), default(Wall, "color"))
        self.assertEqual(numbers(colours['root["floor"]']), default(Floor, "color"))

    def test_the_scenario_defaults_are_scenario_h(self):
        h = members(source("include/vs_nav_sim/scenario.h"))["Scenario"]
        s = scenario.parse_scenario({"world": "w.yaml", "start": [0, 0, 0], "goal": [1, 0, 0]}, "s.yaml", "/")
        self.assertEqual(s.runs, numbers(h["runs"]))
        self.assertEqual(s.timeout_s, numbers(h["timeout_s"]))
        self.assertIsNone(s.poster_size)
        self.assertEqual((s.randomize, s.faults), ({}, []))
        self.assertEqual((s.route, s.is_route(), s.route_poses()), ([], False, [(1, 0, 0.0)]))
        # a waypoint's defaults: scenario.h's Waypoint
        w = members(source("include/vs_nav_sim/scenario.h"))["Waypoint"]
        r = scenario.parse_scenario({"world": "w.yaml", "start": [0, 0, 0], "route": [[1, 0, 0]]}, "s.yaml", "/")
        self.assertEqual(r.route, [{"pose": [1, 0, 0], "mode": "stop", "switch_distance": numbers(w["switch_distance"])}])
        self.assertIn("WaypointMode mode = WaypointMode::%s;" % scenario.MODES[0].capitalize(),
                      source("include/vs_nav_sim/scenario.h"))

    def test_the_camera_is_the_simulators(self):
        cam = yaml.safe_load(source("config/simulator.yaml"))["camera"]
        self.assertEqual(geometry.CAMERA, {k: cam[k] for k in geometry.CAMERA})

    def test_a_silent_field_gets_its_default_and_paths_are_the_files(self):
        with tempfile.TemporaryDirectory() as d:
            f = write(d, "w.yaml", MINIMAL + "walls: [{from: [0, 0], to: [1, 0], texture: t.png}]\n"
                      "posters: [{image: p.png, center: [1, 0, 1], yaw_deg: 180, width: 0.5, height: 0.4}]\n"
                      "obstacles: [{type: box, center: [1, 1], size: [1, 1, 1]},"
                      " {type: cylinder, center: [2, 2], radius: 0.2, height: 1}]\n")
            w = world.load_world(f)
        self.assertEqual((w.walls[0].thickness, w.walls[0].height), (0.1, 2.5))
        self.assertEqual(w.walls[0].texture, os.path.join(d, "t.png"))
        self.assertEqual(w.posters[0].image, os.path.join(d, "p.png"))
        self.assertIsInstance(w.obstacles[0], Box)
        self.assertEqual(w.obstacles[0].yaw_deg, 0.0)
        self.assertIsInstance(w.obstacles[1], Cylinder)
        self.assertEqual((w.robot.radius, w.seed, w.floor.color), (0.25, 0, (0.55, 0.52, 0.48)))
        doc = world.absolute_paths({"posters": [{"image": "p.png"}], "walls": [{"texture": "noise"}]}, "/base")
        self.assertEqual((doc["posters"][0]["image"], doc["walls"][0]["texture"]), ("/base/p.png", "noise"))

    def assertRefused(self, text, *said, name="w.yaml", load=world.load_world):
        with tempfile.TemporaryDirectory() as d:
            path = write(d, name, text)
            with self.assertRaises(WorldError) as e:
                load(path)
        for s in (path,) + said:
            self.assertIn(s, str(e.exception))

    def test_a_bad_world_is_refused_naming_the_file_and_the_field(self):
        self.assertRefused(MINIMAL + "walls: [{from: [0, 0], to: [1, 0], thicknes: 0.2}]\n",
                           "walls[0].thicknes: unknown key")
        self.assertRefused(MINIMAL + "posters: [{image: p.png, center: [1, 0, 1], yaw_deg: 0, height: 1}]\n",
                           "posters[0].width: missing")
        self.assertRefused(MINIMAL + "obstacles: [{type: box, center: [1, a], size: [1, 1, 1]}]\n",
                           "obstacles[0].center[1]: must be a number")
        self.assertRefused(MINIMAL + "obstacles: [{type: cone, center: [1, 1]}]\n", "obstacles[0].type", "cone")
        self.assertRefused(MINIMAL + "obstacles: [{type: cylinder, center: [1, 1], radius: -1, height: 1}]\n",
                           "obstacles[0].radius: must be > 0")
        self.assertRefused(MINIMAL + "walls: [{from: [0, 0], to: [1]}]\n", "walls[0].to: must be a list of 2 numbers")
        self.assertRefused("name: w\n", "robot: missing")
        self.assertRefused("robot: {start: [0, 0, 0]}\n", "name: missing")
        self.assertRefused(MINIMAL + "floor: {colour: [1, 1, 1]}\n", "floor.colour: unknown key")
        self.assertRefused("name: [w\n", "YAML does not parse")
        with self.assertRaisesRegex(WorldError, "/no/such/world.yaml: cannot open"):
            world.load_world("/no/such/world.yaml")

    def test_a_bad_scenario_is_refused_naming_the_file_and_the_field(self):
        ok = "world: w.yaml\nstart: [0, 0, 0]\ngoal: [5, 0, 0]\n"
        load = scenario.load_scenario
        self.assertRefused(ok + "timeout: 10\n", "unknown keys ['timeout']", name="s.yaml", load=load)
        self.assertRefused("world: w.yaml\nstart: [0, 0, 0]\n", "'goal' or 'route' is required", name="s.yaml", load=load)
        self.assertRefused(ok.replace("[5, 0, 0]", "[5, 0]"), "goal: must be [x, y, yaw_deg]", name="s.yaml", load=load)
        self.assertRefused(ok + "poster_size: [0.5]\n", "poster_size must be", name="s.yaml", load=load)
        self.assertRefused(ok + "randomize: {start: {dz: 1}}\n", "randomize.start: unknown key 'dz'",
                           name="s.yaml", load=load)
        self.assertRefused(ok + "randomize: {obstacles: [{dx: 1}]}\n", "randomize.obstacles[0].index: missing",
                           name="s.yaml", load=load)
        self.assertRefused(ok + "runs: 0\n", "runs must be >= 1", name="s.yaml", load=load)
        self.assertRefused(ok + "faults: [camera:explode@3]\n", "unknown kind 'explode'", name="s.yaml", load=load)
        head = "world: w.yaml\nstart: [0, 0, 0]\n"
        for text, said in [
                (ok + "route: [[1, 0, 0]]\n", "either 'goal' or 'route', not both"),
                (head + "route: []\n", "route: must be a list of at least one waypoint"),
                (head + "route: {pose: [1, 0, 0]}\n", "route: must be a list of at least one waypoint"),
                (head + "route: [[1, 0]]\n", "route[0]: must be [x, y, yaw_deg]"),
                (head + "route: [[1, 0, 0], {pose: [2, 0, .nan]}]\n", "route[1].pose: must be [x, y, yaw_deg]"),
                (head + "route: [[1, 0, 0], 7]\n", "route[1]: must be [x, y, yaw_deg] or {pose"),
                (head + "route: [{pose: [1, 0, 0], mode: hop}, [2, 0, 0]]\n", "route[0].mode: must be stop or pass (got 'hop')"),
                (head + "route: [{pose: [1, 0, 0], speed: 1}, [2, 0, 0]]\n", "route[0]: unknown key 'speed'"),
                (head + "route: [{mode: pass}, [2, 0, 0]]\n", "route[0].pose: missing"),
                (head + "route: [[1, 0, 0], {pose: [2, 0, 0], mode: pass}]\n", "route[1].mode: the last waypoint must be a stop"),
                (head + "route: [{pose: [1, 0, 0], mode: pass, switch_distance: -0.1}, [2, 0, 0]]\n",
                 "route[0].switch_distance: must be a finite number >= 0 m"),
                (head + "route: [{pose: [1, 0, 0], mode: pass, switch_distance: .inf}, [2, 0, 0]]\n",
                 "route[0].switch_distance: must be a finite number >= 0 m"),
                (head + "route: [{pose: [1, 0, 0], mode: pass, switch_distance: far}, [2, 0, 0]]\n",
                 "route[0].switch_distance: must be a number"),
                (head + "route: [{pose: [1, 0, 0], switch_distance: 0.5}, [2, 0, 0]]\n",
                 "route[0].switch_distance: only a pass waypoint has one")]:
            self.assertRefused(text, said, name="s.yaml", load=load)
        with tempfile.TemporaryDirectory() as d:
            write(d, "w.yaml", MINIMAL)
            s = scenario.load_scenario(write(d, "s.yaml", ok + "randomize: {obstacles: [{index: 0, dx: 1}]}\n"))
            with self.assertRaisesRegex(WorldError, "index 0 but the world has 0 obstacles"):
                scenario.run_world(s, 1, 1)

    def test_a_route_is_read_normalized_and_its_goal_is_its_last_pose(self):
        doc = {"world": "w.yaml", "start": [0, 0, 0],
               "route": [[1, 0, 90], {"pose": [2, 1, 0], "mode": "pass", "switch_distance": 0.6},
                         {"pose": [3, 0, -90], "mode": "pass"}, {"pose": [4, 0, 0], "mode": "stop"}]}
        s = scenario.parse_scenario(doc, "s.yaml", "/")
        self.assertTrue(s.is_route())
        self.assertEqual(s.route, [{"pose": [1, 0, 90], "mode": "stop", "switch_distance": 0.0},
                                   {"pose": [2, 1, 0], "mode": "pass", "switch_distance": 0.6},
                                   {"pose": [3, 0, -90], "mode": "pass", "switch_distance": 0.0},
                                   {"pose": [4, 0, 0], "mode": "stop", "switch_distance": 0.0}])
        self.assertEqual(s.goal, [4, 0, 0])
        self.assertEqual(s.goal_pose(), (4, 0, 0.0))
        self.assertEqual([(x, y, round(math.degrees(t), 9)) for x, y, t in s.route_poses()],
                         [(1, 0, 90), (2, 1, 0), (3, 0, -90), (4, 0, 0)])

    def test_a_route_whose_waypoint_shows_no_poster_or_two_is_refused_naming_it(self):
        two = MINIMAL + ("posters: [{image: p.png, center: [6, -0.7, 0.9], yaw_deg: 180, width: 0.45, height: 0.6},"
                         " {image: p.png, center: [6, 0.7, 0.9], yaw_deg: 180, width: 0.45, height: 0.6}]\n")
        with tempfile.TemporaryDirectory() as d:
            write(d, "w.yaml", two)
            write(d, "p.png", "")
            # facing both posters: two; 1.5 m in front of the right one, facing it: one; facing away: none
            for route, said in [("[[0, 0, 0]]", "route[0]: the reference at [0, 0, 0] must show exactly one poster "
                                                "wholly and unoccluded, it shows posters [0, 1]"),
                                ("[[4.5, -0.7, 0], [4.5, -0.7, 180]]", "route[1]: the reference at [4.5, -0.7, 180] "
                                                                    "must show exactly one poster wholly and "
                                                                    "unoccluded, it shows none")]:
                f = write(d, "s.yaml", "world: w.yaml\nstart: [0, 0, 0]\nroute: %s\n" % route)
                with self.assertRaises(WorldError) as e:
                    scenario.load_scenario(f)
                self.assertIn(f, str(e.exception))
                self.assertIn(said, str(e.exception))
            # a partition hides the left one: accepted
            write(d, "w.yaml", two + "walls: [{from: [3, 0.15], to: [3, 2.0]}]\n")
            s = scenario.load_scenario(write(d, "s.yaml", "world: w.yaml\nstart: [0, 0, 0]\nroute: [[0, 0, 0]]\n"))
            self.assertEqual(scenario.waypoint_views(s), [[0]])

    def test_faults(self):
        self.assertEqual(scenario.fault("camera@20"), ("camera", 20.0))
        self.assertEqual(scenario.fault("laser@2.5"), ("laser", 2.5))
        self.assertRaises(WorldError, scenario.fault, "camera@soon")

    def test_the_fault_texts_of_both_parsers(self):
        """test/data/fault_texts.txt, which test_faults.cpp reads too: accepted, refused, or a
        process fault (accepted here, the monitor's; the simulator refuses it)."""
        cases = 0
        with open(os.path.join(PKG, "test", "data", "fault_texts.txt")) as f:
            for line in f:
                if not line.strip() or line.startswith("#"):
                    continue
                text, expect = line.split()[:2]
                try:
                    what, _ = scenario.fault(text)
                    accepted = True
                except WorldError:
                    accepted = False
                self.assertEqual(accepted, expect in ("accepted", "process"), "%s (%s)" % (text, expect))
                if accepted:
                    self.assertEqual(scenario.is_process_fault(what), expect == "process", text)
                cases += 1
        self.assertGreater(cases, 40)

    def test_a_run_world_is_the_scenario_randomized_within_its_bounds_and_repeatable(self):
        s = scenario.load_scenario(os.path.join(PKG, "scenarios", "thesis.yaml"))
        nominal = scenario.run_world(s, 0, 8000)
        self.assertEqual(nominal["robot"]["start"], s.start)
        self.assertEqual(nominal["seed"], 8000)
        base = world.read_document(s.world)
        self.assertEqual(nominal["obstacles"], base["obstacles"])
        for k in range(1, 6):
            run = scenario.run_world(s, k, k + 8000)
            self.assertEqual(run, scenario.run_world(s, k, k + 8000))
            x, y, yaw = run["robot"]["start"]
            self.assertLessEqual(abs(x - s.start[0]), 0.2 + 1e-4)
            self.assertLessEqual(abs(y - s.start[1]), 0.2 + 1e-4)
            self.assertLessEqual(abs(yaw - s.start[2]), 8 + 1e-3)
            moved, fixed = run["obstacles"][0]["center"], base["obstacles"][0]["center"]
            self.assertLessEqual(abs(moved[0] - fixed[0]), 0.2)
            self.assertLessEqual(abs(moved[1] - fixed[1]), 0.15)
            self.assertEqual(run["obstacles"][1], base["obstacles"][1])  # not in the scenario's list
            self.assertTrue(os.path.isabs(run["posters"][0]["image"]))
        self.assertNotEqual(scenario.run_world(s, 1, 1)["robot"], scenario.run_world(s, 1, 2)["robot"])

    def test_the_goal_poster_size(self):
        s = scenario.load_scenario(os.path.join(PKG, "scenarios", "thesis.yaml"))  # silent: the world's poster
        self.assertEqual(scenario.goal_poster_size(s), ([0.558, 0.735], "the world's poster 0 seen in the reference"))
        s.poster_size = [0.9, 0.9]
        self.assertEqual(scenario.goal_poster_size(s), ([0.9, 0.9], "the scenario"))
        s.poster_size = scenario.UNKNOWN
        self.assertEqual(scenario.goal_poster_size(s), (None, "not given"))
        s.poster_size, s.goal = None, [5.0, 0.0, 180.0]  # facing away from the poster
        self.assertEqual(scenario.goal_poster_size(s)[0], None)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("vs_nav_sim", "world_format", WorldFormat)
