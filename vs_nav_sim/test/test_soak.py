#!/usr/bin/python3
"""The soak benchmark's figures without ROS (tools/soak_bench.py): /proc's status and stat
read from their text (a command with spaces and parentheses, a zombie without VmRSS), a
process named by its ROS node (a `nodelet load` as its loader), a fake /proc read whole, the
launch's processes found by their ROS_MASTER_URI (stand-in `sleep`s, no master);
nearest-rank percentiles and the latency per window of sim time (the last window cut, what
lies beyond it in it); which navigator states count; the least-squares slope; the RSS
verdict against the bound (a growing process OVER, a flat one ok, a jump in the warm-up not
counted, a process that ended or was seen too briefly not judged); CPU % per window; the
laps driven until the minutes are spent, or N failures in a row, or a stop; summary.md's
verdict lines and tables, and the CSVs' columns; the command line's defaults and refusals,
a single-goal scenario refused."""
import contextlib
import csv
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import soak_bench as sb  # noqa: E402

STATUS = """Name:\tnodelet
Umask:\t0022
State:\tS (sleeping)
Tgid:\t4242
Pid:\t4242
VmPeak:\t 2071040 kB
VmSize:\t 2005504 kB
VmHWM:\t  612340 kB
VmRSS:\t  598016 kB
RssAnon:\t  501234 kB
Threads:\t37
"""
ZOMBIE = "Name:\tpython3\nState:\tZ (zombie)\nPid:\t77\nThreads:\t1\n"
# pid (comm) state ppid pgrp session tty tpgid flags minflt cminflt majflt cmajflt utime stime ...
STAT = "4242 (my (odd) name) S 1 4242 4242 0 -1 4194560 1000 0 3 0 1250 250 0 0 20 0 37 0 100 2005504000 149504"


def rows_of(name, pid, points, t_wall=None):
    """Sample rows of one process: points (t_sim s, rss MB[, cpu s])."""
    out = []
    for p in points:
        t, mb = p[0], p[1]
        out.append({"t_wall": t if t_wall is None else t_wall(t), "t_sim": t, "pid": pid, "name": name,
                    "rss_kb": int(round(mb * 1024)), "cpu_s": p[2] if len(p) > 2 else 0.0, "threads": 10})
    return out


def lap(k, ok=True, reached=5, time_s=180.0):
    return {"lap": k, "t_start_min": 3.0 * (k - 1), "t_end_min": 3.0 * k, "time_s": time_s, "wall_s": time_s + 1,
            "success": ok, "waypoints": 5, "waypoints_reached": reached, "collision": False,
            "behaviour": "GOAL_REACHED" if ok else "FAILED", "leg_times": "20.0;40.0;50.0;40.0;30.0",
            "latency_median_ms": 35.0, "latency_p95_ms": 60.0,
            "route_failure": "" if ok else "waypoint 2 (stop) not reached: the navigator FAILED"}


class ProcTest(unittest.TestCase):
    def test_status_and_stat(self):
        self.assertEqual(sb.parse_status(STATUS), (598016, 37))
        self.assertEqual(sb.parse_status(ZOMBIE), (None, 1))  # no memory of its own
        self.assertAlmostEqual(sb.parse_stat(STAT, 100), 15.0)  # (1250 + 250) ticks / 100
        self.assertAlmostEqual(sb.parse_stat(STAT, 250), 6.0)

    def test_process_names(self):
        manager = b"/opt/x/nodelet\0manager\0__name:=vs_nav_manager\0__log:=/tmp/a.log\0"
        loader = b"/opt/x/nodelet\0load\0vs_nav_control/Navigator\0vs_nav_manager\0__name:=navigator\0"
        self.assertEqual(sb.process_name("nodelet", manager), "vs_nav_manager")
        self.assertEqual(sb.process_name("nodelet", loader), "navigator (loader)")
        self.assertEqual(sb.process_name("rosout", b"/usr/lib/rosout\0__name:=rosout\0"), "rosout")
        self.assertEqual(sb.process_name("roslaunch", b"/usr/bin/python3\0/usr/bin/roslaunch\0-p\0"), "roslaunch")
        self.assertEqual(sb.process_name("rosmaster", b""), "rosmaster")

    def test_read_process_from_a_proc_directory(self):
        proc = tempfile.mkdtemp(prefix="soak_proc_")
        self.addCleanup(shutil.rmtree, proc)
        os.makedirs(os.path.join(proc, "4242"))
        for f, text in (("status", STATUS), ("stat", STAT), ("comm", "nodelet\n")):
            with open(os.path.join(proc, "4242", f), "w") as fh:
                fh.write(text)
        with open(os.path.join(proc, "4242", "cmdline"), "wb") as fh:
            fh.write(b"nodelet\0manager\0__name:=vs_nav_manager\0")
        self.assertEqual(sb.read_process(4242, proc=proc, ticks=100),
                         {"pid": 4242, "name": "vs_nav_manager", "rss_kb": 598016, "cpu_s": 15.0, "threads": 37})
        self.assertEqual(sb.read_process(4242, comm="nodelet", proc=proc, ticks=100)["name"], "vs_nav_manager")
        self.assertIsNone(sb.read_process(9999, proc=proc, ticks=100))  # gone

    def test_sample_finds_the_launchs_processes(self):
        # processes of "a launch": found by their ROS_MASTER_URI (nav_bench.run_processes), named
        # by __name:=; another master's process is not one of them
        uri = "http://127.0.0.1:%d" % (1 + os.getpid() % 60000)
        env = dict(os.environ, ROS_MASTER_URI=uri)
        # roslaunch gives its nodes the master by the host's name: the same port is the same master
        host = dict(env, ROS_MASTER_URI=uri.replace("127.0.0.1", "vm") + "/")
        ours = [subprocess.Popen(["sleep", "30"], env=env),
                subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)", "__name:=fake_node"], env=host)]
        other = subprocess.Popen(["sleep", "30"], env=dict(env, ROS_MASTER_URI=uri + "1"))
        try:
            deadline = time.time() + 10
            while time.time() < deadline:
                rows = sb.sample(uri, 12.34, 5.0)
                if len(rows) == 2 and all(r["name"] in ("sleep", "fake_node") for r in rows):
                    break
                time.sleep(0.05)  # the python one reads its command line a moment after it starts
            self.assertEqual(sorted((r["pid"], r["name"]) for r in rows),
                             sorted([(ours[0].pid, "sleep"), (ours[1].pid, "fake_node")]))
            for r in rows:
                self.assertEqual((r["t_wall"], r["t_sim"]), (12.3, 5.0))
                self.assertGreater(r["rss_kb"], 0)
                self.assertGreaterEqual(r["threads"], 1)
            self.assertIsNone(sb.sample(uri, 0.0, None)[0]["t_sim"])  # before the sim clock runs
        finally:
            for p in ours + [other]:
                p.kill()
                p.wait()

    def test_this_process_is_readable(self):
        p = sb.read_process(os.getpid())
        self.assertGreater(p["rss_kb"], 1000)
        self.assertGreaterEqual(p["threads"], 1)
        self.assertGreaterEqual(p["cpu_s"], 0.0)


class LatencyTest(unittest.TestCase):
    def test_percentiles_nearest_rank(self):
        v = list(range(1, 101))
        self.assertEqual([sb.percentile(v, q) for q in (50, 95, 99, 100)], [50, 95, 99, 100])
        self.assertEqual(sb.percentile([7.0], 99), 7.0)
        self.assertEqual(sb.percentile([1, 2, 3, 4], 50), 2)
        self.assertEqual(sb.percentile([1, 2, 3, 4], 51), 3)
        self.assertIsNone(sb.percentile([], 50))

    def test_windows(self):
        self.assertEqual(sb.windows(1500, 600), [(0.0, 600.0), (600.0, 1200.0), (1200.0, 1500)])
        self.assertEqual(sb.windows(1200, 600), [(0.0, 600.0), (600.0, 1200.0)])
        self.assertEqual(sb.windows(0, 600), [(0.0, 600.0)])

    def test_latency_per_window(self):
        # 0-10 min: 1..100 ms; 10-20 min: 200 ms each; 20-25 min: one of 500 ms, and one beyond the end
        lat = [(i * 5.0, (i + 1) / 1000.0) for i in range(100)]
        lat += [(600.0 + i, 0.2) for i in range(10)] + [(1300.0, 0.5), (1600.0, 0.05), (-3.0, 9.0)]
        w = sb.latency_windows(lat, 600.0, 1500.0)
        self.assertEqual([(x["start"], x["end"], x["n"]) for x in w], [(0.0, 600.0, 100), (600.0, 1200.0, 10),
                                                                         (1200.0, 1500.0, 2)])
        self.assertAlmostEqual(w[0]["p50_ms"], 50.0)
        self.assertAlmostEqual(w[0]["p95_ms"], 95.0)
        self.assertAlmostEqual(w[0]["p99_ms"], 99.0)
        self.assertAlmostEqual(w[0]["max_ms"], 100.0)
        self.assertAlmostEqual(w[1]["p99_ms"], 200.0)
        self.assertAlmostEqual(w[2]["max_ms"], 500.0)
        self.assertAlmostEqual(w[2]["p50_ms"], 50.0)
        empty = sb.latency_windows([], 600.0, 700.0)
        self.assertEqual([x["n"] for x in empty], [0, 0])
        self.assertIsNone(empty[0]["p95_ms"])

    def test_which_states_count(self):
        self.assertTrue(sb.keeps_latency("GOAL_DRIVEN", 2, 0.031))
        self.assertTrue(sb.keeps_latency("COLLISION_AVOIDANCE", 0, 0.0))
        self.assertFalse(sb.keeps_latency("GOAL_DRIVEN", 2, -1.0))  # a timer cycle
        self.assertFalse(sb.keeps_latency("GOAL_REACHED", -1, 0.04))  # between laps: the last state repeated
        self.assertFalse(sb.keeps_latency("WAITING_FOR_REFERENCE", 1, 0.04))
        self.assertFalse(sb.keeps_latency("IDLE", 0, 0.04))


class MemoryTest(unittest.TestCase):
    def test_linear_fit(self):
        slope, icpt = sb.linear_fit([0, 1, 2, 3], [1, 3, 5, 7])
        self.assertAlmostEqual(slope, 2.0)
        self.assertAlmostEqual(icpt, 1.0)
        self.assertAlmostEqual(sb.linear_fit([0, 1, 2, 3], [4, 4, 4, 4])[0], 0.0)
        self.assertAlmostEqual(sb.linear_fit([0, 1, 2, 3], [0, 1, 0, 1])[0], 0.2)
        self.assertIsNone(sb.linear_fit([1], [2]))
        self.assertIsNone(sb.linear_fit([2, 2], [1, 3]))

    def samples(self):
        minutes = range(0, 61)
        grows = rows_of("vs_nav_manager", 100, [(60 * m, 500 + 0.5 * m) for m in minutes])  # 30 MB/hour
        # flat with noise, and a jump of 200 MB inside the warm-up (a cache filled once): not growth
        flat = rows_of("simulator", 200, [(60 * m, (100 if m < 4 else 300) + (0.3 if m % 2 else -0.3))
                                          for m in minutes])
        ended = rows_of("simulator_goal", 300, [(60 * m, 60 + m) for m in range(0, 4)])  # render_reference, lap 1
        late = rows_of("late", 400, [(60 * m, 10 + 5 * m) for m in range(50, 61)])  # 10 min: too short to judge
        return grows + flat + ended + late

    def test_rss_verdicts(self):
        g = {x["name"]: x for x in sb.rss_growth(self.samples(), 300.0, 20.0)}
        self.assertEqual(g["vs_nav_manager"]["verdict"], "OVER")
        self.assertAlmostEqual(g["vs_nav_manager"]["slope_mb_h"], 30.0, places=1)
        self.assertAlmostEqual(g["vs_nav_manager"]["start_mb"], 502.5, places=2)  # the sample at 5 min
        self.assertAlmostEqual(g["vs_nav_manager"]["end_mb"], 530.0, places=2)
        self.assertAlmostEqual(g["vs_nav_manager"]["growth_mb"], 27.5, places=2)
        self.assertEqual(g["vs_nav_manager"]["n"], 56)
        self.assertEqual(g["simulator"]["verdict"], "ok")
        self.assertLess(abs(g["simulator"]["slope_mb_h"]), 1.0)
        self.assertAlmostEqual(g["simulator"]["first_mb"], 99.7, places=2)
        self.assertAlmostEqual(g["simulator"]["peak_mb"], 300.3, places=2)
        self.assertIn("ended at 3.0 min", g["simulator_goal"]["verdict"])
        self.assertIn("10 min of samples after the warm-up, 15 needed", g["late"]["verdict"])
        # the bound is the slope's: 30 MB/hour is within 40
        self.assertEqual({x["name"]: x["verdict"] for x in sb.rss_growth(self.samples(), 300.0, 40.0)}[
            "vs_nav_manager"], "ok")
        # nothing after the warm-up
        short = sb.rss_growth(rows_of("a", 1, [(0, 10), (60, 10)]), 300.0, 20.0)
        self.assertEqual(short[0]["verdict"], "no sample after the warm-up (not judged)")

    def test_rows_read_back_from_csv(self):
        # the figures from samples.csv's text (strings) are those from the rows in memory
        buf = io.StringIO()
        wr = csv.DictWriter(buf, fieldnames=sb.SAMPLE_COLUMNS)
        wr.writeheader()
        for r in self.samples():
            wr.writerow(r)
        back = list(csv.DictReader(io.StringIO(buf.getvalue())))
        self.assertEqual(list(back[0].keys()), ["t_wall", "t_sim", "pid", "name", "rss_kb", "cpu_s", "threads"])
        a = sb.rss_growth(self.samples(), 300.0, 20.0)
        b = sb.rss_growth(back, 300.0, 20.0)
        self.assertEqual([x["verdict"] for x in a], [x["verdict"] for x in b])
        self.assertAlmostEqual(a[0]["slope_mb_h"] or 0, b[0]["slope_mb_h"] or 0, places=3)

    def test_cpu_per_window(self):
        # 30 % of a core for 10 min, then 150 % (two busy threads) for 10 min, then 5 min at 0
        pts, cpu = [], 0.0
        for m in range(0, 26):
            pts.append((60.0 * m, 100.0, cpu))
            cpu += 18.0 if m < 10 else (90.0 if m < 20 else 0.0)
        c = sb.cpu_windows(rows_of("vs_nav_manager", 100, pts), 600.0, 1500.0)[(100, "vs_nav_manager")]
        self.assertEqual(len(c["windows"]), 3)
        self.assertAlmostEqual(c["windows"][0], 30.0)
        self.assertAlmostEqual(c["windows"][1], 150.0)
        self.assertAlmostEqual(c["windows"][2], 0.0)
        self.assertAlmostEqual(c["whole"], 100.0 * (180 + 900) / 1500.0)
        # a window without a sample
        c = sb.cpu_windows(rows_of("x", 1, [(0, 1, 0.0), (60, 1, 6.0)]), 600.0, 1500.0)[(1, "x")]
        self.assertAlmostEqual(c["windows"][0], 10.0)
        self.assertEqual(c["windows"][1:], [None, None])


class LapsTest(unittest.TestCase):
    def drive(self, outcomes, duration_s=600.0, max_failed=3, stop_after=None):
        """laps_until with laps of 190 s of sim time each, succeeding as `outcomes` says (then always)."""
        t = [0.0]
        done = []

        def run_lap(k):
            t[0] += 190.0
            done.append(k)
            ok = outcomes[k - 1] if k <= len(outcomes) else True
            return lap(k, ok)
        stopped = (lambda: stop_after is not None and len(done) >= stop_after)
        return sb.laps_until(run_lap, lambda: t[0], duration_s, stopped, max_failed), done

    def test_until_the_minutes_are_spent(self):
        (rows, why), done = self.drive([])
        self.assertEqual(why, "done")
        self.assertEqual(done, [1, 2, 3, 4])  # 570 s < 600 after 3: a 4th, finished
        self.assertEqual([r["lap"] for r in rows], [1, 2, 3, 4])

    def test_failures_in_a_row_stop_it(self):
        (rows, why), done = self.drive([True, False, False, True, False, False, False], duration_s=1e9)
        self.assertEqual(why, "3 laps in a row failed")
        self.assertEqual(done, [1, 2, 3, 4, 5, 6, 7])
        (rows, why), _ = self.drive([False], duration_s=1e9, max_failed=1)
        self.assertEqual((len(rows), why), (1, "1 laps in a row failed"))

    def test_a_stop(self):
        (rows, why), done = self.drive([], duration_s=1e9, stop_after=2)
        self.assertEqual((why, done), ("interrupted", [1, 2]))

    def test_lap_row(self):
        r = {"time": 181.23456, "success": True, "waypoints": 5, "waypoints_reached": 5, "collision": False,
             "behaviour": "GOAL_REACHED", "leg_times": [20.123456, 40.0, None, 50.0, 30.0],
             "image_latency_median_ms": 35.01234, "image_latency_p95_ms": float("nan"), "route_failure": ""}
        row = sb.lap_row(2, r, 190.0, 371.3, 182.0)
        self.assertEqual(row["leg_times"], "20.1235;40.0;-;50.0;30.0")
        self.assertEqual((row["t_start_min"], row["t_end_min"], row["time_s"]), (3.17, 6.19, 181.2))
        self.assertEqual(sorted(row), sorted(sb.LAP_COLUMNS))
        bad = sb.lap_row(3, {}, 0.0, 10.0, 10.0)  # a monitor that said nothing
        self.assertFalse(bad["success"])


class SummaryTest(unittest.TestCase):
    CFG = {"window_s": 600.0, "warmup_s": 300.0, "rss_bound": 20.0, "sim_s": 3650.0}

    def info(self, **kw):
        d = {"scenario": "route_loop", "minutes": 60, "rate": 1.0, "wall_s": 3700.0, "sim_s": 3650.0,
             "ended": "done", "survivors": [], "sample_s": 60, "samples": 62}
        d.update(kw)
        return d

    def samples(self):
        return (rows_of("vs_nav_manager", 100, [(60 * m, 500 + 0.05 * m, 20.0 * m) for m in range(61)]) +
                rows_of("simulator", 200, [(60 * m, 250.0, 30.0 * m) for m in range(61)]))

    def test_all_good(self):
        laps = [lap(k) for k in range(1, 21)]
        lat = [(t * 10.0, 0.03 + (t % 10) / 1000.0) for t in range(365)]
        fig = sb.figures(laps, self.samples(), lat, self.CFG)
        md = sb.summary(self.info(), laps, fig, self.CFG)
        self.assertIn("**Every waypoint reached: yes** — 100/100 waypoints over 20 laps, 20/20 laps succeeded", md)
        self.assertIn("**Memory: every process within 20 MB/hour** (2 judged)", md)
        self.assertIn("grows by at most 20 MB per hour", md)
        self.assertIn("| vs_nav_manager | 100 |", md)
        self.assertIn("| 0-10 | 10-20 | 20-30 | 30-40 | 40-50 | 50-60 | 60-60.8 | whole |", md)
        self.assertIn("| simulator | 200 | 50.0 | 50.0 |", md)  # 30 s of CPU per 60 s
        self.assertIn("| 0-10 | 60 | 34.0 | 39.0 | 39.0 | 39.0 |", md)
        self.assertIn("Lap time of the laps that succeeded: median 180.0 s", md)
        self.assertEqual(len(fig["latency"]), 7)

    def test_failures_said(self):
        laps = [lap(1), lap(2, ok=False, reached=2), lap(3)]
        samples = self.samples() + rows_of("leaky", 300, [(60 * m, 100 + m) for m in range(61)])
        fig = sb.figures(laps, samples, [], self.CFG)
        md = sb.summary(self.info(survivors=["nodelet (4242, busiest threads 4243:10)"]), laps, fig, self.CFG)
        self.assertIn("**Every waypoint reached: no** — 12/15 waypoints over 3 laps, 2/3 laps succeeded; failed: "
                      "lap 2 (waypoint 2 (stop) not reached: the navigator FAILED)", md)
        self.assertIn("**Memory: 1 of 3 processes over 20 MB/hour**: leaky 60.0 MB/hour", md)
        self.assertIn("| leaky | 300 | 100.0 | 105.0 | 160.0 | 160.0 | +55.0 | +60.0 | OVER |", md)
        self.assertIn("Left running after the launch ended (killed): nodelet (4242", md)
        self.assertIn("| 2 | 3.0 | 180.0 | 2/5 | 20.0;40.0;50.0;40.0;30.0 | FAILED: waypoint 2", md)

    def test_too_short_to_judge(self):
        cfg = dict(self.CFG, sim_s=600.0)
        samples = rows_of("simulator", 200, [(60 * m, 250.0) for m in range(11)])
        md = sb.summary(self.info(minutes=10, sim_s=600.0), [], sb.figures([], samples, [], cfg), cfg)
        self.assertIn("**Memory: not judged**", md)
        self.assertIn("**Every waypoint reached: no** — 0/0 waypoints over 0 laps", md)

    def test_outputs_written(self):
        out = tempfile.mkdtemp(prefix="soak_out_")
        self.addCleanup(shutil.rmtree, out)
        laps = [lap(1), lap(2)]
        md = sb.write_outputs(out, self.info(), laps, self.samples(), [(1.0, 0.03), (700.0, 0.04)], self.CFG)
        with open(os.path.join(out, "summary.md")) as f:
            self.assertEqual(f.read(), md)
        with open(os.path.join(out, "latency.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(list(rows[0].keys()), sb.LATENCY_COLUMNS)
        self.assertEqual((rows[0]["n"], rows[0]["p50_ms"], rows[1]["max_ms"], rows[2]["n"]), ("1", "30.0", "40.0", "0"))
        with open(os.path.join(out, "laps.csv")) as f:
            self.assertEqual(next(csv.reader(f)), sb.LAP_COLUMNS)
        with open(os.path.join(out, "soak.json")) as f:
            doc = json.load(f)
        self.assertEqual(sorted(doc), ["config", "cpu", "info", "laps", "latency", "memory"])
        self.assertEqual([g["name"] for g in doc["memory"]], ["simulator", "vs_nav_manager"])


class CommandLineTest(unittest.TestCase):
    def test_defaults(self):
        a = sb.parse_args([])
        self.assertEqual((a.minutes, a.sample_s, a.window_minutes, a.warmup_minutes, a.rss_bound, a.rate),
                         (60.0, 60.0, 10.0, 5.0, 20.0, 1.0))
        self.assertEqual(os.path.basename(a.scenario), "route_loop.yaml")
        self.assertTrue(a.out.endswith(os.path.join("results", "soak")))
        a = sb.parse_args(["--minutes", "12.5", "--warmup-minutes", "0", "--launch-arg", "stereo:=false"])
        self.assertEqual((a.minutes, a.warmup_minutes, a.launch_arg), (12.5, 0.0, ["stereo:=false"]))

    def test_refusals(self):
        for argv, says in ((["--minutes", "0"], "--minutes: must be a number > 0"),
                           (["--minutes", "an hour"], "--minutes: must be a number > 0"),
                           (["--warmup-minutes", "-1"], "--warmup-minutes: must be a number >= 0"),
                           (["--rss-bound", "inf"], "--rss-bound: must be a number > 0"),
                           (["--max-failed-laps", "0"], "--max-failed-laps must be >= 1"),
                           (["--launch-arg", "stereo=false"], "--launch-arg takes NAME:=VALUE")):
            err = io.StringIO()
            with self.assertRaises(SystemExit), contextlib.redirect_stderr(err):
                sb.parse_args(argv)
            self.assertIn(says, err.getvalue(), argv)

    def test_scenarios(self):
        s = sb.check_scenario(sb.DEFAULT_SCENARIO)
        self.assertEqual(len(s.route), 5)
        self.assertLess(sb.loop_gap(s), 0.01)  # route_loop comes back to its first waypoint
        with self.assertRaises(sb.SoakError) as e:
            sb.check_scenario(os.path.join(HERE, "..", "scenarios", "thesis.yaml"))
        self.assertIn("is a single goal", str(e.exception))
        with self.assertRaises(sb.SoakError):
            sb.check_scenario(os.path.join(HERE, "no_such_scenario.yaml"))


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("vs_nav_sim", "soak", "__main__")  # every class of this file
