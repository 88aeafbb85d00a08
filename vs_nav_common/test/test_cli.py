#!/usr/bin/python3
"""Every offline tool and benchmark answers the command line the same way (vs_nav_common/cli.h):
--help prints the usage on stdout and exits 0; an unknown option or a malformed value prints
"TOOL: why" and the usage on stderr and exits 2. Run on the devel space's binaries
(test_cli.py DEVEL_LIB_DIR)."""
import os
import subprocess
import sys
import unittest

LIB = sys.argv.pop(1) if len(sys.argv) > 1 and not sys.argv[1].startswith("--") else ""

# (package, tool, arguments with one malformed value)
TOOLS = [
    ("vs_nav_perception", "detect_landmark", ["--features", "many"]),
    ("vs_nav_perception", "track_sequence", ["--reference", "r.png", "--K", "1,2,3", "--images", "."]),
    ("vs_nav_perception", "stereo_odometry_offline", ["--bag"]),
    ("vs_nav_perception", "bench_perception", ["tracking", "--samples", "lots"]),
    ("vs_nav_perception", "bench_features", ["--out"]),
    ("vs_nav_perception", "bench_vo", ["out", "--noise", "x"]),
    ("vs_nav_obstacles", "obstacles_offline", ["--scans", "s.txt", "--laser-pose", "1,2"]),
    ("vs_nav_obstacles", "rawlog_to_scans", ["in.rawlog", "out.txt", "--max", "-"]),
    ("vs_nav_obstacles", "bench_obstacles", ["a", "b"]),
    ("vs_nav_control", "bench_control", ["--runs", "3.5"]),
    ("vs_nav_control", "spherical_cases", ["a", "b"]),
    ("vs_nav_sim", "bench_sim", ["worlds", "ten"]),
]


def run(pkg, tool, args):
    exe = os.path.join(LIB, pkg, tool)
    return subprocess.run([exe] + args, capture_output=True, text=True, timeout=60)


class CommandLine(unittest.TestCase):
    def test_every_tool_is_there(self):
        for pkg, tool, _ in TOOLS:
            self.assertTrue(os.access(os.path.join(LIB, pkg, tool), os.X_OK), f"{pkg}/{tool} not built in {LIB}")

    def test_help_is_the_usage_on_stdout_exit_0(self):
        for pkg, tool, _ in TOOLS:
            for flag in ("--help", "-h"):
                r = run(pkg, tool, [flag])
                self.assertEqual(r.returncode, 0, f"{tool} {flag}: {r.stderr}")
                self.assertTrue(r.stdout.startswith(f"usage: {tool} "), f"{tool} {flag}: {r.stdout[:200]}")
                self.assertIn("--help", r.stdout)
                self.assertEqual(r.stderr, "", tool)

    def test_an_unknown_option_is_refused_with_the_usage_exit_2(self):
        for pkg, tool, _ in TOOLS:
            r = run(pkg, tool, ["--no-such-option", "1"])
            self.assertEqual(r.returncode, 2, f"{tool}: {r.stdout[:200]} {r.stderr[:200]}")
            self.assertTrue(r.stderr.startswith(f"{tool}: "), f"{tool}: {r.stderr[:200]}")
            self.assertIn("no-such-option", r.stderr.splitlines()[0], tool)
            self.assertIn(f"usage: {tool} ", r.stderr, tool)
            self.assertEqual(r.stdout, "", tool)

    def test_a_malformed_value_is_refused_with_the_usage_exit_2(self):
        for pkg, tool, args in TOOLS:
            r = run(pkg, tool, args)
            self.assertEqual(r.returncode, 2, f"{tool} {args}: {r.stdout[:200]} {r.stderr[:200]}")
            self.assertTrue(r.stderr.startswith(f"{tool}: "), f"{tool} {args}: {r.stderr[:200]}")
            self.assertIn(f"usage: {tool} ", r.stderr, tool)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("vs_nav_common", "cli", CommandLine)
