#!/usr/bin/python3
"""The reference folder's format: what write() writes, load() reads back; bad values are
refused saying why."""
import os
import sys
import tempfile
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))
from vs_nav_common import reference  # noqa: E402


import fake_camera_info  # noqa: E402  (test/, beside this file)

FakeInfo = fake_camera_info.camera_info(12.5, D=[-0.28, 0.09, 0.0008, -0.0005, 0.0])


class Reference(unittest.TestCase):
    def test_numbers(self):
        self.assertEqual(reference.numbers("1,2,3", 3, "--pose"), [1.0, 2.0, 3.0])
        self.assertEqual(reference.numbers("[0.5, 0.7]", 2, "--size"), [0.5, 0.7])
        self.assertEqual(reference.numbers("[]", 2, "--size"), [])
        self.assertEqual(reference.numbers("", 2, "--size"), [])
        with self.assertRaisesRegex(reference.ReferenceError, "--pose must be 3"):
            reference.numbers("1,2", 3, "--pose")
        with self.assertRaisesRegex(reference.ReferenceError, "finite"):
            reference.numbers("1,nan,2", 3, "--pose")
        with self.assertRaisesRegex(reference.ReferenceError, "comma-separated"):
            reference.numbers("1;2;3", 3, "--pose")

    def test_write_then_load(self):
        img = (np.arange(480 * 640 * 3) % 251).astype(np.uint8).reshape(480, 640, 3)
        region = [10, 20, 300.5, 20, 300, 200, 10, 210]
        with tempfile.TemporaryDirectory() as d:
            reference.write(d, img, region, FakeInfo, "test", extra={"rendered_at": {"x": 1.0}}, poster_size=[0.5, 0.7],
                            K=[500.0, 0, 320, 0, 500, 240, 0, 0, 1])
            back, r, s = reference.load(d)
            self.assertTrue((back == img).all())
            self.assertEqual(r, [float(v) for v in region])
            self.assertEqual(s, [0.5, 0.7])
            import yaml
            doc = yaml.safe_load(open(os.path.join(d, "reference.yaml")))
            self.assertEqual(doc["D"], [0.0] * 5)  # the rectified frame's
            self.assertEqual(doc["K"][0], 500.0)
            self.assertEqual(doc["rendered_at"], {"x": 1.0})
            # an image file alone: the whole image, no size
            back, r, s = reference.load(os.path.join(d, "reference.png"))
            self.assertEqual((r, s), ([], []))

    def test_bad_folders(self):
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaisesRegex(reference.ReferenceError, "cannot read the reference image"):
                reference.load(d)
            open(os.path.join(d, "reference.yaml"), "w").write("region: [1, 2\n")
            with self.assertRaisesRegex(reference.ReferenceError, "not YAML"):
                reference.load(d)
            open(os.path.join(d, "reference.yaml"), "w").write("region: [a, b]\n")
            with self.assertRaisesRegex(reference.ReferenceError, "lists of numbers"):
                reference.load(d)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("vs_nav_common", "reference", Reference)
