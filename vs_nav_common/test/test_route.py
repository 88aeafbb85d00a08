#!/usr/bin/python3
"""The route file (route.py): a good route read back field by field; every bad input refused
naming the file, the waypoint and the field (and a route with several faults names them all);
write/append round trips with the folders relative to the route's when under it; teaching's
from_previous composed from the odometry; the action's goal (bgr8 images, radians, modes);
send_goal --route refusing a bad route with exit 2 before any ROS connection."""
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
import unittest

import cv2
import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))
from vs_nav_common import reference, route  # noqa: E402

DATA = "/usr/share/doc/opencv-doc/examples/data/"  # opencv-doc: textured photographs
SEND_GOAL = os.path.join(HERE, "..", "..", "vs_nav_control", "scripts", "send_goal")
REGION = [100.0, 80.0, 700.0, 90.0, 690.0, 560.0, 110.0, 550.0]  # in graf1.png's 800x640


import fake_camera_info  # noqa: E402  (test/, beside this file)

FakeInfo = fake_camera_info.camera_info(3.0)


def make_reference(folder, image="graf1.png", region=REGION, poster_size=None):
    img = cv2.imread(os.path.join(DATA, image), cv2.IMREAD_COLOR)
    assert img is not None, "opencv-doc's %s is missing" % image
    reference.write(folder, img, region, FakeInfo, "test_route", poster_size=poster_size)
    return img


class RouteBase(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp()
        self.graf = make_reference(os.path.join(self.dir, "room1"), poster_size=[0.56, 0.74])
        self.box = make_reference(os.path.join(self.dir, "refs", "hall"), "box.png", region=[])
        self.outside = tempfile.mkdtemp()
        self.home = make_reference(os.path.join(self.outside, "kitchen"), "home.jpg",
                                   region=[50, 50, 450, 60, 440, 350, 60, 340])  # home.jpg: 512x384
        self.path = os.path.join(self.dir, "route.yaml")

    def tearDown(self):
        shutil.rmtree(self.dir)
        shutil.rmtree(self.outside)

    def write_text(self, text, path=None):
        with open(path or self.path, "w") as f:
            f.write(text)
        return path or self.path

    def route_with(self, **fields):
        """A two-waypoint route whose waypoint 1 (hall) has `fields` over a good stop waypoint."""
        wp1 = {"reference": "refs/hall", "mode": "stop"}
        wp1.update(fields)
        wp1 = {k: v for k, v in wp1.items() if v is not DROP}
        doc = {"waypoints": [{"reference": "room1", "mode": "pass"}, wp1]}
        self.write_text(yaml.safe_dump(doc, sort_keys=False))
        return self.path

    def assertRefused(self, path, *fragments):
        """load(path) raises RouteError and one of its lines has every fragment, in order."""
        with self.assertRaises(route.RouteError) as c:
            route.load(path)
        lines = c.exception.errors
        self.assertEqual(str(c.exception), "\n".join(lines))
        for line in lines:
            if all(f in line for f in fragments):
                pos = [line.index(f) for f in fragments]
                if pos == sorted(pos):
                    return lines
        self.fail("no error line has %s in that order:\n%s" % (fragments, "\n".join(lines)))


DROP = object()


class Good(RouteBase):
    def test_a_good_route_is_read_field_by_field(self):
        self.write_text("""# by hand
start_odom: [0.5, -1.0, 90]
waypoints:
  - reference: room1
    from_previous: [2.0, 0.5, 90]
    mode: pass
    switch_distance: 0.6
    taught_odom: [0.0, 1.0, 180.0]
  - reference: refs/hall/
    name: the hall
  - reference: %s
    mode: stop
    from_previous: [3, -1, -45.5]
    position_tolerance: 0.05
    heading_tolerance: 0.03
""" % os.path.join(self.outside, "kitchen"))
        wps = route.load(self.path)
        self.assertEqual(len(wps), 3)
        a, b, c = wps
        self.assertEqual((a.name, a.folder, a.mode), ("room1", os.path.join(self.dir, "room1"), "pass"))
        self.assertTrue((a.image == self.graf).all())
        self.assertEqual(a.region, REGION)
        self.assertEqual(a.poster_size, [0.56, 0.74])
        self.assertEqual(a.from_previous, [2.0, 0.5, 90.0])
        self.assertEqual(a.switch_distance, 0.6)
        self.assertEqual(a.taught_odom, [0.0, 1.0, 180.0])
        self.assertEqual((a.position_tolerance, a.heading_tolerance), (0.0, 0.0))
        # defaults: stop, no from_previous, the navigator's tolerances, the whole image
        self.assertEqual((b.name, b.mode, b.from_previous, b.region, b.poster_size, b.switch_distance),
                         ("the hall", "stop", None, [], [], 0.0))
        self.assertEqual(b.folder, os.path.join(self.dir, "refs", "hall"))
        self.assertTrue((b.image == self.box).all())
        # an absolute folder outside the route's
        self.assertEqual((c.name, c.folder), ("kitchen", os.path.join(self.outside, "kitchen")))
        self.assertEqual(c.from_previous, [3.0, -1.0, -45.5])
        self.assertEqual((c.position_tolerance, c.heading_tolerance), (0.05, 0.03))

    def test_a_route_read_from_another_directory_finds_its_folders(self):
        self.route_with()
        cwd = os.getcwd()
        try:
            os.chdir(self.outside)
            wps = route.load(self.path)
        finally:
            os.chdir(cwd)
        self.assertEqual([w.folder for w in wps],
                         [os.path.join(self.dir, "room1"), os.path.join(self.dir, "refs", "hall")])

    def test_an_empty_from_previous_key_is_unknown(self):
        self.route_with(from_previous=None)
        self.assertIsNone(route.load(self.path)[1].from_previous)


class Bad(RouteBase):
    def test_the_file_itself(self):
        missing = os.path.join(self.dir, "nothing.yaml")
        self.assertRefused(missing, missing + ": cannot read the route file")
        self.assertRefused(self.write_text("waypoints: [a, b\n"), self.path + ": not YAML")
        self.assertRefused(self.write_text("- reference: room1\n"), self.path + ": a route must be a mapping")
        self.assertRefused(self.write_text(""), self.path + ": waypoints: no waypoints")
        self.assertRefused(self.write_text("waypoints: []\n"), self.path + ": waypoints: no waypoints")
        self.assertRefused(self.write_text("waypoints: room1\n"), self.path + ": waypoints: must be a list")
        self.assertRefused(self.write_text("waypoint:\n  - reference: room1\n"),
                           self.path + ": waypoint: unknown key (known: start_odom, waypoints)")
        self.assertRefused(self.write_text("start_odom: [1, 2]\nwaypoints:\n  - reference: room1\n"),
                           self.path + ": start_odom: must be [x m, y m, yaw degrees]")

    def test_a_waypoint_that_is_not_a_mapping(self):
        self.assertRefused(self.write_text("waypoints:\n  - reference: room1\n  - refs/hall\n"),
                           self.path + ": waypoint 1 (?): must be a mapping")

    def test_unknown_keys(self):
        self.assertRefused(self.route_with(hint="left"), self.path + ": waypoint 1 (hall): hint: unknown key")
        self.assertRefused(self.route_with(fromprevious=[1, 2, 3]), "waypoint 1 (hall): fromprevious: unknown key")

    def test_the_reference_folder(self):
        self.assertRefused(self.route_with(reference=DROP), self.path + ": waypoint 1 (?): reference: missing")
        self.assertRefused(self.route_with(reference=None, name="x"), "waypoint 1 (x): reference: missing")
        self.assertRefused(self.route_with(reference=12), "waypoint 1 (?): reference: must be a folder's path")
        self.assertRefused(self.route_with(reference="refs/nowhere"), "waypoint 1 (nowhere): reference:",
                           os.path.join(self.dir, "refs", "nowhere") + " is not a folder")
        os.makedirs(os.path.join(self.dir, "empty"))
        self.assertRefused(self.route_with(reference="empty"), "waypoint 1 (empty): reference:", "no reference.yaml")
        os.remove(os.path.join(self.dir, "refs", "hall", "reference.png"))
        self.assertRefused(self.route_with(), "waypoint 1 (hall): reference: cannot read the reference image")
        self.write_text("not an image", os.path.join(self.dir, "refs", "hall", "reference.png"))
        self.assertRefused(self.route_with(), "waypoint 1 (hall): reference: cannot read the reference image")
        self.write_text("region: [1, 2\n", os.path.join(self.dir, "refs", "hall", "reference.yaml"))
        self.assertRefused(self.route_with(), "waypoint 1 (hall): reference:", "is not YAML")
        self.write_text("[1, 2]\n", os.path.join(self.dir, "refs", "hall", "reference.yaml"))
        self.assertRefused(self.route_with(), "waypoint 1 (hall): reference:", "must be a mapping")

    def test_a_tiny_image(self):
        small = np.zeros((40, 60, 3), np.uint8)
        reference.write(os.path.join(self.dir, "refs", "hall"), small, [], FakeInfo, "test")
        self.assertRefused(self.route_with(), "waypoint 1 (hall): reference: the image is 60x40, smaller than 64x48")

    def rewrite_hall(self, **meta):
        p = os.path.join(self.dir, "refs", "hall", "reference.yaml")
        doc = yaml.safe_load(open(p))
        doc.update(meta)
        self.write_text(yaml.safe_dump(doc), p)

    def test_the_region(self):
        # box.png is 324x223
        self.rewrite_hall(region=[0, 0, 330, 0, 323, 222, 0, 222])
        self.assertRefused(self.route_with(), "waypoint 1 (hall): region: the region leaves the 324x223 image",
                           "hall/reference.yaml")
        self.rewrite_hall(region=[-1, 0, 323, 0, 323, 222, 0, 222])
        self.assertRefused(self.route_with(), "waypoint 1 (hall): region: the region leaves")
        self.rewrite_hall(region=[0, 0, 323, 222, 323, 0, 0, 222])  # TL BR TR BL: crossed
        self.assertRefused(self.route_with(), "waypoint 1 (hall): region: the region is not a convex quadrilateral")
        self.rewrite_hall(region=[0, 0, 100, 0, 200, 0, 0, 100])  # three corners in a line
        self.assertRefused(self.route_with(), "waypoint 1 (hall): region: the region is not a convex quadrilateral")
        self.rewrite_hall(region=[0, 0, 100, 0, 100, 100])
        self.assertRefused(self.route_with(), "waypoint 1 (hall): region: the region must be 8 finite numbers")
        self.rewrite_hall(region=[0, 0, 100, 0, 100, 100, 0, float("nan")])
        self.assertRefused(self.route_with(), "waypoint 1 (hall): region: the region must be 8 finite numbers")
        self.rewrite_hall(region=["a", 0, 100, 0, 100, 100, 0, 100])
        self.assertRefused(self.route_with(), "waypoint 1 (hall): reference:", "lists of numbers")
        # either orientation is a convex quad (the detector's rule); the edges of the image are in
        self.rewrite_hall(region=[-0.5, -0.5, 323.5, -0.5, 323.5, 222.5, -0.5, 222.5])
        self.assertEqual(route.load(self.route_with())[1].region[2], 323.5)
        self.rewrite_hall(region=[0, 0, 0, 222, 323, 222, 323, 0])
        route.load(self.route_with())

    def test_the_poster_size(self):
        for size in ([0.5, -0.7], [0.5, 0.7, 0.1], [0, 0.7], [0.5]):
            self.rewrite_hall(poster_size=size)
            self.assertRefused(self.route_with(), "waypoint 1 (hall): poster_size: poster_size must be [width, height]")
        self.rewrite_hall(poster_size=[0.5, 0.7])
        self.assertEqual(route.load(self.route_with())[1].poster_size, [0.5, 0.7])

    def test_the_mode(self):
        for mode in ("go", "STOP", 1, None, False):
            self.assertRefused(self.route_with(mode=mode),
                               self.path + ": waypoint 1 (hall): mode: must be stop or pass")
        # a route ends standing
        self.assertRefused(self.route_with(mode="pass"), "waypoint 1 (hall): mode: the last waypoint must be stop")

    def test_from_previous(self):
        for v in ([1, 2], [1, 2, 3, 4], "1, 2, 3", [1, "a", 3], [1, float("nan"), 3], [float("inf"), 0, 0],
                  [True, 0, 0], []):
            self.assertRefused(self.route_with(from_previous=v),
                               "waypoint 1 (hall): from_previous: must be [x m, y m, yaw degrees], 3 finite numbers")
        self.assertRefused(self.route_with(from_previous=[80, -61, 0]),
                           "waypoint 1 (hall): from_previous: 100.6 m away: more than 100 m")
        self.assertEqual(route.load(self.route_with(from_previous=[80, -60, 0]))[1].from_previous, [80.0, -60.0, 0.0])
        self.assertRefused(self.route_with(taught_odom=[1, 2]), "waypoint 1 (hall): taught_odom: must be [x m")

    def test_switch_distance(self):
        self.assertRefused(self.route_with(switch_distance=0.5),
                           "waypoint 1 (hall): switch_distance: only for a pass waypoint (this one is stop)")
        self.assertRefused(self.route_with(switch_distance=0),
                           "waypoint 1 (hall): switch_distance: only for a pass waypoint")
        doc = {"waypoints": [{"reference": "room1", "mode": "pass", "switch_distance": -0.1},
                             {"reference": "refs/hall"}]}
        self.write_text(yaml.safe_dump(doc))
        for v in (-0.1, 3.01, "far", float("nan")):
            doc["waypoints"][0]["switch_distance"] = v
            self.write_text(yaml.safe_dump(doc))
            self.assertRefused(self.path, "waypoint 0 (room1): switch_distance: must be a number in [0, 3.0] m")
        doc["waypoints"][0]["switch_distance"] = 3.0
        self.write_text(yaml.safe_dump(doc))
        self.assertEqual(route.load(self.path)[0].switch_distance, 3.0)

    def test_switch_ratio(self):
        self.assertRefused(self.route_with(switch_ratio=0.8),
                           "waypoint 1 (hall): switch_ratio: only for a pass waypoint (this one is stop)")
        doc = {"waypoints": [{"reference": "room1", "mode": "pass", "switch_ratio": 0.8}, {"reference": "refs/hall"}]}
        for v in (-0.1, 2.01, "big", float("nan")):
            doc["waypoints"][0]["switch_ratio"] = v
            self.write_text(yaml.safe_dump(doc))
            self.assertRefused(self.path, "waypoint 0 (room1): switch_ratio: must be a number in [0, 2.0]")
        doc["waypoints"][0]["switch_ratio"] = 0.8
        self.write_text(yaml.safe_dump(doc))
        w = route.load(self.path)[0]
        self.assertEqual(w.switch_ratio, 0.8)
        # written back as read, and into the action's goal
        route.write(self.path, route.load(self.path))
        self.assertEqual(route.load(self.path)[0].switch_ratio, 0.8)

    def test_tolerances(self):
        for key, unit in (("position_tolerance", "m"), ("heading_tolerance", "rad")):
            for v in (-0.01, 0.51, float("nan"), "0.1"):
                self.assertRefused(self.route_with(**{key: v}),
                                   "waypoint 1 (hall): %s: must be a number in [0, 0.5] %s" % (key, unit))
            self.assertEqual(getattr(route.load(self.route_with(**{key: 0.5}))[1], key), 0.5)
            doc = {"waypoints": [{"reference": "room1", "mode": "pass", key: 0.1}, {"reference": "refs/hall"}]}
            self.write_text(yaml.safe_dump(doc))
            self.assertRefused(self.path, "waypoint 0 (room1): %s: only for a stop waypoint (this one is pass)" % key)

    def test_the_name(self):
        self.assertRefused(self.route_with(name=""), "waypoint 1 (hall): name: must be a non-empty text")
        self.assertRefused(self.route_with(name=[1]), "waypoint 1 (hall): name: must be a non-empty text")
        self.assertEqual(route.load(self.route_with(name=101))[1].name, "101")

    def test_every_fault_is_named_at_once(self):
        self.write_text("""waypoints:
  - reference: room1
    mode: fly
  - reference: nowhere
    from_previous: [1, 2]
  - reference: refs/hall
    mode: pass
""")
        lines = self.assertRefused(self.path, "waypoint 0 (room1): mode:")
        self.assertRefused(self.path, "waypoint 1 (nowhere): reference:")
        self.assertRefused(self.path, "waypoint 1 (nowhere): from_previous:")
        self.assertRefused(self.path, "waypoint 2 (hall): mode: the last waypoint must be stop")
        self.assertEqual(len(lines), 4, lines)
        for line in lines:
            self.assertTrue(line.startswith(self.path + ": waypoint "), line)


class Writing(RouteBase):
    def test_write_then_load_round_trip_relative_under_absolute_outside(self):
        a = route.load(self.route_with(from_previous=[1.5, -0.25, 30.0], position_tolerance=0.04))
        a.append(route.Waypoint(name="kitchen", folder=os.path.join(self.outside, "kitchen"), image=None, region=[],
                                poster_size=[], mode="stop", from_previous=[0.1, 0.2, -170.0],
                                taught_odom=[4.0, 5.0, 6.0]))
        a[1].mode, a[1].position_tolerance, a[1].switch_distance = "pass", 0.0, 0.7
        out = os.path.join(self.dir, "copy.yaml")
        route.write(out, a, start_odom=[1, 2, 3])
        doc = yaml.safe_load(open(out))
        self.assertEqual([w["reference"] for w in doc["waypoints"]],
                         ["room1", os.path.join("refs", "hall"), os.path.join(self.outside, "kitchen")])
        self.assertEqual(doc["start_odom"], [1.0, 2.0, 3.0])
        self.assertTrue(open(out).read().startswith("# a vs_nav route"))
        b = route.load(out)
        fields = lambda w: (w.name, w.folder, w.mode, w.from_previous, w.switch_distance,  # noqa: E731
                            w.position_tolerance, w.heading_tolerance, w.taught_odom)
        self.assertEqual([fields(w) for w in b], [fields(w) for w in a])  # what was written is read back
        self.assertEqual([w.mode for w in b], ["pass", "pass", "stop"])
        self.assertEqual(b[0].from_previous, None)
        self.assertEqual(b[1].from_previous, [1.5, -0.25, 30.0])
        self.assertEqual((b[1].switch_distance, b[1].position_tolerance), (0.7, 0.0))
        self.assertEqual((b[2].from_previous, b[2].taught_odom), ([0.1, 0.2, -170.0], [4.0, 5.0, 6.0]))
        self.assertTrue((b[2].image == self.home).all())
        # a route file in another folder: the folders under it relative, the others absolute
        elsewhere = os.path.join(self.outside, "r.yaml")
        route.write(elsewhere, b)
        doc = yaml.safe_load(open(elsewhere))
        self.assertEqual(doc["waypoints"][0]["reference"], os.path.join(self.dir, "room1"))
        self.assertEqual(doc["waypoints"][2]["reference"], "kitchen")
        self.assertEqual([w.folder for w in route.load(elsewhere)], [w.folder for w in b])

    def test_write_refuses_a_bad_waypoint_and_keeps_the_old_file(self):
        self.route_with()
        before = open(self.path).read()
        with self.assertRaisesRegex(route.RouteError, "waypoint 1 \\(nowhere\\): reference:"):
            route.write(self.path, [{"reference": "room1"}, {"reference": "nowhere"}])
        self.assertEqual(open(self.path).read(), before)
        with self.assertRaisesRegex(route.RouteError, "start_odom: must be"):
            route.write(self.path, [{"reference": "room1"}], start_odom=[1, 2])
        self.assertEqual(open(self.path).read(), before)
        self.assertEqual(sorted(os.listdir(self.dir)), ["refs", "room1", "route.yaml"])  # no temporary left

    def test_append_creates_then_extends_with_relative_folders(self):
        path = os.path.join(self.dir, "taught", "route.yaml")  # its folder does not exist yet
        w0 = route.append(path, os.path.join(self.dir, "room1"), None, "pass", switch_distance=0.5,
                          taught_odom=[0, 0, 0])
        self.assertEqual((w0.name, w0.mode, w0.switch_distance), ("room1", "pass", 0.5))
        with self.assertRaisesRegex(route.RouteError, "the last waypoint must be stop"):
            route.load(path)  # a route being taught may end on pass; one to drive may not
        route.append(path, os.path.join(self.dir, "refs", "hall"), [1.0, 2.0, 90.0], name="hall way")
        # not under the route's folder: absolute; under it: relative
        os.makedirs(os.path.join(self.dir, "taught", "wp02"))
        shutil.copytree(os.path.join(self.outside, "kitchen"), os.path.join(self.dir, "taught", "wp02"),
                        dirs_exist_ok=True)
        route.append(path, os.path.join(self.dir, "taught", "wp02"), [0.5, 0, -90], position_tolerance=0.03)
        doc = yaml.safe_load(open(path))
        self.assertEqual([w["reference"] for w in doc["waypoints"]],
                         [os.path.join(self.dir, "room1"), os.path.join(self.dir, "refs", "hall"), "wp02"])
        wps = route.load(path)
        self.assertEqual([(w.name, w.mode) for w in wps], [("room1", "pass"), ("hall way", "stop"), ("wp02", "stop")])
        self.assertEqual(wps[2].position_tolerance, 0.03)
        with self.assertRaisesRegex(route.RouteError, "waypoint 3 \\(room1\\): switch_distance: only for a pass"):
            route.append(path, os.path.join(self.dir, "room1"), None, "stop", switch_distance=1.0)
        with self.assertRaisesRegex(route.RouteError, "waypoint 3 \\(room1\\): mode: must be stop or pass"):
            route.append(path, os.path.join(self.dir, "room1"), None, "walk")
        with self.assertRaisesRegex(route.RouteError, "waypoint 3 \\(room1\\): colour: unknown key"):
            route.append(path, os.path.join(self.dir, "room1"), colour="red")
        self.assertEqual(len(route.load(path)), 3)  # the refused ones left it as it was

    def test_check_new_before_a_capture(self):
        self.assertEqual(route.check_new(os.path.join(self.dir, "none.yaml"), "pass", switch_distance=0.4), 0)
        self.route_with()
        self.assertEqual(route.check_new(self.path), 2)
        with self.assertRaisesRegex(route.RouteError, "waypoint 2 \\(\\?\\): switch_distance: only for a pass"):
            route.check_new(self.path, "stop", switch_distance=0.4)
        with self.assertRaisesRegex(route.RouteError, "waypoint 2 \\(\\?\\): switch_distance: must be a number in"):
            route.check_new(self.path, "pass", switch_distance=-1.0)
        self.route_with(reference="gone")
        with self.assertRaisesRegex(route.RouteError, "waypoint 1 \\(gone\\): reference:"):
            route.check_new(self.path)


class Teaching(unittest.TestCase):
    def test_relative_and_compose_are_inverse(self):
        rnd = random.Random(7)
        for _ in range(200):
            a = [rnd.uniform(-5, 5), rnd.uniform(-5, 5), rnd.uniform(-180, 180)]
            b = [rnd.uniform(-5, 5), rnd.uniform(-5, 5), rnd.uniform(-180, 180)]
            r = route.relative(a, b)
            c = route.compose(a, r)
            self.assertAlmostEqual(c[0], b[0], places=9)
            self.assertAlmostEqual(c[1], b[1], places=9)
            self.assertAlmostEqual(math.remainder(c[2] - b[2], 360), 0, places=9)
            self.assertTrue(-180 <= r[2] <= 180)

    def test_relative_by_hand(self):
        # a robot at (1, 2) facing +y; a point 1 m further along +y, turned 90 deg more: 1 m straight ahead
        r = route.relative([1, 2, 90], [1, 3, 180])
        self.assertAlmostEqual(r[0], 1.0)
        self.assertAlmostEqual(r[1], 0.0)
        self.assertAlmostEqual(r[2], 90.0)
        # 1 m to the robot's left, facing back: y = +1, yaw wraps to 180
        r = route.relative([0, 0, 0], [0, 1, 180])
        self.assertAlmostEqual(r[1], 1.0)
        self.assertAlmostEqual(abs(r[2]), 180.0)
        r = route.relative([0, 0, 170], [0, 0, -170])
        self.assertAlmostEqual(r[2], 20.0)

    def test_yaw_of_a_quaternion(self):
        class Q:
            def __init__(self, yaw):
                self.x, self.y, self.z, self.w = 0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)

        for yaw in (0.0, 0.3, -2.0, 3.1):
            self.assertAlmostEqual(route.yaw_of(Q(yaw)), yaw)

    def test_from_previous_now_along_a_taught_route(self):
        d = tempfile.mkdtemp()
        try:
            for name in ("a", "b", "c"):
                make_reference(os.path.join(d, name))
            path = os.path.join(d, "route.yaml")
            # no start recorded: the first waypoint's from_previous is unknown
            self.assertEqual(route.from_previous_now(path, [1, 1, 0]), (None, "start_odom"))
            route.set_start(path, [1.0, 1.0, 90.0])
            # the robot drives 2 m forward (along +y) and turns left 90 deg
            odom = [[1.0, 3.0, 180.0], [-1.0, 3.0, -90.0], [-1.0, 3.0, 0.0]]
            truth = [[2.0, 0.0, 90.0], [2.0, 0.0, 90.0], [0.0, 0.0, 90.0]]
            for k, name in enumerate(("a", "b", "c")):
                fp, origin = route.from_previous_now(path, odom[k])
                self.assertEqual(origin, "start_odom" if k == 0 else "waypoint %d's taught_odom" % (k - 1))
                for i in range(3):
                    self.assertAlmostEqual(fp[i], truth[k][i], places=9, msg="waypoint %d: %s" % (k, fp))
                route.append(path, os.path.join(d, name), fp, taught_odom=odom[k])
            wps = route.load(path)
            self.assertEqual([w.from_previous for w in wps], [[2.0, 0.0, 90.0], [2.0, 0.0, 90.0], [0.0, 0.0, 90.0]])
            # composing them from the start gives back where each was taught
            pose = yaml.safe_load(open(path))["start_odom"]
            for w, o in zip(wps, odom):
                pose = route.compose(pose, w.from_previous)
                self.assertAlmostEqual(pose[0], o[0], places=3)
                self.assertAlmostEqual(pose[1], o[1], places=3)
                self.assertAlmostEqual(math.remainder(pose[2] - o[2], 360), 0, places=2)
            # the start is recorded before the first waypoint only
            with self.assertRaisesRegex(route.RouteError, "start_odom: the route has 3 waypoint"):
                route.set_start(path, [0, 0, 0])
            # a waypoint taught without odometry: the next one has no origin
            route.append(path, os.path.join(d, "a"))
            self.assertEqual(route.from_previous_now(path, [0, 0, 0]), (None, "waypoint 3's taught_odom"))
        finally:
            shutil.rmtree(d)


class Goal(RouteBase):
    def test_to_goal(self):
        from vs_nav_msgs.msg import RouteWaypoint
        from cv_bridge import CvBridge
        self.write_text("""waypoints:
  - reference: room1
    mode: pass
    from_previous: [2.0, -0.5, 90]
    switch_distance: 0.6
    switch_ratio: 0.85
  - reference: refs/hall
    from_previous: [1, 0, -180]
    position_tolerance: 0.04
    heading_tolerance: 0.02
  - reference: refs/hall
    name: again
""")
        g = route.to_goal(route.load(self.path))
        self.assertEqual(len(g.waypoints), 3)
        a, b, c = g.waypoints
        self.assertEqual((a.name, a.mode, b.mode, c.mode), ("room1", RouteWaypoint.PASS, RouteWaypoint.STOP,
                                                            RouteWaypoint.STOP))
        self.assertEqual(list(a.from_previous[:2]), [2.0, -0.5])
        self.assertAlmostEqual(a.from_previous[2], math.pi / 2)
        self.assertAlmostEqual(b.from_previous[2], -math.pi)
        self.assertEqual(list(c.from_previous), [])
        self.assertEqual((a.switch_distance, a.position_tolerance, a.heading_tolerance), (0.6, 0.0, 0.0))
        self.assertEqual((a.switch_ratio, b.switch_ratio), (0.85, 0.0))
        self.assertEqual((b.switch_distance, b.position_tolerance, b.heading_tolerance), (0.0, 0.04, 0.02))
        self.assertEqual(list(a.region), REGION)
        self.assertEqual(list(a.poster_size), [0.56, 0.74])
        self.assertEqual((list(b.region), list(b.poster_size)), ([], []))
        self.assertEqual(c.name, "again")
        self.assertEqual(a.reference.encoding, "bgr8")
        self.assertEqual((a.reference.width, a.reference.height), (800, 640))
        self.assertTrue((CvBridge().imgmsg_to_cv2(a.reference, "bgr8") == self.graf).all())
        self.assertTrue((CvBridge().imgmsg_to_cv2(b.reference, "bgr8") == self.box).all())


class SendGoal(RouteBase):
    def send_goal(self, *args):
        # a master nobody listens on: any ROS connection would fail or hang, not exit 2 at once
        env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:9", PYTHONPATH=os.pathsep.join(
            [os.path.join(HERE, "..", "src"), os.environ.get("PYTHONPATH", "")]))
        return subprocess.run(["/usr/bin/python3", SEND_GOAL] + list(args), capture_output=True, text=True,
                              timeout=60, env=env)

    def test_a_bad_route_exits_2_naming_file_waypoint_field(self):
        self.route_with(mode="fly", from_previous=[1, 2])
        r = self.send_goal("--route", self.path, "--wait", "1")
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        lines = r.stderr.splitlines()
        self.assertIn("send_goal: %s: waypoint 1 (hall): mode: must be stop or pass, got 'fly'" % self.path, lines)
        self.assertTrue(any(l.startswith("send_goal: %s: waypoint 1 (hall): from_previous: " % self.path)
                            for l in lines), r.stderr)
        self.assertEqual(r.stdout, "")
        r = self.send_goal("--route", os.path.join(self.dir, "absent.yaml"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("absent.yaml: cannot read the route file", r.stderr)

    def test_route_and_reference_options_do_not_mix(self):
        self.route_with()
        r = self.send_goal("--route", self.path, "--region", "1,2,3,4,5,6,7,8")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("send_goal: --region: --reference only", r.stderr)
        r = self.send_goal("--route", self.path, "--reference", os.path.join(self.dir, "room1"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("not allowed with argument", r.stderr)
        r = self.send_goal()
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("one of the arguments --reference --route is required", r.stderr)

    def test_help_names_the_route(self):
        r = self.send_goal("--help")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("--route FILE", r.stdout)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("vs_nav_common", "route", "__main__")  # every class above, one result file
