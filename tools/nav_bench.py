#!/usr/bin/python3
"""The scenario benchmark: ./vsnav bench nav [SCENARIO.yaml | DIR ...] [--runs N] [--rate R] [--poster-size ...]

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
"""
import argparse
import csv
import json
import math
import os
import signal
import socket
import subprocess
import sys
import time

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


def free_port():
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def run_one(s, k, seed, args, tmp, log_dir):
    world, world_doc = make_run(s, k, seed, log_dir)
    gx, gy, gyaw = s.goal
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port)
    log = open(os.path.join(log_dir, "%s_run%02d.log" % (s.name, k)), "w")
    # the master first, then the scorer, then the nodes: the scorer sees every message
    master = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=log, stderr=subprocess.STDOUT,
                              start_new_session=True)
    for _ in range(100):
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
            break
        except OSError:
            time.sleep(0.1)
    out = os.path.join(log_dir, "%s_run%02d.json" % (s.name, k))
    cmd = [sys.executable, MONITOR, "--world", world, "--goal", str(gx), str(gy), str(gyaw),
           "--timeout", str(s.timeout_s), "--out", out,
           "--trace", os.path.join(log_dir, "%s_run%02d_trace.txt" % (s.name, k))]
    if args.snapshots:
        cmd += ["--snapshots", args.snapshots]
    cmd += route_args(s)
    for f in s.faults:
        cmd += ["--fault", f]
    if os.path.exists(out):
        os.remove(out)  # never report an earlier invocation's run
    mon = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT)
    # the scorer has subscribed when it says so (it sets /nav_monitor_ready)
    import rosgraph
    master_api = rosgraph.Master("/nav_bench", master_uri=env["ROS_MASTER_URI"])
    for _ in range(300):
        try:
            if master_api.hasParam("/nav_monitor_ready"):
                break
        except Exception:  # noqa: BLE001 (the master is still starting)
            pass
        if mon.poll() is not None:
            break
        time.sleep(0.1)
    size, _ = goal_poster_size(s, args)
    # a route: its waypoints from the run's copy of the scenario file
    route = ["scenario:=" + make_run_scenario(s, k, world, world_doc)] if s.route else []
    launch = subprocess.Popen(
        ["roslaunch", "-p", str(port), "vs_nav_sim", "navigate.launch", "world:=" + world,
         "goal:=[%f, %f, %f]" % (gx, gy, math.radians(gyaw)), "rate_factor:=%g" % args.rate,
         "law:=" + args.law, "poster_size:=[%s]" % (", ".join("%g" % v for v in size) if size else "")] +
        route + args.launch_arg,
        env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    t0 = time.time()
    died = False
    try:
        limit = t0 + 60 + 3 * s.timeout_s / max(args.rate, 0.25)
        while mon.poll() is None:
            if launch.poll() is not None and not died:
                died = True  # a required node died: let the monitor write what it saw
                log.write("nav_bench: the launch ended (exit %s) before the monitor\n" % launch.returncode)
                mon.send_signal(signal.SIGINT)
            if time.time() > limit:
                log.write("nav_bench: the monitor did not finish\n")
                mon.kill()
            time.sleep(0.5)
    finally:
        try:
            os.killpg(launch.pid, signal.SIGINT)
            launch.wait(timeout=15)
        except (subprocess.TimeoutExpired, ProcessLookupError):
            try:
                os.killpg(launch.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            launch.wait()
        for p in (mon, master):
            if p.poll() is None:
                p.kill() if p is mon else os.killpg(p.pid, signal.SIGINT)
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL) if p is master else p.kill()
        # anything of the run still alive (a nodelet manager that did not stop on unload)
        # would share the machine with every later run: killed, and said in the result
        survivors = kill_survivors([launch.pid, master.pid])
        if survivors:
            log.write("nav_bench: still running after the launch ended, killed: %s\n" % ", ".join(survivors))
        log.close()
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
    r.update(scenario=s.name, run=k, seed=seed, wall=wall, world_file=world,
             poster_size_given="%gx%g" % tuple(size) if size else ("per waypoint" if s.route else "no"))
    loop_measures(r, load_world(world))
    r["survivors"] = survivors
    if died:
        r["success"] = False
        r["timeout"] = False
        r["failure"] = "a required node died (see %s)" % log.name
    json.dump(r, open(out, "w"), indent=1)
    return r


def kill_survivors(groups):
    """Kills what is left of the given process groups; returns 'name (pid)' for each."""
    found = []
    for g in groups:
        try:
            out = subprocess.run(["pgrep", "-g", str(g), "-l"], capture_output=True, text=True).stdout.split()
        except OSError:
            continue
        for pid, name in zip(out[0::2], out[1::2]):
            found.append("%s (%s)" % (name, pid))
        if out:
            try:
                os.killpg(g, signal.SIGTERM)
                time.sleep(2.0)
                os.killpg(g, signal.SIGKILL)
            except ProcessLookupError:
                pass
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scenarios", nargs="*", default=[os.path.join(ROOT, "vs_nav_sim", "scenarios")])
    ap.add_argument("--runs", type=int, help="runs per scenario (default: the scenario's)")
    ap.add_argument("--rate", type=float, default=1.0,
                    help="sim rate factor (1.0: the nodes keep up on 2 cores; faster starves the camera chain)")
    ap.add_argument("--law", default="IJP")
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "nav"))
    ap.add_argument("--snapshots", help="camera snapshots at key moments into this directory")
    ap.add_argument("--launch-arg", action="append", default=[], help="extra navigate.launch arg:=value")
    ap.add_argument("--poster-size", choices=["scenario", "none"], default="scenario",
                    help="scenario: the scenario's poster_size, else the world's poster in the reference view; "
                         "none: never given (measured from the motion)")
    ap.add_argument("--poster-size-factor", type=float, default=1.0,
                    help="give every poster size this many times too large (the mismatch check)")
    ap.add_argument("--only", action="append", default=[], metavar="SCENARIO:RUN",
                    help="run only these runs (same seeds), then rebuild runs.csv and summary.md from every run in OUT")
    args = ap.parse_args()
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
    rows = []
    tmp = None
    csv_path = os.path.join(args.out, "runs.csv")
    only = {(o.split(":")[0], int(o.split(":")[1])) for o in args.only}
    if only:
        # re-run some runs (a run disturbed from outside), then everything from the JSONs
        for i, s in enumerate(scenarios):
            for k in range(args.runs or s.runs):
                if (s.name, k) in only:
                    r = run_one(s, k, k + 1000 * i, args, tmp, log_dir)
                    print("nav_bench: %-14s run %2d re-run: %s %s" % (s.name, k, "ok" if r.get("success") else "FAILED",
                                                                  r.get("behaviour")), flush=True)
        order = {s.name: i for i, s in enumerate(scenarios)}
        for f in sorted(os.listdir(log_dir)):
            if f.endswith(".json"):
                r = json.load(open(os.path.join(log_dir, f)))
                if "livelock" not in r and r.get("world_file") and os.path.exists(r["world_file"]):
                    loop_measures(r, load_world(r["world_file"]))  # a run from before the loop's measures
                if r.get("scenario") in order and r.get("run", 0) < (args.runs or scenarios[order[r["scenario"]]].runs):
                    rows.append(r)
        rows.sort(key=lambda r: (order[r["scenario"]], r["run"]))
        with open(csv_path, "w", newline="") as f:
            wr = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
            wr.writeheader()
            for r in rows:
                wr.writerow(csv_row(r))
        md = summary(rows, args)
        open(os.path.join(args.out, "summary.md"), "w").write(md)
        print(md)
        return
    with open(csv_path, "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        wr.writeheader()
        for i, s in enumerate(scenarios):
            for k in range(args.runs or s.runs):
                seed = k + 1000 * i
                r = run_one(s, k, seed, args, tmp, log_dir)
                rows.append(r)
                wr.writerow(csv_row(r))
                f.flush()
                print("nav_bench: %-14s run %2d: %-7s %s, error %.3f m %.1f deg, clearance %.3f m, %.0f s sim, %.0f s wall" % (
                    s.name, k, "ok" if r.get("success") else "FAILED", r.get("behaviour"),
                    r.get("final_position_error", float("nan")), r.get("final_heading_error_deg", float("nan")),
                    r.get("min_clearance", float("nan")), r.get("time", float("nan")), r["wall"]), flush=True)
                if "waypoints" in r:
                    print("nav_bench: %-14s run %2d route: %s/%s waypoints reached%s" % (
                        s.name, k, r.get("waypoints_reached"), r.get("waypoints"),
                        (": " + r["route_failure"]) if r.get("route_failure") else ""), flush=True)
                if r.get("survivors"):
                    print("nav_bench: %-14s run %2d left running (killed): %s" % (s.name, k, ", ".join(r["survivors"])),
                          flush=True)
                # kept current, so that an interrupted benchmark still has its summary
                open(os.path.join(args.out, "summary.md"), "w").write(summary(rows, args))
    md = summary(rows, args)
    open(os.path.join(args.out, "summary.md"), "w").write(md)
    print(md)
    print("nav_bench: wrote %s and %s" % (csv_path, os.path.join(args.out, "summary.md")))


if __name__ == "__main__":
    main()
