#!/usr/bin/python3
"""What a robot loads links nothing of the simulator: every nodelet, plugin and core library of
vs_nav_perception, vs_nav_obstacles and vs_nav_control needs (directly or through its own
dependencies, as `ldd` resolves them) no MRPT, Bullet, EGL, ViSP or vs_nav_sim library. Run on
the devel space's libraries (test_robot_libraries.py DEVEL_LIB_DIR)."""
import os
import re
import subprocess
import sys
import unittest

LIB = sys.argv.pop(1) if len(sys.argv) > 1 and not sys.argv[1].startswith("--") else ""

ROBOT_LIBRARIES = [
    "libvs_nav_common_core.so",
    "libvs_nav_perception_core.so",
    "libvs_nav_perception_nodelets.so",
    "libvs_nav_stereo_odometry_core.so",
    "libvs_nav_stereo_odometry_nodelet.so",
    "libvs_nav_image_codec.so",
    "libvs_nav_image_transport_plugins.so",
    "libvs_nav_obstacles_core.so",
    "libvs_nav_obstacles_nodelets.so",
    "libvs_nav_control_core.so",
    "libvs_nav_control_nodelets.so",
]
SIMULATOR_ONLY = re.compile(r"libmrpt|libBullet|libLinearMath|libEGL|libOSMesa|libvisp|libvs_nav_sim", re.I)


def needed(path):
    """Every library `path` loads, as ldd resolves them (its dependencies' too)."""
    out = subprocess.run(["ldd", path], capture_output=True, text=True, check=True).stdout
    return [line.split()[0] for line in out.splitlines() if line.strip()]


class RobotLibraries(unittest.TestCase):
    def test_the_robot_libraries_are_built(self):
        for name in ROBOT_LIBRARIES:
            self.assertTrue(os.path.exists(os.path.join(LIB, name)), f"{name} not in {LIB}")

    def test_none_loads_the_simulator_or_its_libraries(self):
        for name in ROBOT_LIBRARIES:
            bad = [n for n in needed(os.path.join(LIB, name)) if SIMULATOR_ONLY.search(n)]
            self.assertEqual(bad, [], f"{name} loads {bad}")

    def test_the_check_sees_the_simulator_where_it_is(self):
        # the simulator's core itself loads MRPT and Bullet: the pattern and ldd do work
        bad = [n for n in needed(os.path.join(LIB, "libvs_nav_sim_core.so")) if SIMULATOR_ONLY.search(n)]
        self.assertTrue(any("mrpt" in n for n in bad) and any("Bullet" in n for n in bad), bad)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("vs_nav_common", "robot_libraries", RobotLibraries)
