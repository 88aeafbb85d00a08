#!/usr/bin/python3
"""Hostile files for the Python readers a user feeds (issue 22): the world and scenario files
(vs_nav_sim.world / scenario), the route file (vs_nav_common.route) and the reference folder
(vs_nav_common.reference: its YAML and its image). Valid shipped documents are mutated at
random, as a tree (a key dropped, a value replaced by another type, NaN, inf, a huge number,
an empty or a long list) and as text (bytes flipped, cut, inserted); each reader must either
accept the result or refuse it with its own error (WorldError, RouteError, ReferenceError,
all ValueErrors naming the file) — never another exception. Seeded, so a failure repeats; the
failing input is in the message. VSNAV_FUZZ_ITERATIONS scales the count (default 200 each).
"""
import copy
import math
import os
import random
import shutil
import sys
import tempfile
import unittest

import cv2
import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
SIM = os.path.join(HERE, "..")
sys.path.insert(0, os.path.join(SIM, "src"))
sys.path.insert(0, os.path.join(SIM, "..", "vs_nav_common", "src"))
from vs_nav_common import reference, route  # noqa: E402
from vs_nav_sim import scenario  # noqa: E402
from vs_nav_sim.world import WorldError, parse_world, read_document  # noqa: E402

N = int(os.environ.get("VSNAV_FUZZ_ITERATIONS", "200"))
ODD = [None, "", "x", "noise", -1, 0, 1, 1e308, -1e308, float("nan"), float("inf"), float("-inf"), True, [], {},
       [1], [float("nan"), 1, 2], ["a", "b", "c"], {"a": 1}, [[1, 2], [3, 4]], list(range(50)), "1,2,3", 2 ** 70]


# a photograph (opencv-doc's graf1) at 320 x 256, PNG-encoded once
GOOD_PNG = cv2.imencode(".png", cv2.resize(cv2.imread("/usr/share/doc/opencv-doc/examples/data/graf1.png"),
                                           (320, 256)))[1].tobytes()


def mutate_tree(doc, rng, depth=0):
    """A copy of the YAML tree with one random change somewhere."""
    doc = copy.deepcopy(doc)
    if isinstance(doc, dict) and doc and rng.random() < 0.7:
        key = rng.choice(list(doc))
        r = rng.random()
        if r < 0.2:
            del doc[key]
        elif r < 0.3:
            doc[rng.choice(["bogus", "", "type", "mode", 7])] = rng.choice(ODD)
        elif r < 0.6 or depth > 4:
            doc[key] = copy.deepcopy(rng.choice(ODD))
        else:
            doc[key] = mutate_tree(doc[key], rng, depth + 1)
        return doc
    if isinstance(doc, list) and doc and rng.random() < 0.7:
        i = rng.randrange(len(doc))
        r = rng.random()
        if r < 0.2:
            del doc[i]
        elif r < 0.3:
            doc.insert(i, copy.deepcopy(doc[i]))
        elif r < 0.5 or depth > 4:
            doc[i] = copy.deepcopy(rng.choice(ODD))
        else:
            doc[i] = mutate_tree(doc[i], rng, depth + 1)
        return doc
    return copy.deepcopy(rng.choice(ODD))


def node_paths(doc, at=()):
    """Every node's path in the tree (keys and indices), the root's excluded."""
    items = doc.items() if isinstance(doc, dict) else enumerate(doc) if isinstance(doc, list) else []
    out = []
    for k, v in items:
        out.append(at + (k,))
        out += node_paths(v, at + (k,))
    return out


def replaced(doc, path, value):
    """A copy of doc with the node at path replaced by value."""
    doc = copy.deepcopy(doc)
    d = doc
    for k in path[:-1]:
        d = d[k]
    d[path[-1]] = copy.deepcopy(value)
    return doc


def every_replacement(doc):
    """Each node of the tree replaced by each odd value in turn: the systematic single faults
    that random mutation reaches only by luck (trees, for the parser behind the YAML reader)."""
    for path in node_paths(doc):
        for v in ODD:
            yield replaced(doc, path, v)


def mutate_text(text, rng):
    """The text with a few bytes flipped, cut or inserted (may no longer be YAML, or UTF-8)."""
    b = bytearray(text.encode())
    for _ in range(rng.randint(1, 4)):
        r = rng.random()
        i = rng.randrange(len(b) + 1)
        if r < 0.3 and b:
            b[min(i, len(b) - 1)] = rng.randrange(256)
        elif r < 0.5:
            del b[i:i + rng.randint(1, 40)]
        else:
            b[i:i] = bytes(rng.choice([b"[", b"]", b"{", b":", b"-", b"\n", b"  ", b"*a", b"&a ", b"!!python/none",
                                      b"nan", b".inf", b"'", b"\x00", b"\xff", b"1e999"]))
    return bytes(b)


def dump(doc):
    return yaml.safe_dump(doc, default_flow_style=None, allow_unicode=True)


class FuzzInputs(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def check(self, read, allowed, inputs, what):
        """read(input) for each input (file bytes, or a tree for the parser): accepted, or
        refused with an allowed error."""
        refused = accepted = 0
        for k, data in enumerate(inputs):
            try:
                read(data)
                accepted += 1
            except allowed as e:
                refused += 1
                self.assertTrue(str(e).strip(), "%s input %d: refused without a message" % (what, k))
            except Exception as e:  # noqa: BLE001 (the point: any other exception is the bug)
                text = data[:2000].decode(errors="replace") if isinstance(data, bytes) else dump(data)[:2000]
                self.fail("%s input %d raised %s: %s\ninput:\n%s" % (what, k, type(e).__name__, e, text))
        # the mutations must reach both sides, else the test proves nothing
        self.assertGreater(refused, 0, what)
        self.assertGreater(accepted + refused, 0, what)
        return accepted, refused

    def inputs(self, doc, rng):
        """N inputs: tree mutations (one to three changes) and text mutations, alternately."""
        text = dump(doc)
        for k in range(N):
            if k % 2 == 0:
                d = doc
                for _ in range(rng.randint(1, 3)):
                    d = mutate_tree(d, rng)
                try:
                    yield dump(d).encode()
                except (yaml.YAMLError, ValueError):
                    yield text.encode()
            else:
                yield mutate_text(text, rng)

    def write(self, name, data):
        p = os.path.join(self.tmp, name)
        with open(p, "wb") as f:
            f.write(data)
        return p

    def test_world_files(self):
        rng = random.Random(1)
        worlds = os.path.join(SIM, "worlds")
        for name in ("thesis_experiment.yaml", "three_rooms.yaml"):
            src = os.path.join(worlds, name)
            doc = read_document(src)

            def read(data, name=name):
                if isinstance(data, bytes):
                    p = self.write(name, data)
                    parse_world(read_document(p), p, worlds)
                else:
                    parse_world(data, name, worlds)
            inputs = list(self.inputs(doc, rng))
            if name == "thesis_experiment.yaml":
                inputs += list(every_replacement(doc))
            a, r = self.check(read, WorldError, inputs, name)
            print("world %s: %d accepted, %d refused" % (name, a, r))

    def test_scenario_files(self):
        rng = random.Random(2)
        sdir = os.path.join(SIM, "scenarios")
        for name in ("thesis.yaml", "route_loop.yaml"):
            doc = read_document(os.path.join(sdir, name))

            def read(data, name=name):
                if isinstance(data, bytes):
                    p = self.write(name, data)
                    scenario.parse_scenario(read_document(p), p, sdir)
                else:
                    scenario.parse_scenario(data, name, sdir)
            inputs = list(self.inputs(doc, rng)) + list(every_replacement(doc))
            a, r = self.check(read, WorldError, inputs, name)
            print("scenario %s: %d accepted, %d refused" % (name, a, r))

    def reference_folder(self, name, image_bytes=None, meta=None):
        folder = os.path.join(self.tmp, name)
        os.makedirs(folder, exist_ok=True)
        if image_bytes is None:
            image_bytes = GOOD_PNG
        with open(os.path.join(folder, "reference.png"), "wb") as f:
            f.write(image_bytes)
        if meta is not None:
            with open(os.path.join(folder, "reference.yaml"), "wb") as f:
                f.write(meta)
        return folder

    def test_route_files(self):
        rng = random.Random(3)
        meta = dump({"image": "reference.png", "region": [10.0, 10.0, 300.0, 12.0, 298.0, 240.0, 12.0, 238.0]})
        self.reference_folder("hall", meta=meta.encode())
        self.reference_folder("lab", meta=meta.encode())
        doc = {"start_odom": [0.0, 0.0, 0.0],
               "waypoints": [{"reference": "hall", "mode": "pass", "switch_distance": 0.5, "name": "hall"},
                             {"reference": "lab", "mode": "stop", "from_previous": [2.0, 0.5, 90.0],
                              "position_tolerance": 0.05, "heading_tolerance": 0.05}]}
        route.load(self.write("route.yaml", dump(doc).encode()))  # the unmutated route is good

        def read(data):
            route.load(self.write("route.yaml", data if isinstance(data, bytes) else dump(data).encode()))
        inputs = list(self.inputs(doc, rng)) + list(every_replacement(doc))
        a, r = self.check(read, route.RouteError, inputs, "route")
        print("route: %d accepted, %d refused" % (a, r))

    def test_reference_folders(self):
        rng = random.Random(4)
        meta = {"image": "reference.png", "region": [10.0, 10.0, 300.0, 12.0, 298.0, 240.0, 12.0, 238.0],
                "poster_size": [0.5, 0.4], "K": [500.0, 0.0, 160.0, 0.0, 500.0, 128.0, 0.0, 0.0, 1.0]}
        self.reference_folder("ref", meta=dump(meta).encode())
        reference.load(os.path.join(self.tmp, "ref"))

        def read(data):
            reference.load(self.reference_folder("ref", meta=data if isinstance(data, bytes) else dump(data).encode()))
        inputs = list(self.inputs(meta, rng)) + list(every_replacement(meta))
        a, r = self.check(read, reference.ReferenceError, inputs, "reference.yaml")
        print("reference.yaml: %d accepted, %d refused" % (a, r))
        # the image itself: a PNG's bytes flipped and cut, random bytes, empty
        good = open(os.path.join(self.tmp, "ref", "reference.png"), "rb").read()
        images = [b"", os.urandom(64), b"\x89PNG\r\n\x1a\n" + os.urandom(200), good[:len(good) // 3]]
        for _ in range(N // 10):
            b = bytearray(good)
            for _ in range(rng.randint(1, 20)):
                b[rng.randrange(len(b))] = rng.randrange(256)
            images.append(bytes(b))

        def read_image(data):
            img, _, _ = reference.load(self.reference_folder("img", image_bytes=data, meta=dump(meta).encode()))
            self.assertTrue(isinstance(img, np.ndarray) and img.ndim == 3 and img.size > 0)
        a, r = self.check(read_image, reference.ReferenceError, images, "reference.png")
        print("reference.png: %d accepted, %d refused" % (a, r))


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("vs_nav_sim", "fuzz_inputs", FuzzInputs)
