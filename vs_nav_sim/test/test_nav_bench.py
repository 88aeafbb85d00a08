#!/usr/bin/python3
"""The scenario benchmark's scale-out without ROS (tools/nav_bench.py, nav_shard.py,
nav_merge.py): shards of 2 and 3 cover every (scenario, run) exactly once with the sequential
seeds; the runner driven with a stand-in for run_one (fabricated results as run_one returns
and writes them, finishing out of order) gives, with --jobs 3, with two shards merged, the
sequential run's runs.csv byte for byte and its summary.md, and so do runs re-run with
--only (in a shard's output, counted as finished for the merge); a merge refuses a missing shard
(naming its runs; --partial writes what there is), a shard given twice, shards of another
benchmark, an unfinished run and a directory that is no shard; bad --jobs and --shard values
are refused; an interrupted benchmark's running runs all clean up; concurrent runs never get
one master port."""
import contextlib
import io
import json
import os
import random
import shutil
import sys
import tempfile
import threading
import time
import unittest
from types import SimpleNamespace

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import nav_bench  # noqa: E402
import nav_merge  # noqa: E402
import nav_shard  # noqa: E402

SCENARIOS = [os.path.join(HERE, "..", "scenarios", f + ".yaml") for f in ("corridor", "route_three_rooms", "thesis")]
RUNS = 3  # per scenario: 9 runs, shard 0/2 has 5, 1/2 has 4


def fake_run_one(s, k, seed, args, log_dir, stop):
    """run_one's result of run k, made up from its seed, with its files as run_one leaves them;
    it takes a random few ms, so that runs at once finish out of order."""
    time.sleep(random.uniform(0.0, 0.03))
    name = nav_shard.run_name(s.name, k)
    world, _ = nav_bench.make_run(s, k, seed, log_dir)
    write(os.path.join(log_dir, name + ".log"), "log of %s\n" % name)
    write(os.path.join(log_dir, name + "_trace.txt"), "trace of %s\n" % name)
    os.makedirs(os.path.join(log_dir, name + "_ros", "log"), exist_ok=True)
    write(os.path.join(log_dir, name + "_ros", "log", "roslaunch.log"), name)
    ok = seed % 3 != 1
    r = {"scenario": s.name, "run": k, "seed": seed, "success": ok, "collision": seed % 5 == 2,
         "timeout": not ok and seed % 2 == 0, "final_position_error": 0.01 + seed / 7e4 + 1e-7,
         "final_heading_error_deg": 0.3 + (seed % 7) / 9.0, "min_clearance": 0.2 + k / 13.0,
         "time_within_d0_pct": 12.345678, "path_length": 6.0 + k / 3.0, "time": 40.0 + seed % 11,
         "w_sign_changes": seed % 4, "target_losses": k, "recoveries": k, "re_detections": k % 2,
         "recovery_errors_px": [1.5 + k, 2.25], "image_latency_median_ms": 35.0, "behaviour":
         "GOAL_REACHED" if ok else "FAILED", "failure": "" if ok else "poster not found", "wall": 60.0 + seed,
         "world_file": world, "poster_size_given": "0.558x0.735", "size_source": "given",
         "detections_untracked": 3, "untracked_time": 2.5, "detection_ms_median": 61.0,
         "avoidance_episodes": 1 + k, "max_episodes_one_obstacle": 4 if seed == 1001 else 1,
         "livelock": seed == 1001, "time_per_metre": 7.125, "model_free_steps": 0,
         "survivors": ["nodelet (4242)"] if seed == 2 else []}
    if s.route:
        n = len(s.route)
        r.update(waypoints=n, waypoints_reached=n if ok else n - 1, waypoint_modes=[w["mode"] for w in s.route],
                 route_failure="" if ok else "waypoint %d not reached" % (n - 1),
                 leg_times=[20.123456] * (n - 1) + [None if not ok else 9.5], leg_losses=[0] * n,
                 leg_searches=[k] * n, stop_position_errors=[0.0123456] * n, stop_heading_errors_deg=[0.5] * n,
                 pass_position_errors=[])
    write(os.path.join(log_dir, name + ".json"), json.dumps(r, indent=1))
    return r


def bench(*argv):
    """tools/nav_bench.py's main on the three scenarios with the stand-in; what it printed."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        nav_bench.main(SCENARIOS + ["--runs", str(RUNS)] + list(argv))
    return out.getvalue()


def refused(fn, *argv):
    """What fn(argv) wrote to stderr or exited with, as it refused them (else the test fails)."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            fn(list(argv))
        except SystemExit as e:
            if e.code in (0, None):
                raise AssertionError("%s accepted %s" % (fn.__module__, argv))
            return err.getvalue() + (e.code if isinstance(e.code, str) else "")
    raise AssertionError("%s accepted %s" % (fn.__module__, argv))


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def read(path):
    with open(path, "rb") as f:
        return f.read()


class Shards(unittest.TestCase):
    def test_shards_cover_every_run_once_with_the_sequential_seeds(self):
        scenarios = [SimpleNamespace(name=n, runs=r) for n, r in (("a", 3), ("b", 1), ("c", 4), ("d", 2))]
        runs = nav_shard.plan(scenarios)
        self.assertEqual([(r.scenario.name, r.k, r.seed) for r in runs],
                         [("a", 0, 0), ("a", 1, 1), ("a", 2, 2), ("b", 0, 1000), ("c", 0, 2000), ("c", 1, 2001),
                          ("c", 2, 2002), ("c", 3, 2003), ("d", 0, 3000), ("d", 1, 3001)])
        self.assertEqual([r.index for r in runs], list(range(10)))
        for n in (2, 3):
            shards = [nav_shard.shard_runs(runs, i, n) for i in range(n)]
            together = sorted((r for s in shards for r in s), key=lambda r: r.index)
            self.assertEqual(together, runs)  # each once, the seeds the sequential run's
            self.assertEqual([len(s) for s in shards], [len(runs) // n + (i < len(runs) % n) for i in range(n)])
        self.assertEqual([(r.scenario.name, r.k) for r in nav_shard.shard_runs(runs, 1, 3)],
                         [("a", 1), ("c", 0), ("c", 3)])
        # --runs overrides every scenario's runs; the seeds stay k + 1000 i
        self.assertEqual([r.seed for r in nav_shard.plan(scenarios, 2)], [0, 1, 1000, 1001, 2000, 2001, 3000, 3001])

    def test_parse_shard(self):
        self.assertEqual(nav_shard.parse_shard("0/4"), (0, 4))
        self.assertEqual(nav_shard.parse_shard("3/4"), (3, 4))
        for bad in ("4/4", "-1/4", "1", "1/0", "a/b", "1/2/3", ""):
            with self.assertRaises(ValueError, msg=bad):
                nav_shard.parse_shard(bad)

    def test_bad_values_are_refused(self):
        self.assertIn("--jobs: must be an integer >= 1", refused(nav_bench.parse_args, "--jobs", "0"))
        self.assertIn("--jobs: must be an integer >= 1", refused(nav_bench.parse_args, "--jobs", "two"))
        for bad in ("2/2", "1", "x/2", "-1/3"):
            self.assertIn("--shard: must be i/N with 0 <= i < N", refused(nav_bench.parse_args, "--shard=" + bad))
        self.assertIn("--shard and --only do not go together",
                      refused(nav_bench.parse_args, "--shard", "0/2", "--only", "thesis:0"))
        self.assertIn("no shard directories given", refused(nav_merge.main, "--out", tempfile.gettempdir()))

    def test_concurrent_runs_never_share_a_master_port(self):
        ports = nav_bench.MasterPorts()
        got = []
        lock = threading.Lock()

        def take():
            for _ in range(20):
                p = ports.reserve()
                with lock:
                    got.append(p)
        threads = [threading.Thread(target=take) for _ in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(len(set(got)), 80)
        self.assertTrue(all(20000 <= p < 32768 for p in got))  # below the ephemeral range
        ports.release(got[0])
        self.assertNotIn(ports.reserve(), got)  # a released port comes back only much later


class Interruption(unittest.TestCase):
    def test_every_running_run_cleans_up(self):
        started, cleaned = set(), set()

        def run(s, k, seed, args, log_dir, stop):
            if k == 0:
                return {"wall": 0.0}
            started.add(k)
            if not stop.wait(1.0):  # never told to stop: ends as if finished, not cleaned up
                return {"wall": 1.0}
            time.sleep(0.05)  # a clean-up that takes a while
            cleaned.add(k)
            raise nav_bench.Interrupted()

        def finished(run, r, progress):
            raise KeyboardInterrupt()  # Ctrl-C as the first run ends

        todo = nav_shard.plan([SimpleNamespace(name="a", runs=4)])
        saved, nav_bench.run_one = nav_bench.run_one, run
        try:
            with self.assertRaises(KeyboardInterrupt):
                nav_bench.run_all(todo, SimpleNamespace(jobs=2), None, finished)
        finally:
            nav_bench.run_one = saved
        self.assertTrue(started)
        self.assertEqual(cleaned, started)  # each, before run_all returned


class Merge(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="test_nav_bench_")
        cls.saved, nav_bench.run_one = nav_bench.run_one, fake_run_one
        d = cls.dir
        cls.sequential = bench("--out", d("seq"))
        cls.parallel = bench("--out", d("jobs3"), "--jobs", "3")
        cls.shard0 = bench("--out", d("shard0"), "--shard", "0/2", "--jobs", "2")
        cls.shard1 = bench("--out", d("shard1"), "--shard", "1/2")

    @classmethod
    def tearDownClass(cls):
        nav_bench.run_one = cls.saved
        shutil.rmtree(cls.tmp)

    @classmethod
    def dir(cls, name):
        return os.path.join(cls.tmp, name)

    def assertSameResults(self, a, b):
        self.assertEqual(read(os.path.join(a, "runs.csv")), read(os.path.join(b, "runs.csv")))
        self.assertEqual(read(os.path.join(a, "summary.md")).decode(), read(os.path.join(b, "summary.md")).decode())

    def test_the_fabricated_benchmark_has_every_section(self):
        md = read(os.path.join(self.dir("seq"), "summary.md")).decode()
        for heading in ("## Routes", "## Runs flagged", "## Runs that left processes", "## Runs that did not succeed"):
            self.assertIn(heading, md)
        self.assertEqual(len(read(os.path.join(self.dir("seq"), "runs.csv")).decode().splitlines()), 1 + 3 * RUNS)

    def test_progress_on_each_finished_line(self):
        lines = [ln for ln in self.sequential.splitlines() if " s wall [" in ln]
        self.assertEqual([ln.split("[")[1].split(",")[0] for ln in lines], ["%d/9" % k for k in range(1, 10)])
        self.assertRegex(lines[0], r"\[1/9, 0:00:\d\d elapsed, about 0:0\d:\d\d left\]$")
        self.assertRegex(lines[-1], r"\[9/9, .* about 0:00:00 left\]$")
        self.assertIn("shard 0/2: 5 of the benchmark's 9 runs", self.shard0)
        self.assertEqual(sum(" s wall [" in ln for ln in self.shard1.splitlines()), 4)

    def test_jobs_give_the_sequential_results(self):
        self.assertSameResults(self.dir("seq"), self.dir("jobs3"))

    def test_runs_re_run_with_only_give_the_same_results(self):
        d = self.dir("only")
        shutil.copytree(self.dir("seq"), d)
        os.remove(os.path.join(d, "runs.csv"))
        printed = bench("--out", d, "--only", "corridor:1", "--only", "thesis:2", "--jobs", "2")
        self.assertIn("corridor       run  1 re-run: FAILED", printed)  # seed 1: made up to fail
        self.assertIn("[2/2, ", printed)
        self.assertSameResults(self.dir("seq"), d)

    def test_a_shard_runs_its_runs_with_the_sequential_seeds(self):
        m = nav_shard.read_manifest(self.dir("shard1"))
        self.assertEqual((m["shard"], m["shards"], m["done"]), (1, 2, [1, 3, 5, 7]))
        self.assertEqual([s["name"] for s in m["scenarios"]], ["corridor", "route_three_rooms", "thesis"])
        with open(os.path.join(self.dir("shard1"), "runs.csv")) as f:
            rows = [ln.split(",")[:3] for ln in f.read().splitlines()[1:]]
        self.assertEqual(rows, [["corridor", "1", "1"], ["route_three_rooms", "0", "1000"],
                                ["route_three_rooms", "2", "1002"], ["thesis", "1", "2001"]])

    def test_two_shards_merged_are_the_sequential_run(self):
        out = self.dir("merged")
        rows, missing = nav_merge.merge(out, [self.dir("shard1"), self.dir("shard0")])  # any order
        self.assertEqual(missing, [])
        self.assertSameResults(self.dir("seq"), out)
        seq_runs = os.path.join(self.dir("seq"), "runs")
        self.assertEqual(sorted(os.listdir(os.path.join(out, "runs"))), sorted(os.listdir(seq_runs)))
        for f in os.listdir(seq_runs):
            if f.endswith(".json"):
                a = json.loads(read(os.path.join(seq_runs, f)))
                b = json.loads(read(os.path.join(out, "runs", f)))
                self.assertEqual(b.pop("world_file"), os.path.join(out, "runs", os.path.basename(a.pop("world_file"))))
                self.assertEqual(a, b)
        self.assertTrue(os.path.isfile(os.path.join(out, "runs", "thesis_run00_ros", "log", "roslaunch.log")))

    def test_a_missing_shard_is_named_with_its_runs(self):
        out = self.dir("no_shard1")
        with self.assertRaises(nav_merge.MergeError) as e:
            nav_merge.merge(out, [self.dir("shard0")])
        self.assertIn("shard 1/2 not given: its 4 runs missing: corridor:1, route_three_rooms:0, "
                      "route_three_rooms:2, thesis:1", str(e.exception))
        self.assertFalse(os.path.exists(out))  # nothing written
        # --partial: what there is; a shard's directory never made (its task never began) is a shard missing
        rows, missing = nav_merge.merge(out, [self.dir("shard0"), self.dir("never_made")], partial=True)
        self.assertEqual([(r["scenario"], r["run"]) for r in rows],
                         [("corridor", 0), ("corridor", 2), ("route_three_rooms", 1), ("thesis", 0), ("thesis", 2)])
        self.assertEqual(len(missing), 2)
        self.assertIn("never_made: no such directory", missing[0])
        scenarios = [SimpleNamespace(name=n, runs=RUNS) for n in ("corridor", "route_three_rooms", "thesis")]
        mine = {(r.scenario.name, r.k) for r in nav_shard.shard_runs(nav_shard.plan(scenarios), 0, 2)}
        only0 = [r for r in nav_bench.rows_in(os.path.join(self.dir("seq"), "runs"), scenarios, RUNS)
                 if (r["scenario"], r["run"]) in mine]
        expected = self.dir("expected_partial")
        os.makedirs(expected)
        nav_bench.write_results(expected, only0, SimpleNamespace(rate=1.0, law="IJP"))
        self.assertSameResults(expected, out)

    def changed_shard1(self, name, change):
        """A copy of shard 1's output, its shard.json changed by change(manifest)."""
        d = self.dir(name)
        shutil.copytree(self.dir("shard1"), d)
        m = nav_shard.read_manifest(d)
        change(m)
        nav_shard.write_manifest(d, m)
        return d

    def test_an_unfinished_run_is_missing(self):
        # run 3's JSON is there (from an earlier invocation, say), but the shard did not finish it
        d = self.changed_shard1("shard1_unfinished", lambda m: m["done"].remove(3))
        with self.assertRaises(nav_merge.MergeError) as e:
            nav_merge.merge(self.dir("m_unfinished"), [self.dir("shard0"), d])
        self.assertIn("1 of its 4 runs not finished: route_three_rooms:0", str(e.exception))
        # re-run in the shard's output (--only, without --shard), it is finished: the merge is whole
        bench("--out", d, "--only", "route_three_rooms:0")
        self.assertEqual(nav_shard.read_manifest(d)["done"], [1, 3, 5, 7])
        nav_merge.merge(self.dir("m_rerun"), [self.dir("shard0"), d])
        self.assertSameResults(self.dir("seq"), self.dir("m_rerun"))

    def test_conflicts_are_refused(self):
        with self.assertRaises(nav_merge.MergeError) as e:
            nav_merge.merge(self.dir("m_twice"), [self.dir("shard0"), self.dir("shard1"), self.dir("shard0")])
        self.assertIn("shard 0/2 given twice", str(e.exception))
        other = self.changed_shard1("shard1_ijc", lambda m: m["args"].update(law="IJC"))
        with self.assertRaises(nav_merge.MergeError) as e:
            nav_merge.merge(self.dir("m_law"), [self.dir("shard0"), other])
        self.assertIn("not shards of one benchmark: --law 'IJP' vs 'IJC'", str(e.exception))
        three = self.changed_shard1("shard1of3", lambda m: m.update(shards=3))
        with self.assertRaises(nav_merge.MergeError) as e:
            nav_merge.merge(self.dir("m_n"), [self.dir("shard0"), three])
        self.assertIn("shard 0/2", str(e.exception))
        self.assertIn("shard 1/3", str(e.exception))
        edited = self.changed_shard1("shard1_edited", lambda m: m["scenarios"][2].update(sha256="0" * 64))
        with self.assertRaises(nav_merge.MergeError) as e:
            nav_merge.merge(self.dir("m_edited"), [self.dir("shard0"), edited])
        self.assertIn("the scenarios (name, runs, file digest) differ", str(e.exception))
        # the command line: a message and a non-zero exit status
        self.assertIn("nav_merge: shard 0/2 given twice",
                      refused(nav_merge.main, "--out", self.dir("m_cli"), self.dir("shard0"), self.dir("shard0")))
        self.assertFalse(os.path.exists(self.dir("m_cli")))

    def test_what_is_no_shard_is_refused(self):
        empty = self.dir("empty")
        os.makedirs(empty, exist_ok=True)
        for d, says in ((empty, "is not a benchmark output"), (self.dir("seq"), "not a shard's (no shard.json"),
                        (self.dir("nothing_here"), "no such directory")):
            with self.assertRaises(nav_merge.MergeError) as e:
                nav_merge.merge(self.dir("m_bad"), [self.dir("shard0"), d])
            self.assertIn(says, str(e.exception))
        with self.assertRaises(nav_merge.MergeError):
            nav_merge.merge(self.dir("shard0"), [self.dir("shard0"), self.dir("shard1")])  # --out a shard


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("vs_nav_sim", "nav_bench", "__main__")  # every class of this file
