#!/usr/bin/python3
"""The scenario benchmark: ./vsnav bench nav [SCENARIO.yaml | DIR ...] [--runs N] [--jobs N] [--shard i/N] [...]

Runs every run of every scenario headless (navigate.launch with its own ROS master per
run), scores it with vs_nav_sim's nav_monitor.py against the ground truth and writes
results/nav/runs.csv (one row per run) and results/nav/summary.md (per scenario: rates with
Wilson 95 % intervals, medians). Scenario files: vs_nav_sim/README.md, "Scenarios".
Randomization is uniform and seeded: run k of a scenario uses seed k + 1000 * (its
position in the sorted list), so a run is repeatable as far as the closed loop is.
The poster's size is the goal's: the scenario's poster_size, or, when the scenario is
silent, the size of the world's poster the reference shows (said in the output); none when
the scenario says `poster_size: unknown` or with --poster-size none (measured from the
motion); --poster-size-factor F gives every size F times too large (the mismatch check).
A route scenario (`route:`) runs the same way, launched with scenario:= a copy of the
scenario file with the run's world and start (render_reference.py sends the route from it,
each waypoint's reference and size its own), scored waypoint by waypoint at the navigator's
hand-overs; its rows carry the route columns (ROUTE_COLUMNS, lists ';'-joined), empty for a
single goal.
--jobs N runs N runs at once, each isolated (its own master port, ROS_HOME, ROS_LOG_DIR and
TMPDIR under OUT/runs/NAME_runKK_ros/, its own files and bag); runs.csv and summary.md are
the sequential run's, rows in the sequential order. The runs are real-time closed loops: a
machine running more than it has cores for changes their results (docs/benchmark.md).
--shard i/N runs only the runs whose index in the sequential list is i modulo N, same seeds
(tools/nav_shard.py), and writes OUT/shard.json; ./vsnav bench merge (tools/nav_merge.py)
puts the shards' outputs together as the sequential run's. Each finished run's line ends
with the progress: runs finished of all, the elapsed wall time and an estimate of the rest.
"""
import argparse
import csv
import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.parse
from concurrent import futures

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MONITOR = os.path.join(ROOT, "vs_nav_sim", "scripts", "nav_monitor.py")
try:
    import vs_nav_sim  # noqa: F401 (the devel space's, catkin_python_setup)
except ImportError:  # a source tree without a built devel space
    sys.path.insert(0, os.path.join(ROOT, "vs_nav_sim", "src"))
from vs_nav_sim import scenario  # noqa: E402
from vs_nav_sim.scoring import loop_measures  # noqa: E402
from vs_nav_sim.world import WorldError, load_world  # noqa: E402
from nav_shard import (MANIFEST, manifest, parse_shard, plan, read_manifest, run_name, shard_runs,  # noqa: E402
                       write_manifest)
from nav_summary import summary  # noqa: E402
COLUMNS = ["scenario", "run", "seed", "success", "collision", "timeout", "final_position_error",
           "final_heading_error_deg", "min_clearance", "time_within_d0_pct", "path_length", "time",
           "mean_abs_dw", "w_sign_changes", "lambda_switches", "target_losses", "recoveries", "re_detections",
           "image_latency_median_ms", "behaviour", "failure", "recovery_error_median_px", "poster_size_given",
           "size_source", "false_success", "not_found_but_visible", "detections_untracked", "untracked_time",
           "detection_ms_median", "max_detection_gap_s", "avoidance_episodes", "max_episodes_one_obstacle",
           "livelock", "time_per_metre", "model_free_steps"]
# a route run's (vs_nav_sim.scoring.score_route), empty for a single goal: per waypoint in route
# order (leg_*), per stop waypoint (stop_*), per pass waypoint (pass_*); "-" where not reached
ROUTE_COLUMNS = ["waypoints", "waypoints_reached", "waypoint_modes", "route_failure", "leg_times", "leg_losses",
                 "leg_searches", "stop_position_errors", "stop_heading_errors_deg", "pass_position_errors"]
COLUMNS += ROUTE_COLUMNS


def cell(v):
    """A runs.csv value: floats to 4 decimals, lists ';'-joined ("-" for None), else as is."""
    if isinstance(v, float):
        return round(v, 4)
    if isinstance(v, list):
        return ";".join("-" if x is None else str(round(x, 4) if isinstance(x, float) else x) for x in v)
    return v


def csv_row(r):
    """A result's runs.csv row (the columns it lacks empty)."""
    return {c: cell(r.get(c)) for c in COLUMNS}


def write_csv(path, rows):
    """runs.csv of `rows`, in their order."""
    with open(path, "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        wr.writeheader()
        for r in rows:
            wr.writerow(csv_row(r))


def write_results(out, rows, args):
    """OUT/runs.csv and OUT/summary.md of `rows` (the sequential order); the summary's text.
    The one writer of both: a sequential run, a parallel one, a shard and a merge."""
    write_csv(os.path.join(out, "runs.csv"), rows)
    md = summary(rows, args)
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write(md)
    return md


def goal_poster_size(s, args):
    """The size the goal gives (m, m), or None, and where it came from. A route's sizes are
    render_reference.py's, per waypoint, from the run's scenario file: none given here."""
    if s.route:
        return None, "per waypoint, by render_reference.py from the scenario"
    if args.poster_size == "none":
        return None, "not given"
    ps, where = scenario.goal_poster_size(s)
    if ps is None:
        return None, where
    f = args.poster_size_factor
    return [f * ps[0], f * ps[1]], where + ("" if f == 1 else ", x%g" % f)


def make_run(s, k, seed, tmp):
    """The world file of run k (randomized start and obstacles) and the world's document."""
    path = os.path.join(tmp, "%s_run%02d_world.yaml" % (s.name, k))
    world = scenario.run_world(s, k, seed)
    yaml.safe_dump(world, open(path, "w"), default_flow_style=None, sort_keys=False)
    return path, world


def make_run_scenario(s, k, world_path, world):
    """A route scenario's file for run k: the scenario's own document with the run's world and
    start (navigate.launch scenario:= it; the simulator and render_reference.py read it)."""
    from vs_nav_sim.world import read_document
    doc = dict(read_document(s.file))
    doc["world"] = world_path
    doc["start"] = list(world["robot"]["start"])
    path = os.path.join(os.path.dirname(world_path), "%s_run%02d_scenario.yaml" % (s.name, k))
    yaml.safe_dump(doc, open(path, "w"), default_flow_style=None, sort_keys=False)
    return path


def route_args(s):
    """nav_monitor.py's --waypoint arguments of a route scenario."""
    out = []
    for w in s.route:
        out += ["--waypoint"] + [str(v) for v in w["pose"]] + [w["mode"], str(w.get("switch_distance", 0.0))]
    return out


def port_free(port):
    with socket.socket() as sock:
        try:
            sock.bind(("", port))
        except OSError:
            return False
        return True


class MasterPorts:
    """The runs' ROS master ports. Never one that another run of this benchmark holds; below
    the kernel's ephemeral range (Linux: 32768-60999), so that no node's socket (every node's
    XML-RPC server takes an ephemeral port) can take it between the check and roscore's bind;
    handed out in turn, so that a port comes back only long after its master stopped, from a
    place that depends on the process, so that two invocations on one machine (two shards)
    rarely try the same port at the same moment."""
    FIRST, COUNT = 20000, 10000

    def __init__(self):
        self.lock = threading.Lock()
        self.in_use = set()
        self.next = os.getpid() % self.COUNT

    def reserve(self):
        with self.lock:
            for _ in range(self.COUNT):
                port = self.FIRST + self.next
                self.next = (self.next + 1) % self.COUNT
                if port not in self.in_use and port_free(port):
                    self.in_use.add(port)
                    return port
        raise RuntimeError("nav_bench: no free port in %d-%d" % (self.FIRST, self.FIRST + self.COUNT - 1))

    def release(self, port):
        with self.lock:
            self.in_use.discard(port)


PORTS = MasterPorts()


class Interrupted(Exception):
    """The benchmark was stopped (Ctrl-C, SIGTERM) while a run ran: the run has no result."""


def run_one(s, k, seed, args, log_dir, stop):
    """Run k of scenario s with seed `seed`: its files in log_dir, its result returned (and in
    its JSON). `stop` (a threading.Event) set: the run stops its processes and raises Interrupted."""
    name = run_name(s.name, k)
    world, world_doc = make_run(s, k, seed, log_dir)
    gx, gy, gyaw = s.goal
    # what the run's processes write of their own (ROS logs, rospack's cache, render_reference.py's
    # route) goes under the run's directory: two runs at once share no file
    ros_dir = os.path.join(log_dir, name + "_ros")
    shutil.rmtree(ros_dir, ignore_errors=True)  # never an earlier invocation's logs
    os.makedirs(os.path.join(ros_dir, "tmp"))
    port = PORTS.reserve()
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_HOME=ros_dir,
               ROS_LOG_DIR=os.path.join(ros_dir, "log"), TMPDIR=os.path.join(ros_dir, "tmp"))
    log = open(os.path.join(log_dir, name + ".log"), "w")
    out = os.path.join(log_dir, name + ".json")
    if os.path.exists(out):
        os.remove(out)  # never report an earlier invocation's run
    master = mon = launch = None
    hogs = []
    died = False
    size, _ = goal_poster_size(s, args)
    try:
        # the master first, then the scorer, then the nodes: the scorer sees every message
        master = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=log, stderr=subprocess.STDOUT,
                                  start_new_session=True)
        for _ in range(100):
            try:
                socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
                break
            except OSError:
                time.sleep(0.1)
        cmd = [sys.executable, MONITOR, "--world", world, "--goal", str(gx), str(gy), str(gyaw),
               "--timeout", str(s.timeout_s), "--out", out, "--trace", os.path.join(log_dir, name + "_trace.txt")]
        if args.snapshots:
            # runs at once, or shards sharing the directory: each run's own
            many = args.jobs > 1 or args.shard
            cmd += ["--snapshots", os.path.join(args.snapshots, name) if many else args.snapshots]
        cmd += route_args(s)
        for f in s.faults:
            cmd += ["--fault", f]
        if s.expect_stop_within_s is not None:
            cmd += ["--expect-stop-within", str(s.expect_stop_within_s)]
        mon = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT)
        # the scorer has subscribed when it says so (it sets /nav_monitor_ready)
        import rosgraph
        master_api = rosgraph.Master("/nav_bench", master_uri=env["ROS_MASTER_URI"])
        for _ in range(300):
            if stop.is_set():
                raise Interrupted()
            try:
                if master_api.hasParam("/nav_monitor_ready"):
                    break
            except Exception:  # noqa: BLE001 (the master is still starting)
                pass
            if mon.poll() is not None:
                break
            time.sleep(0.1)
        # a route: its waypoints from the run's copy of the scenario file
        route = ["scenario:=" + make_run_scenario(s, k, world, world_doc)] if s.route else []
        # a process fault: the simulator must outlive the manager (not required) to show the stop
        if any(scenario.is_process_fault(scenario.fault(f)[0]) for f in s.faults):
            route.append("manager_required:=false")
        # the bag of record:=true (a --launch-arg) is the run's; unused otherwise
        launch = subprocess.Popen(
            ["roslaunch", "-p", str(port), "vs_nav_sim", "navigate.launch", "world:=" + world,
             "goal:=[%f, %f, %f]" % (gx, gy, math.radians(gyaw)), "rate_factor:=%g" % args.rate,
             "law:=" + args.law, "poster_size:=[%s]" % (", ".join("%g" % v for v in size) if size else ""),
             "bag:=" + os.path.join(log_dir, name + ".bag")] + route + args.launch_arg,
            env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        # starvation: busy loops at nice 0 taking cores for the whole run (issue 22)
        hogs = [subprocess.Popen(["/usr/bin/python3", "-c", "while True: pass"], stdout=subprocess.DEVNULL,
                                 stderr=subprocess.DEVNULL) for _ in range(args.cpu_hog)]
        t0 = time.time()
        limit = t0 + 60 + 3 * s.timeout_s / max(args.rate, 0.25)
        while mon.poll() is None:
            if stop.is_set():
                raise Interrupted()
            if launch.poll() is not None and not died:
                died = True  # a required node died: let the monitor write what it saw
                log.write("nav_bench: the launch ended (exit %s) before the monitor\n" % launch.returncode)
                mon.send_signal(signal.SIGINT)
            if time.time() > limit:
                log.write("nav_bench: the monitor did not finish\n")
                mon.kill()
            time.sleep(0.5)
    finally:
        for h in hogs:
            h.kill()
            h.wait()
        survivors = end_processes(launch, mon, master, env["ROS_MASTER_URI"])
        PORTS.release(port)
        # anything of the run still alive (a nodelet manager that did not stop on unload)
        # would share the machine with every later run: killed, and said in the result
        if survivors:
            log.write("nav_bench: still running after the launch ended, killed: %s\n" % ", ".join(survivors))
        log.close()
        if stop.is_set() and os.path.exists(out):
            os.remove(out)  # the scorer stopped with the benchmark (Ctrl-C): what it wrote is half a run
    if stop.is_set():
        raise Interrupted()
    wall = time.time() - t0
    if not os.path.exists(out):
        r = {"scenario": s.name, "run": k, "seed": seed, "success": False, "collision": False, "timeout": False,
             "behaviour": "NO_RESULT", "failure": "the monitor wrote nothing (see the log)", "wall": wall,
             "survivors": survivors}
        if s.route:
            r.update(waypoints=len(s.route), waypoints_reached=0, route_failure="the monitor wrote nothing")
        json.dump(r, open(out, "w"), indent=1)
        return r
    r = json.load(open(out))
    r.update(scenario=s.name, run=k, seed=seed, wall=wall, world_file=world, cpu_hog=args.cpu_hog,
             poster_size_given="%gx%g" % tuple(size) if size else ("per waypoint" if s.route else "no"))
    loop_measures(r, load_world(world))
    r["survivors"] = survivors
    if died:
        r["success"] = False
        r["timeout"] = False
        # the log relative to OUT: a shard's result says what a sequential run's says
        r["failure"] = "a required node died (see runs/%s)" % os.path.basename(log.name)
    json.dump(r, open(out, "w"), indent=1)
    return r


def end_processes(launch, mon, master, master_uri):
    """Stops a run's launch, scorer and master (None: not started) and kills every process
    left that was the run's (its ROS master URI); returns what was left, 'name (pid)' each."""
    if launch is not None:
        try:
            os.killpg(launch.pid, signal.SIGINT)
            # roslaunch gives its nodes 15 s after SIGINT, then SIGTERM and 2 s: killed before
            # that, it would leave a node that hangs orphaned
            launch.wait(timeout=25)
        except (subprocess.TimeoutExpired, ProcessLookupError):
            try:
                os.killpg(launch.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            launch.wait()
    for p in (mon, master):
        if p is None:
            continue
        if p.poll() is None:
            p.kill() if p is mon else os.killpg(p.pid, signal.SIGINT)
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL) if p is master else p.kill()
    return kill_survivors(master_uri)


def master_port(uri):
    """The port of a ROS_MASTER_URI (None when it has none)."""
    try:
        return urllib.parse.urlsplit(uri).port
    except ValueError:
        return None


def run_processes(master_uri):
    """The processes whose environment has a ROS_MASTER_URI on this one's port: the run's
    (roslaunch starts every node in a session of its own, so process groups do not find them;
    and it gives them the master as http://HOSTNAME:PORT/, not as the runner wrote it)."""
    port = master_port(master_uri)
    found = []
    for d in os.listdir("/proc"):
        if not d.isdigit() or int(d) == os.getpid():
            continue
        try:
            with open("/proc/%s/environ" % d, "rb") as f:
                uris = [e[len(b"ROS_MASTER_URI="):].decode(errors="replace") for e in f.read().split(b"\0")
                        if e.startswith(b"ROS_MASTER_URI=")]
            if not uris or master_port(uris[0]) != port:
                continue
            with open("/proc/%s/comm" % d) as f:
                found.append((int(d), f.read().strip()))
        except OSError:  # gone, or not ours
            continue
    return found


def thread_ticks(pid):
    """'tid:ticks' of a process's busiest threads (user + system clock ticks): what a process
    left spinning was doing, for its run's result."""
    out = []
    try:
        for t in os.listdir("/proc/%d/task" % pid):
            with open("/proc/%d/task/%s/stat" % (pid, t)) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            out.append((int(fields[11]) + int(fields[12]), t))
    except OSError:
        pass
    return ", ".join("%s:%d" % (t, n) for n, t in sorted(out, reverse=True)[:3])


def kill_survivors(master_uri):
    """Kills what is left of the run (SIGTERM, then SIGKILL); returns 'name (pid) threads'
    for each."""
    left = run_processes(master_uri)
    found = ["%s (%d, busiest threads %s)" % (name, pid, thread_ticks(pid)) for pid, name in left]
    for sig in (signal.SIGTERM, signal.SIGKILL):
        for pid, _ in left:
            try:
                os.kill(pid, sig)
            except ProcessLookupError:
                pass
        if left:
            time.sleep(2.0)
        left = [(p, n) for p, n in left if os.path.exists("/proc/%d" % p)]
    return found


def clock(seconds):
    """h:mm:ss"""
    s = int(round(seconds))
    return "%d:%02d:%02d" % (s // 3600, s // 60 % 60, s % 60)


class Progress:
    """The progress of `total` runs, `jobs` at a time: finished of all, the elapsed wall time,
    and the time left, estimated as the mean wall time per finished run x the runs left / jobs."""

    def __init__(self, total, jobs):
        self.total, self.jobs = total, jobs
        self.t0 = time.time()
        self.walls = []

    def finished(self, wall):
        """A run finished after `wall` s: the progress text for its line."""
        self.walls.append(wall)
        left = sum(self.walls) / len(self.walls) * (self.total - len(self.walls)) / self.jobs
        return "%d/%d, %s elapsed, about %s left" % (len(self.walls), self.total, clock(time.time() - self.t0),
                                                     clock(left))


def run_all(todo, args, log_dir, finished):
    """Runs the runs `todo` (nav_shard.Run), args.jobs at a time, each run_one in a thread of
    its own (they wait on processes); calls finished(run, result, progress text) in this
    thread as each ends, those ending together in the sequential order. Interrupted (Ctrl-C,
    SIGTERM, an error) it stops the running runs and returns only once each has cleaned up."""
    stop = threading.Event()
    progress = Progress(len(todo), args.jobs)

    def timed(run):
        t = time.time()
        r = run_one(run.scenario, run.k, run.seed, args, log_dir, stop)
        return r, time.time() - t

    pool = futures.ThreadPoolExecutor(max_workers=args.jobs)
    try:
        running = {pool.submit(timed, run): run for run in todo}
        pending = set(running)
        while pending:
            done, pending = futures.wait(pending, timeout=1.0, return_when=futures.FIRST_COMPLETED)
            for f in sorted(done, key=lambda f: running[f].index):
                r, wall = f.result()
                finished(running[f], r, progress.finished(wall))
    except BaseException:
        stop.set()
        raise
    finally:
        # the runs not begun never begin; the running ones, stopped, clean up (their killpg of
        # the launch, the scorer, the master and the survivors) before the benchmark ends
        pool.shutdown(wait=True, cancel_futures=True)


def print_run(s, k, r, progress):
    """A finished run's lines: its outcome, then its route, then what it left running."""
    print("nav_bench: %-14s run %2d: %-7s %s, error %.3f m %.1f deg, clearance %.3f m, %.0f s sim, %.0f s wall [%s]" % (
        s.name, k, "ok" if r.get("success") else "FAILED", r.get("behaviour"),
        r.get("final_position_error", float("nan")), r.get("final_heading_error_deg", float("nan")),
        r.get("min_clearance", float("nan")), r.get("time", float("nan")), r["wall"], progress), flush=True)
    if "waypoints" in r:
        print("nav_bench: %-14s run %2d route: %s/%s waypoints reached%s" % (
            s.name, k, r.get("waypoints_reached"), r.get("waypoints"),
            (": " + r["route_failure"]) if r.get("route_failure") else ""), flush=True)
    if r.get("survivors"):
        print("nav_bench: %-14s run %2d left running (killed): %s" % (s.name, k, ", ".join(r["survivors"])),
              flush=True)


def rows_in(log_dir, scenarios, runs):
    """The results in log_dir of the runs of the benchmark, in the sequential order (an
    earlier result gets the loop's measures)."""
    order = {s.name: i for i, s in enumerate(scenarios)}
    rows = []
    for f in sorted(os.listdir(log_dir)):
        if f.endswith(".json"):
            r = json.load(open(os.path.join(log_dir, f)))
            if "livelock" not in r and r.get("world_file") and os.path.exists(r["world_file"]):
                loop_measures(r, load_world(r["world_file"]))  # a run from before the loop's measures
            if r.get("scenario") in order and r.get("run", 0) < (runs or scenarios[order[r["scenario"]]].runs):
                rows.append(r)
    rows.sort(key=lambda r: (order[r["scenario"]], r["run"]))
    return rows


def jobs_arg(text):
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError("must be an integer >= 1 (the runs at once); got %r" % text)
    return n


def shard_arg(text):
    try:
        return parse_shard(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], epilog=(
        "Many runs: --jobs N on one machine; on a cluster, one --shard i/N per task, each into its own "
        "--out, then ./vsnav bench merge --out DIR SHARD_DIR... (docs/benchmark.md)."))
    ap.add_argument("scenarios", nargs="*", default=[os.path.join(ROOT, "vs_nav_sim", "scenarios")])
    ap.add_argument("--runs", type=int, help="runs per scenario (default: the scenario's)")
    ap.add_argument("--rate", type=float, default=1.0,
                    help="sim rate factor (1.0: the nodes keep up on 2 cores; faster starves the camera chain)")
    ap.add_argument("--cpu-hog", type=int, default=0, metavar="N",
                    help="N busy loops (nice 0) running through every run: a starved machine (issue 22's starvation)")
    ap.add_argument("--law", default="IJP")
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "nav"))
    ap.add_argument("--snapshots", help="camera snapshots at key moments into this directory (with --jobs > 1 "
                    "or --shard: into its SCENARIO_runNN/)")
    ap.add_argument("--launch-arg", action="append", default=[], help="extra navigate.launch arg:=value")
    ap.add_argument("--poster-size", choices=["scenario", "none"], default="scenario",
                    help="scenario: the scenario's poster_size, else the world's poster in the reference view; "
                         "none: never given (measured from the motion)")
    ap.add_argument("--poster-size-factor", type=float, default=1.0,
                    help="give every poster size this many times too large (the mismatch check)")
    ap.add_argument("--only", action="append", default=[], metavar="SCENARIO:RUN",
                    help="run only these runs (same seeds), then rebuild runs.csv and summary.md from every run in OUT")
    ap.add_argument("--jobs", type=jobs_arg, default=1, metavar="N",
                    help="runs at once on this machine, each isolated (default 1). Real-time closed loops: "
                         "keep N <= cores / 2 until measured otherwise (docs/benchmark.md)")
    ap.add_argument("--shard", type=shard_arg, metavar="i/N",
                    help="run only shard i of N (0 <= i < N): the runs whose index in the sequential list "
                         "is i modulo N, same seeds; OUT gets shard.json for ./vsnav bench merge")
    args = ap.parse_args(argv)
    if args.cpu_hog < 0:
        ap.error("--cpu-hog must be >= 0 (busy loops)")
    if args.shard and args.only:
        ap.error("--shard and --only do not go together (--only re-runs runs of one OUT: "
                 "give it the shard's --out, without --shard)")
    return args


def main(argv=None):
    args = parse_args(argv)
    # killed (SIGTERM): unwind, so that each run's clean-up stops its launch, scorer and master
    # (a scorer left behind would write its half-run over the run's result when it ends)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))
    args.out = os.path.abspath(args.out)  # the nodes run elsewhere: every path they get is absolute
    if args.snapshots:
        args.snapshots = os.path.abspath(args.snapshots)
    files = scenario.scenario_files(args.scenarios)
    if not files:
        sys.exit("nav_bench: no scenario files")
    try:
        scenarios = [scenario.load_scenario(f) for f in files]
        for s in scenarios:
            load_world(s.world)  # every world checked before the first run
    except WorldError as e:
        sys.exit(str(e))
    if not args.poster_size_factor > 0:
        sys.exit("nav_bench: --poster-size-factor must be > 0")
    for s in scenarios:
        size, where = goal_poster_size(s, args)
        print("nav_bench: %-20s poster size %s (%s)" % (
            s.name, "%.3f x %.3f m" % tuple(size) if size else "-", where), flush=True)
    os.makedirs(args.out, exist_ok=True)
    log_dir = os.path.join(args.out, "runs")
    os.makedirs(log_dir, exist_ok=True)
    runs = plan(scenarios, args.runs)
    if args.jobs > max(1, (os.cpu_count() or 1) // 2):
        print("nav_bench: --jobs %d on %s cores: the runs are real-time closed loops, a busy machine changes "
              "their results" % (args.jobs, os.cpu_count()), flush=True)
    only = {(o.split(":")[0], int(o.split(":")[1])) for o in args.only}
    if only:
        # re-run some runs (a run disturbed from outside), then everything from the JSONs; in a
        # shard's output, a run of the shard re-run is one it finished (for the merge)
        shard = read_manifest(args.out)

        def rerun(run, r, progress):
            print("nav_bench: %-14s run %2d re-run: %s %s [%s]" % (
                run.scenario.name, run.k, "ok" if r.get("success") else "FAILED", r.get("behaviour"), progress),
                flush=True)
            if shard and run.index % shard["shards"] == shard["shard"]:
                shard["done"] = sorted(set(shard["done"]) | {run.index})
                write_manifest(args.out, shard)
        run_all([r for r in runs if (r.scenario.name, r.k) in only], args, log_dir, rerun)
        print(write_results(args.out, rows_in(log_dir, scenarios, args.runs), args))
        return
    todo = runs
    shard = None
    if args.shard:
        todo = shard_runs(runs, *args.shard)
        shard = manifest(scenarios, args.runs, args, *args.shard)
        write_manifest(args.out, shard)
        print("nav_bench: shard %d/%d: %d of the benchmark's %d runs" % (args.shard + (len(todo), len(runs))),
              flush=True)
    elif read_manifest(args.out):
        os.remove(os.path.join(args.out, MANIFEST))  # an earlier shard's: this output is no shard
    write_csv(os.path.join(args.out, "runs.csv"), [])  # never an earlier invocation's rows
    rows = {}  # by the run's index in the sequential list

    def finished(run, r, progress):
        rows[run.index] = r
        print_run(run.scenario, run.k, r, progress)
        if shard:
            shard["done"] = sorted(shard["done"] + [run.index])
            write_manifest(args.out, shard)
        # kept current, so that an interrupted benchmark still has its results
        write_results(args.out, [rows[g] for g in sorted(rows)], args)
    run_all(todo, args, log_dir, finished)
    print(write_results(args.out, [rows[g] for g in sorted(rows)], args))
    print("nav_bench: wrote %s and %s" % (os.path.join(args.out, "runs.csv"), os.path.join(args.out, "summary.md")))


if __name__ == "__main__":
    main()
