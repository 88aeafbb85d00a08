#!/usr/bin/python3
"""The soak benchmark: ./vsnav bench soak [--minutes N] [--scenario FILE] [--out DIR] [...]

One world, one ROS master, one navigate.launch, and a route driven again and again for N
minutes of sim time (default 60) without restarting anything: not the simulator, not the
nodelet manager, not the navigator's goal actions. The default route is
vs_nav_sim/scenarios/route_loop.yaml, five waypoints through the three rooms and back to the
first, so that each lap ends where the next begins.

How the laps are sent: navigate.launch is launched with scenario:= (the run's copy of the
scenario, tools/nav_bench.py's make_run / make_run_scenario, run 0: the nominal start) as the
scenario benchmark launches a route run, so that lap 1 is render_reference.py's: it teaches
the route (a reference rendered at each waypoint, from_previous with the wheel odometry's
errors) into the run's TMPDIR (OUT/ros/tmp/vs_nav_route_*/route.yaml) and sends it through
the action navigate_route. Laps 2, 3, ... send that same route file again
(vs_nav_common.route.load / to_goal, through the same action server) as soon as the lap
before has ended, until the minutes of sim time are spent: a lap begun before then is
finished, so the soak ends with the first lap to end after N minutes. A lap that does not
end within the scenario's timeout_s (sim) is cancelled; --max-failed-laps laps in a row that
fail stop the soak. The scenario's faults are not injected (a soak is nominal).

Each lap is scored by vs_nav_sim.monitor.Monitor, in this process, against the ground truth
exactly as nav_monitor.py scores a route run (vs_nav_sim.scoring.score_route: every waypoint
reached in order at its hand-over by the truth, stop within 10 cm / 5 deg, pass within its
switch distance + 0.1 m, nothing hit): OUT/laps/lapNN.json (the document nav_monitor.py
writes; its est_path is placed at the world's start, right for lap 1 only) and
OUT/laps/lapNN_trace.txt; OUT/laps.csv one row per lap.

Sampled every --sample-s s of WALL time (default 60: once a minute), and once more at the
end: every process of the launch, found by its environment's ROS_MASTER_URI
(nav_bench.run_processes: roscore, rosmaster, rosout, roslaunch, the simulator, the nodelet
manager and the `nodelet load` processes, render_reference.py while it lives; this script's
own process is the harness and not sampled): resident memory (VmRSS of /proc/PID/status),
CPU seconds (utime + stime of /proc/PID/stat) and threads, into OUT/samples.csv (t_wall,
t_sim: s since the soak began; pid, name: the ROS node's name (__name:=) or the command's,
`NAME (loader)` for a `nodelet load`; rss_kb, cpu_s, threads).

The navigator's image-to-command latency (NavigatorState.image_latency, s of ROS time from
the image's stamp to its command) of every image-triggered cycle while a route runs
(route_waypoint >= 0, not IDLE or WAITING_FOR_REFERENCE: the idle state repeats the last
cycle's value) in windows of --window-minutes of sim time (default 10): p50, p95, p99
(nearest rank) and max in ms, OUT/latency.csv.

The bound on memory: after the warm-up (--warmup-minutes, default 5, of sim time), the
least-squares slope of each process's RSS over time must be <= --rss-bound MB per hour
(default 20; MB here 2^20 bytes, /proc's kB x 1024) — judged for a process sampled from the
end of the warm-up to the end over at least 15 minutes; a process that ended before the end
(render_reference.py after lap 1) or that the soak saw for less is not judged.

OUT/summary.md (rewritten after each lap, so that an interrupted soak has one): the laps,
waypoints reached of all, the time per lap, RSS per process after the warm-up and at the end,
its growth (MB) and slope (MB/hour) with the verdict against the bound, CPU % (of one core)
per process per window, the latency percentiles per window; OUT/soak.json the same figures.
A run is a real-time closed loop, like the scenario benchmark's: an hour of sim time takes
an hour at --rate 1, on an otherwise idle machine (docs/benchmark.md, "Soak").
"""
import argparse
import csv
import glob
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # nav_bench beside this file
import nav_bench  # noqa: E402 (puts vs_nav_sim on the path when there is no devel space)
from vs_nav_sim import scenario as scenario_mod  # noqa: E402
from vs_nav_sim.world import WorldError, load_world  # noqa: E402

DEFAULT_SCENARIO = os.path.join(ROOT, "vs_nav_sim", "scenarios", "route_loop.yaml")
SAMPLE_COLUMNS = ["t_wall", "t_sim", "pid", "name", "rss_kb", "cpu_s", "threads"]
LATENCY_COLUMNS = ["window_start_min", "window_end_min", "n", "p50_ms", "p95_ms", "p99_ms", "max_ms"]
LAP_COLUMNS = ["lap", "t_start_min", "t_end_min", "time_s", "wall_s", "success", "waypoints", "waypoints_reached",
               "collision", "behaviour", "leg_times", "latency_median_ms", "latency_p95_ms", "route_failure"]
MIN_FIT_S = 15 * 60  # s of samples after the warm-up a process needs for a verdict
IDLE_BEHAVIOURS = ("IDLE", "WAITING_FOR_REFERENCE")
MB = 1024.0  # kB per MB


class SoakError(Exception):
    """A soak that cannot be run as asked (a bad scenario, a system that does not start)."""


# ---- /proc ------------------------------------------------------------------------------------

def parse_status(text):
    """(VmRSS kB, Threads) from the text of /proc/PID/status; VmRSS None for a process that
    has no memory of its own (a zombie, a kernel thread)."""
    rss = threads = None
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key == "VmRSS":
            rss = int(value.split()[0])
        elif key == "Threads":
            threads = int(value.split()[0])
    return rss, threads


def parse_stat(text, ticks):
    """CPU seconds (utime + stime) from the text of /proc/PID/stat, `ticks` clock ticks per s.
    The command (field 2) may hold spaces and parentheses: the fields are counted after its
    last ')' (utime and stime are fields 14 and 15)."""
    fields = text.rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / float(ticks)


def process_name(comm, cmdline):
    """What a process of the launch is called: the ROS node's name (its __name:= argument;
    `NAME (loader)` for a `nodelet load`, which only loads NAME into the manager), else
    `comm` (the command's name, as /proc/PID/comm has it). `cmdline` the bytes of
    /proc/PID/cmdline (arguments NUL-separated)."""
    args = [a.decode(errors="replace") for a in cmdline.split(b"\0") if a]
    name = next((a[len("__name:="):] for a in args if a.startswith("__name:=")), None)
    if name is None:
        return comm
    if comm == "nodelet" and "load" in args[1:]:
        return name + " (loader)"
    return name


def read_process(pid, comm=None, proc="/proc", ticks=None):
    """{pid, name, rss_kb, cpu_s, threads} of a process now (`proc`: where /proc is), or None
    when it is gone (or unreadable)."""
    ticks = ticks or os.sysconf("SC_CLK_TCK")
    base = os.path.join(proc, str(pid))
    try:
        with open(os.path.join(base, "status")) as f:
            rss, threads = parse_status(f.read())
        with open(os.path.join(base, "stat")) as f:
            cpu = parse_stat(f.read(), ticks)
        if comm is None:
            with open(os.path.join(base, "comm")) as f:
                comm = f.read().strip()
        with open(os.path.join(base, "cmdline"), "rb") as f:
            name = process_name(comm, f.read())
    except (OSError, IndexError, ValueError):
        return None
    return {"pid": int(pid), "name": name, "rss_kb": rss, "cpu_s": round(cpu, 2), "threads": threads}


def sample(master_uri, t_wall, t_sim):
    """The sample rows of every process of the launch now (nav_bench.run_processes: by its
    ROS_MASTER_URI), each with t_wall and t_sim (s since the soak began; t_sim None before the
    sim clock runs)."""
    rows = []
    for pid, comm in nav_bench.run_processes(master_uri):
        p = read_process(pid, comm)
        if p is not None and p["rss_kb"] is not None:
            rows.append(dict(p, t_wall=round(t_wall, 1), t_sim=None if t_sim is None else round(t_sim, 1)))
    rows.sort(key=lambda r: r["pid"])
    return rows


# ---- the figures, pure ------------------------------------------------------------------------

def percentile(values, q):
    """The q-th percentile (0 < q <= 100) of sorted `values`, nearest rank (the smallest value
    with at least q % of the values at or below it); None when there are none."""
    if not values:
        return None
    return values[max(0, min(len(values) - 1, int(math.ceil(q / 100.0 * len(values))) - 1))]


def windows(t_end, width):
    """[(start, end), ...] s covering [0, t_end) in steps of `width`, the last one cut at t_end
    (at least one window)."""
    out, a = [], 0.0
    while a < t_end or not out:
        out.append((a, min(a + width, t_end) if t_end > a else a + width))
        a += width
    return out


def keeps_latency(behaviour, route_waypoint, latency):
    """Whether a NavigatorState's image_latency is one of the soak's: an image-triggered cycle
    (latency >= 0; -1 is a timer cycle's) while a route runs (route_waypoint >= 0), not an idle
    state (which repeats the last cycle's value)."""
    return latency >= 0 and route_waypoint >= 0 and behaviour not in IDLE_BEHAVIOURS


def latency_windows(latencies, width, t_end):
    """Per window of sim time (windows(t_end, width)): {start, end (s), n, p50_ms, p95_ms,
    p99_ms, max_ms} of `latencies`, (t s since the soak began, latency s) pairs; a window's
    end belongs to the next one but for the last, which takes what lies at or beyond it."""
    ws = windows(t_end, width)
    buckets = [[] for _ in ws]
    for t, v in latencies:
        if t < 0:
            continue
        i = min(int(t // width), len(ws) - 1)
        buckets[i].append(1000.0 * v)
    out = []
    for (a, b), vals in zip(ws, buckets):
        vals.sort()
        out.append({"start": a, "end": b, "n": len(vals), "p50_ms": percentile(vals, 50),
                    "p95_ms": percentile(vals, 95), "p99_ms": percentile(vals, 99),
                    "max_ms": vals[-1] if vals else None})
    return out


def linear_fit(xs, ys):
    """(slope, intercept) of the least-squares line through the points; None with fewer than
    two distinct xs."""
    n = len(xs)
    if n < 2:
        return None
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx <= 0:
        return None
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    return slope, my - slope * mx


def by_process(samples):
    """{(pid, name): [rows in time order]} of the sample rows."""
    out = {}
    for r in sorted(samples, key=lambda r: float(r["t_wall"])):
        out.setdefault((int(r["pid"]), r["name"]), []).append(r)
    return out


def _num(v):
    """A sample's field as a float (None or "" -> None): the rows in memory or read from samples.csv."""
    return None if v is None or v == "" else float(v)


def rss_growth(samples, warmup_s, bound, min_fit_s=MIN_FIT_S):
    """Per process (sorted by name, pid): {pid, name, first_mb, start_mb (the first sample at or
    after the warm-up), end_mb (its last), peak_mb, growth_mb (end - start), slope_mb_h (the
    least-squares slope over its samples after the warm-up, per hour of sim time), n, span_s,
    verdict: "ok", "OVER", or why not judged}. A process is judged when it is in the last
    sample of the soak and its samples after the warm-up span at least min_fit_s s."""
    last_t = max((float(r["t_wall"]) for r in samples), default=None)
    out = []
    for (pid, name), rows in sorted(by_process(samples).items(), key=lambda kv: (kv[0][1], kv[0][0])):
        after = [r for r in rows if _num(r["t_sim"]) is not None and _num(r["t_sim"]) >= warmup_s]
        g = {"pid": pid, "name": name, "first_mb": _num(rows[0]["rss_kb"]) / MB,
             "peak_mb": max(_num(r["rss_kb"]) for r in rows) / MB, "n": len(after), "start_mb": None,
             "end_mb": None, "growth_mb": None, "slope_mb_h": None, "span_s": 0.0}
        if after:
            g["start_mb"], g["end_mb"] = _num(after[0]["rss_kb"]) / MB, _num(after[-1]["rss_kb"]) / MB
            g["growth_mb"] = g["end_mb"] - g["start_mb"]
            g["span_s"] = _num(after[-1]["t_sim"]) - _num(after[0]["t_sim"])
            fit = linear_fit([_num(r["t_sim"]) / 3600.0 for r in after], [_num(r["rss_kb"]) / MB for r in after])
            g["slope_mb_h"] = fit[0] if fit else None
        if float(rows[-1]["t_wall"]) < last_t:
            g["verdict"] = "ended at %.1f min (not judged)" % ((_num(rows[-1]["t_sim"]) or 0.0) / 60.0)
        elif not after:
            g["verdict"] = "no sample after the warm-up (not judged)"
        elif g["span_s"] < min_fit_s or g["slope_mb_h"] is None:
            g["verdict"] = "%.0f min of samples after the warm-up, %.0f needed (not judged)" % (
                g["span_s"] / 60.0, min_fit_s / 60.0)
        else:
            g["verdict"] = "ok" if g["slope_mb_h"] <= bound else "OVER"
        out.append(g)
    return out


def cpu_windows(samples, width, t_end):
    """Per process ((pid, name) -> {"windows": [% or None per window of windows(t_end, width)],
    "whole": %}): CPU time over wall time x 100 (% of one core; a process with busy threads on
    several cores goes beyond 100) between the last sample at or before the window's start (the
    first in it when there is none) and the last sample at or before its end."""
    ws = windows(t_end, width)
    out = {}
    for key, rows in by_process(samples).items():
        rows = [r for r in rows if _num(r["t_sim"]) is not None]

        def pct(a, b):
            return None if b is None or a is None or float(b["t_wall"]) <= float(a["t_wall"]) else \
                100.0 * (float(b["cpu_s"]) - float(a["cpu_s"])) / (float(b["t_wall"]) - float(a["t_wall"]))
        per = []
        for a, b in ws:
            before = [r for r in rows if _num(r["t_sim"]) <= a]
            inside = [r for r in rows if a < _num(r["t_sim"]) <= b]
            first = before[-1] if before else (inside[0] if inside else None)
            last = inside[-1] if inside else None
            per.append(pct(first, last))
        out[key] = {"windows": per, "whole": pct(rows[0], rows[-1]) if rows else None}
    return out


def lap_row(k, r, t_start, t_end, wall):
    """A lap's laps.csv row: `r` its Monitor result, t_start and t_end s of sim time since the
    soak began, `wall` s."""
    return {"lap": k, "t_start_min": round(t_start / 60.0, 2), "t_end_min": round(t_end / 60.0, 2),
            "time_s": round(r.get("time", float("nan")), 1), "wall_s": round(wall, 1),
            "success": bool(r.get("success")), "waypoints": r.get("waypoints"),
            "waypoints_reached": r.get("waypoints_reached"), "collision": bool(r.get("collision")),
            "behaviour": r.get("behaviour"), "leg_times": nav_bench.cell(r.get("leg_times") or []),
            "latency_median_ms": nav_bench.cell(r.get("image_latency_median_ms")),
            "latency_p95_ms": nav_bench.cell(r.get("image_latency_p95_ms")),
            "route_failure": r.get("route_failure") or ""}


def laps_until(run_lap, sim_elapsed, duration_s, stopped, max_failed):
    """Runs laps (run_lap(k) -> its laps.csv row, k from 1) one after another until the sim
    time (sim_elapsed() s since the soak began) has reached duration_s at a lap's end, or
    max_failed laps in a row did not succeed, or stopped() says so (before a lap, and after
    it). Returns (the rows, why it ended)."""
    rows, failed = [], 0
    while True:
        if stopped():
            return rows, "interrupted"
        row = run_lap(len(rows) + 1)
        rows.append(row)
        failed = 0 if row["success"] else failed + 1
        if stopped():
            return rows, "interrupted"
        if sim_elapsed() >= duration_s:
            return rows, "done"
        if failed >= max_failed:
            return rows, "%d laps in a row failed" % failed


def fmt(v, spec="%.1f"):
    """A figure of a table: `spec` of v, "-" for None or nan."""
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else spec % v


def figures(laps, samples, latencies, cfg):
    """The soak's figures: {memory: rss_growth, cpu: [{pid, name, windows, whole}], latency:
    latency_windows, windows: [(start, end)], t_end}; `cfg` has window_s, warmup_s, rss_bound,
    sim_s (the sim time the soak ran)."""
    t_end = max([cfg["sim_s"]] + [_num(r["t_sim"]) or 0.0 for r in samples] + [t for t, _ in latencies])
    t_end = max(t_end, 1.0)
    cpu = cpu_windows(samples, cfg["window_s"], t_end)
    return {"t_end": t_end, "windows": windows(t_end, cfg["window_s"]),
            "memory": rss_growth(samples, cfg["warmup_s"], cfg["rss_bound"]),
            "cpu": [dict(pid=k[0], name=k[1], **v)
                    for k, v in sorted(cpu.items(), key=lambda kv: (kv[0][1], kv[0][0]))],
            "latency": latency_windows(latencies, cfg["window_s"], t_end)}


def summary(info, laps, fig, cfg):
    """summary.md's text: `info` (scenario, rate, minutes, wall_s, sim_s, ended, survivors,
    sample_s, samples), the laps' rows, figures() and cfg (window_s, warmup_s, rss_bound)."""
    bound = cfg["rss_bound"]
    reached = sum(int(r["waypoints_reached"] or 0) for r in laps)
    total = sum(int(r["waypoints"] or 0) for r in laps)
    ok = sum(1 for r in laps if r["success"])
    failed = [r for r in laps if not r["success"]]
    judged = [g for g in fig["memory"] if g["verdict"] in ("ok", "OVER")]
    over = [g for g in judged if g["verdict"] == "OVER"]
    L = ["# Soak: %s, %g min of sim time" % (info["scenario"], info["minutes"]), ""]
    L.append("- ran %.1f min of sim time in %s wall (rate %g), %d laps; %s" % (
        info["sim_s"] / 60.0, nav_bench.clock(info["wall_s"]), info["rate"], len(laps),
        "ended: " + info["ended"]))
    L.append("- sampled every %g s of wall time (%d samples of every process of the launch); warm-up %g min; "
             "windows of %g min of sim time" % (info["sample_s"], info["samples"], cfg["warmup_s"] / 60.0,
                                               cfg["window_s"] / 60.0))
    L.append("- the bound: each process's RSS, after the warm-up, grows by at most %g MB per hour (the "
             "least-squares slope over its samples; MB = 1024 kB of /proc's VmRSS; judged over %d min or more)"
             % (bound, MIN_FIT_S // 60))
    L.append("")
    L.append("**Every waypoint reached: %s** — %d/%d waypoints over %d laps, %d/%d laps succeeded%s" % (
        "yes" if laps and not failed else "no", reached, total, len(laps), ok, len(laps),
        "" if not failed else "; failed: " + "; ".join(
            "lap %d (%s)" % (r["lap"], r["route_failure"] or r["behaviour"]) for r in failed)))
    L.append("")
    if not judged:
        L.append("**Memory: not judged** (no process sampled for %d min after the warm-up)" % (MIN_FIT_S // 60))
    elif over:
        L.append("**Memory: %d of %d processes over %g MB/hour**: %s" % (
            len(over), len(judged), bound, ", ".join("%s %.1f MB/hour" % (g["name"], g["slope_mb_h"]) for g in over)))
    else:
        L.append("**Memory: every process within %g MB/hour** (%d judged)" % (bound, len(judged)))
    restarted = sorted({g["name"] for g in fig["memory"]} - {None})
    restarted = [n for n in restarted if sum(1 for g in fig["memory"] if g["name"] == n) > 1]
    if restarted:
        L.append("")
        L.append("Seen with more than one pid (restarted?): %s" % ", ".join(restarted))
    if info.get("survivors"):
        L.append("")
        L.append("Left running after the launch ended (killed): %s" % ", ".join(info["survivors"]))
    L += ["", "## Laps", "", "| lap | began (min) | time (s) | waypoints | legs (s) | result |",
          "| ---: | ---: | ---: | ---: | --- | --- |"]
    for r in laps:
        L.append("| %d | %.1f | %s | %s/%s | %s | %s |" % (
            r["lap"], r["t_start_min"], fmt(r["time_s"]), r["waypoints_reached"], r["waypoints"],
            r["leg_times"] or "-", "ok" if r["success"] else "FAILED: " + (r["route_failure"] or r["behaviour"] or "")))
    times = sorted(r["time_s"] for r in laps if r["success"])
    if times:
        L += ["", "Lap time of the laps that succeeded: median %.1f s, min %.1f s, max %.1f s" % (
            times[len(times) // 2], times[0], times[-1])]
    L += ["", "## Memory (RSS, MB)", "",
          "| process | pid | first | after warm-up | end | peak | growth | slope (MB/hour) | verdict (<= %g MB/hour) |"
          % bound, "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |"]
    for g in fig["memory"]:
        L.append("| %s | %d | %s | %s | %s | %s | %s | %s | %s |" % (
            g["name"], g["pid"], fmt(g["first_mb"]), fmt(g["start_mb"]), fmt(g["end_mb"]), fmt(g["peak_mb"]),
            fmt(g["growth_mb"], "%+.1f"), fmt(g["slope_mb_h"], "%+.1f"), g["verdict"]))
    heads = ["%g-%g" % (round(a / 60.0, 1), round(b / 60.0, 1)) for a, b in fig["windows"]]
    L += ["", "## CPU (% of one core, per window of sim time, min)", "",
          "| process | pid | " + " | ".join(heads) + " | whole |", "| --- | ---: |" + " ---: |" * (len(heads) + 1)]
    for c in fig["cpu"]:
        L.append("| %s | %d | %s | %s |" % (c["name"], c["pid"], " | ".join(fmt(v) for v in c["windows"]),
                                           fmt(c["whole"])))
    L += ["", "## Image-to-command latency (ms, per window of sim time)", "",
          "| window (min) | cycles | p50 | p95 | p99 | max |", "| --- | ---: | ---: | ---: | ---: | ---: |"]
    for w in fig["latency"]:
        L.append("| %g-%g | %d | %s | %s | %s | %s |" % (
            round(w["start"] / 60.0, 1), round(w["end"] / 60.0, 1), w["n"], fmt(w["p50_ms"]), fmt(w["p95_ms"]),
            fmt(w["p99_ms"]), fmt(w["max_ms"])))
    return "\n".join(L) + "\n"


def write_csv(path, columns, rows):
    """A CSV file of `rows` (dicts) with `columns`."""
    with open(path, "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        wr.writeheader()
        for r in rows:
            wr.writerow({c: "" if r.get(c) is None else r.get(c) for c in columns})


def write_outputs(out, info, laps, samples, latencies, cfg):
    """OUT/laps.csv, latency.csv, summary.md and soak.json from what the soak has so far
    (samples.csv is appended as the samples come); summary.md's text."""
    fig = figures(laps, samples, latencies, cfg)
    write_csv(os.path.join(out, "laps.csv"), LAP_COLUMNS, laps)
    write_csv(os.path.join(out, "latency.csv"), LATENCY_COLUMNS, [
        dict(w, window_start_min=round(w["start"] / 60.0, 2), window_end_min=round(w["end"] / 60.0, 2),
             **{k: None if w[k] is None else round(w[k], 2) for k in ("p50_ms", "p95_ms", "p99_ms", "max_ms")})
        for w in fig["latency"]])
    md = summary(info, laps, fig, cfg)
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write(md)
    with open(os.path.join(out, "soak.json"), "w") as f:
        json.dump({"info": info, "config": cfg, "laps": laps, "memory": fig["memory"], "cpu": fig["cpu"],
                   "latency": fig["latency"]}, f, indent=1, allow_nan=True)
    return md


def check_scenario(path):
    """The scenario to soak (a route), loaded and its world checked; SoakError otherwise."""
    try:
        s = scenario_mod.load_scenario(path)
        load_world(s.world)
    except WorldError as e:
        raise SoakError(str(e)) from None
    if not s.is_route():
        raise SoakError("%s is a single goal: the soak drives a route again and again (a scenario with `route:`, "
                        "e.g. vs_nav_sim/scenarios/route_loop.yaml)" % path)
    return s


def loop_gap(s):
    """m between the route's last waypoint and its first: what a lap after the first drives
    before it reaches waypoint 0 (0 for a loop that comes back to its start)."""
    a, b = s.route[-1]["pose"], s.route[0]["pose"]
    return math.hypot(a[0] - b[0], a[1] - b[1])


# ---- the soak itself (ROS) ----------------------------------------------------------------------

class Soak:
    """One soak: the master, the launch, the sampler, the laps (see the module's text)."""

    def __init__(self, s, args):
        self.s, self.args = s, args
        self.out = args.out
        self.stop = threading.Event()
        self.samples, self.latencies, self.laps = [], [], []
        self.t_wall0 = time.time()
        self.t_sim0 = None
        self.goal = None
        self.client = None
        self.launch = self.master = None
        self.lock = threading.Lock()
        self.console = sys.stdout
        self.last_route = (0.0, -1)  # (stamp, route_waypoint) of the navigator's last state
        self.survivors = []
        self.why = "interrupted"  # what set self.stop, for the summary

    def halt(self, why):
        """Stops the soak (the lap running is scored as far as it went), saying why."""
        if not self.stop.is_set():
            self.why = why
        self.stop.set()
        try:
            import rospy
            if rospy.core.is_initialized():
                rospy.signal_shutdown(why)
        except ImportError:
            pass

    def say(self, text):
        """A line of the soak's own, on the console and in the log."""
        self.console.write("soak_bench: %s\n" % text)
        self.console.flush()
        self.log.write("soak_bench: %s\n" % text)
        self.log.flush()

    def sim_elapsed(self):
        import rospy
        t = rospy.get_time()
        return 0.0 if self.t_sim0 is None or t <= 0 else t - self.t_sim0

    # -- sampling
    def take_sample(self):
        t_sim = self.sim_elapsed() if self.t_sim0 is not None else None
        rows = sample(self.env["ROS_MASTER_URI"], time.time() - self.t_wall0, t_sim)
        with self.lock:
            self.samples += rows
            with open(os.path.join(self.out, "samples.csv"), "a", newline="") as f:
                wr = csv.DictWriter(f, fieldnames=SAMPLE_COLUMNS, extrasaction="ignore")
                for r in rows:
                    wr.writerow({c: "" if r.get(c) is None else r[c] for c in SAMPLE_COLUMNS})
        return rows

    def sampler(self):
        n = 0
        while not self.stop.is_set():
            rows = self.take_sample()
            if n % 10 == 0 and rows:
                big = max(rows, key=lambda r: r["rss_kb"])
                self.say("%.1f min sim: %d processes, RSS %.0f MB in all (the largest %s %.0f MB)" % (
                    (rows[0]["t_sim"] or 0.0) / 60.0, len(rows), sum(r["rss_kb"] for r in rows) / MB, big["name"],
                    big["rss_kb"] / MB))
            n += 1
            self.stop.wait(self.args.sample_s)

    def on_state(self, m):
        self.last_route = (m.header.stamp.to_sec(), m.route_waypoint)
        if self.t_sim0 is not None and keeps_latency(m.behaviour, m.route_waypoint, m.image_latency):
            self.latencies.append((m.header.stamp.to_sec() - self.t_sim0, m.image_latency))

    # -- a lap
    def route_file(self):
        """The route render_reference.py taught for lap 1 (in the launch's TMPDIR)."""
        found = sorted(glob.glob(os.path.join(self.env["TMPDIR"], "vs_nav_route_*", "route.yaml")))
        if not found:
            raise SoakError("render_reference.py taught no route under %s (see %s)" % (
                self.env["TMPDIR"], self.log.name))
        return found[-1]

    def wait_route_ended(self, after, seconds):
        """Whether the navigator said it has no route (route_waypoint -1) in a state stamped
        after `after` (ROS s), within `seconds` of wall time."""
        limit = time.time() + seconds
        while time.time() < limit and not self.stop.is_set():
            t, wp = self.last_route
            if t > after and wp < 0:
                return True
            time.sleep(0.05)
        return False

    def before_lap(self, k):
        """Lap k >= 2 may begin: the previous route has ended in the navigator (else a state of
        its last waypoint would end the new lap's monitor at once), cancelled if it still runs;
        the route to send loaded (once)."""
        import rospy
        now = rospy.get_time()
        if not self.wait_route_ended(now - 1.0, 30):
            if self.stop.is_set():
                return
            self.say("lap %d: the navigator still on the previous route: cancelled" % k)
            self.client.cancel_all_goals()
            if not self.wait_route_ended(now, 30):
                raise SoakError("lap %d: the navigator's previous route did not end in 30 s, cancelled" % k)
        if self.goal is None:
            from vs_nav_common import route
            path = self.route_file()
            try:
                self.goal = route.to_goal(route.load(path))
            except (route.RouteError, ValueError) as e:
                raise SoakError("the route render_reference.py taught: %s" % e) from None
            if not self.client.wait_for_server(rospy.Duration(30.0)):
                raise SoakError("no action server navigate_route after 30 s")
            self.say("laps 2 on: the route render_reference.py taught for lap 1, %s, sent again" % path)

    def run_lap(self, k):
        """Lap k (1: render_reference.py's, sent by the launch, which starts once this lap's
        monitor listens; later: the taught route sent again through navigate_route); its
        laps.csv row."""
        from vs_nav_sim.monitor import Monitor
        s = self.s
        if k > 1:
            self.before_lap(k)
        gx, gy, gyaw = s.route[-1]["pose"]
        m = Monitor(self.world, (gx, gy, math.radians(gyaw)), s.timeout_s, route=s.route)
        res = {}
        th = threading.Thread(target=lambda: res.update(r=m.run()), name="lap%d" % k, daemon=True)
        th.start()
        t_wall = time.time()
        while not hasattr(m, "subscribers") and th.is_alive():
            time.sleep(0.05)  # run() has subscribed
        if k == 1:
            self.start_launch()  # the master first, then the scorer, then the nodes (as nav_bench)
        else:
            # the monitor hears the navigator and the truth before the route goes
            limit = time.time() + 30
            while (m.last_state is None or not m.record.gt) and time.time() < limit and not self.stop.is_set():
                time.sleep(0.05)
            if m.last_state is None and not self.stop.is_set():
                raise SoakError("lap %d: no navigator state in 30 s" % k)
            if not self.stop.is_set():
                self.client.send_goal(self.goal)
        t_start = self.sim_elapsed()
        wall_limit = 60 + 3 * s.timeout_s / max(self.args.rate, 0.25)
        while th.is_alive():
            th.join(0.5)
            if self.stop.is_set():
                break
            if self.launch.poll() is not None:
                self.say("the launch ended (exit %s) during lap %d" % (self.launch.returncode, k))
                self.halt("the launch ended (exit %s) during lap %d" % (self.launch.returncode, k))
            elif time.time() - t_wall > wall_limit:
                self.say("lap %d did not end within %.0f s of wall time (the simulator's clock stopped?)" % (
                    k, wall_limit))
                self.halt("lap %d did not end within %.0f s of wall time" % (k, wall_limit))
        th.join(10)
        t_end = self.sim_elapsed()
        r = res.get("r") or {"success": False, "behaviour": "NO_RESULT", "waypoints": len(s.route),
                             "waypoints_reached": 0, "route_failure": "the lap's monitor ended without a result"}
        if r.get("timeout") and not self.stop.is_set():
            # the scenario's timeout_s: the route must not run into the next lap
            self.say("lap %d: no end after %.0f s of sim time: the route cancelled" % (k, s.timeout_s))
            self.client.cancel_all_goals()
        with open(os.path.join(self.out, "laps", "lap%02d.json" % k), "w") as f:
            json.dump(r, f, indent=1, allow_nan=True)
        with open(os.path.join(self.out, "laps", "lap%02d_trace.txt" % k), "w") as f:
            f.write("\n".join(m.trace) + "\n")
        row = lap_row(k, r, t_start, t_end, time.time() - t_wall)
        if self.stop.is_set() and not row["success"]:
            row["route_failure"] = "the soak stopped during the lap (%s)" % (row["route_failure"] or row["behaviour"])
        self.laps.append(row)
        self.say("lap %2d: %-6s %s/%s waypoints, %s s sim, %.0f s wall%s [%.1f/%g min sim, %s elapsed]" % (
            k, "ok" if row["success"] else "FAILED", row["waypoints_reached"], row["waypoints"], fmt(row["time_s"]),
            row["wall_s"], (": " + row["route_failure"]) if row["route_failure"] else "", t_end / 60.0,
            self.args.minutes, nav_bench.clock(time.time() - self.t_wall0)))
        if k == 1 and self.t_sim0 is None:
            raise SoakError("the simulator's clock never ran (see %s)" % self.log.name)
        self.write()
        return row

    def start_launch(self):
        a, s = self.args, self.s
        gx, gy, gyaw = s.goal
        self.launch = subprocess.Popen(
            ["roslaunch", "-p", str(self.port), "vs_nav_sim", "navigate.launch", "world:=" + self.world,
             "scenario:=" + self.scenario_copy, "goal:=[%f, %f, %f]" % (gx, gy, math.radians(gyaw)),
             "rate_factor:=%g" % a.rate, "law:=" + a.law, "poster_size:=[]",
             "bag:=" + os.path.join(self.out, "soak.bag")] + a.launch_arg,
            env=self.env, stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)

    def info(self, ended):
        return {"scenario": self.s.name, "scenario_file": self.s.file, "minutes": self.args.minutes,
                "rate": self.args.rate, "seed": self.args.seed, "wall_s": time.time() - self.t_wall0,
                "sim_s": self.sim_elapsed() if self.t_sim0 is not None else 0.0, "ended": ended,
                "survivors": self.survivors, "sample_s": self.args.sample_s,
                "samples": len({r["t_wall"] for r in self.samples})}

    def write(self, ended="running"):
        """The outputs of what the soak has so far (write_outputs); summary.md's text."""
        info = self.info(ended)
        with self.lock:
            samples = list(self.samples)
        return write_outputs(self.out, info, self.laps, samples, list(self.latencies),
                             dict(self.cfg, sim_s=info["sim_s"]))

    # -- the whole
    def run(self):
        """The soak, from the master's start to the last process's end; (summary.md's text, why
        it ended: "done", "interrupted", "N laps in a row failed" or "error: ...")."""
        import rosgraph
        a, s = self.args, self.s
        self.cfg = {"window_s": a.window_minutes * 60.0, "warmup_s": a.warmup_minutes * 60.0,
                    "rss_bound": a.rss_bound}
        for f in ("samples.csv", "laps.csv", "latency.csv", "summary.md", "soak.json"):
            if os.path.exists(os.path.join(self.out, f)):
                os.remove(os.path.join(self.out, f))  # never an earlier soak's
        shutil.rmtree(os.path.join(self.out, "laps"), ignore_errors=True)
        os.makedirs(os.path.join(self.out, "laps"))
        write_csv(os.path.join(self.out, "samples.csv"), SAMPLE_COLUMNS, [])
        # run 0 of the scenario benchmark's: the nominal start, the world's copy, the scenario's copy
        self.world, world_doc = nav_bench.make_run(s, 0, a.seed, self.out)
        self.scenario_copy = nav_bench.make_run_scenario(s, 0, self.world, world_doc)
        ros_dir = os.path.join(self.out, "ros")
        shutil.rmtree(ros_dir, ignore_errors=True)
        os.makedirs(os.path.join(ros_dir, "tmp"))
        self.port = nav_bench.PORTS.reserve()
        self.env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % self.port, ROS_HOME=ros_dir,
                        ROS_LOG_DIR=os.path.join(ros_dir, "log"), TMPDIR=os.path.join(ros_dir, "tmp"))
        self.log = open(os.path.join(self.out, "soak.log"), "w")
        sampler = None
        ended = "interrupted"
        try:
            self.master = subprocess.Popen(["roscore", "-p", str(self.port)], env=self.env, stdout=self.log,
                                           stderr=subprocess.STDOUT, start_new_session=True)
            # this process is a node of the soak's master (the laps' monitors, the route's client),
            # with the master's /use_sim_time set before it starts (rospy reads it once)
            for k in ("ROS_MASTER_URI", "ROS_HOME", "ROS_LOG_DIR"):
                os.environ[k] = self.env[k]
            for _ in range(200):
                try:
                    rosgraph.Master("/soak_bench", master_uri=self.env["ROS_MASTER_URI"]).setParam(
                        "/use_sim_time", True)
                    break
                except Exception:  # noqa: BLE001 (the master is still starting)
                    if self.stop.is_set():
                        raise SoakError("interrupted") from None
                    time.sleep(0.1)
            else:
                raise SoakError("no ROS master on port %d after 20 s (see %s)" % (self.port, self.log.name))
            import actionlib
            import rospy
            from vs_nav_msgs.msg import NavigateRouteAction, NavigatorState
            rospy.init_node("soak_bench", disable_signals=True)
            rospy.Subscriber("/navigator/state", NavigatorState, self.on_state, queue_size=50)
            self.client = actionlib.SimpleActionClient("/navigate_route", NavigateRouteAction)
            sampler = threading.Thread(target=self.sampler, name="sampler", daemon=True)
            sampler.start()
            threading.Thread(target=self.wait_clock, name="clock", daemon=True).start()
            _, ended = laps_until(self.run_lap, self.sim_elapsed, a.minutes * 60.0, self.stop.is_set,
                                  a.max_failed_laps)
            if ended == "interrupted":
                ended = self.why
        except SoakError as e:
            ended = "error: %s" % e
            self.say(str(e))
        except OSError as e:  # roscore or roslaunch not found: not the workspace's environment
            ended = "error: %s" % e
            self.say("%s (run it as ./vsnav bench soak: the workspace's environment)" % e)
        finally:
            self.stop.set()  # the sampler's end; the nodes are still up for the last sample
            if sampler is not None:
                sampler.join(10)
            if self.launch is not None and self.launch.poll() is None:
                self.take_sample()  # the end, every process still there
            self.halt("soak over")
            self.survivors = nav_bench.end_processes(self.launch, None, self.master, self.env["ROS_MASTER_URI"])
            nav_bench.PORTS.release(self.port)
            if self.survivors:
                self.say("still running after the launch ended, killed: %s" % ", ".join(self.survivors))
            md = self.write(ended)
            self.log.close()
        return md, ended

    def wait_clock(self):
        import rospy
        while not self.stop.is_set() and not rospy.is_shutdown():
            t = rospy.get_time()
            if t > 0:
                self.t_sim0 = t
                return
            time.sleep(0.02)


def positive(kind, strict=True):
    """An argparse type: a float > 0 (>= 0 unless strict), named `kind` in the message."""
    def parse(text):
        try:
            v = float(text)
        except ValueError:
            v = float("nan")
        if not (v > 0 if strict else v >= 0) or math.isinf(v):
            raise argparse.ArgumentTypeError("must be a number %s 0 (%s); got %r" % (
                ">" if strict else ">=", kind, text))
        return v
    return parse


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], epilog=(
        "The bound: after the warm-up, every process's RSS grows by at most --rss-bound MB per hour "
        "(least-squares slope). Outputs: OUT/summary.md, samples.csv, latency.csv, laps.csv, soak.json, laps/, "
        "soak.log (docs/benchmark.md, \"Soak\")."))
    ap.add_argument("--minutes", type=positive("minutes of sim time"), default=60.0, metavar="N",
                    help="minutes of sim time to drive laps for (default 60); the lap running then is finished")
    ap.add_argument("--scenario", default=DEFAULT_SCENARIO, metavar="FILE",
                    help="a route scenario whose route is driven again and again (default: "
                         "vs_nav_sim/scenarios/route_loop.yaml, a loop back to its first waypoint)")
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "soak"), metavar="DIR",
                    help="output directory (default results/soak)")
    ap.add_argument("--sample-s", type=positive("s of wall time"), default=60.0, metavar="S",
                    help="s of WALL time between two samples of every process (default 60: once a minute)")
    ap.add_argument("--window-minutes", type=positive("minutes of sim time"), default=10.0, metavar="MIN",
                    help="minutes of sim time per window of the latency percentiles and the CPU %% (default 10)")
    ap.add_argument("--warmup-minutes", type=positive("minutes of sim time", strict=False), default=5.0,
                    metavar="MIN",
                    help="minutes of sim time before the memory is judged (default 5)")
    ap.add_argument("--rss-bound", type=positive("MB per hour"), default=20.0, metavar="MB_PER_HOUR",
                    help="MB per hour (2^20 bytes): the most a process's RSS may grow after the warm-up "
                         "(least-squares slope; default 20)")
    ap.add_argument("--max-failed-laps", type=int, default=3, metavar="N",
                    help="stop after N laps in a row that did not succeed (default 3)")
    ap.add_argument("--rate", type=positive("sim s per wall s"), default=1.0, metavar="F",
                    help="sim rate factor (1.0: the nodes keep up on 2 cores; faster starves the camera chain)")
    ap.add_argument("--law", default="IJP", metavar="LAW",
                    help="the navigator's control law (navigate.launch law:=, default IJP)")
    ap.add_argument("--seed", type=int, default=0, metavar="N", help="the world's noise seed (default 0)")
    ap.add_argument("--launch-arg", action="append", default=[], metavar="NAME:=VALUE",
                    help="extra navigate.launch arg:=value (e.g. stereo:=false)")
    args = ap.parse_args(argv)
    if args.max_failed_laps < 1:
        ap.error("--max-failed-laps must be >= 1 (laps in a row); got %d" % args.max_failed_laps)
    for la in args.launch_arg:
        if ":=" not in la:
            ap.error("--launch-arg takes NAME:=VALUE; got %r" % la)
    return args


def main(argv=None):
    args = parse_args(argv)
    args.out = os.path.abspath(args.out)  # the nodes run elsewhere: every path they get is absolute
    try:
        s = check_scenario(os.path.abspath(args.scenario))
    except SoakError as e:
        sys.exit("soak_bench: %s" % e)
    os.makedirs(args.out, exist_ok=True)
    soak = Soak(s, args)

    def interrupted(signum, _frame):
        # Ctrl-C or SIGTERM: the lap running is scored as far as it went, then everything stops
        soak.halt("interrupted (%s)" % signal.Signals(signum).name)
    signal.signal(signal.SIGINT, interrupted)
    signal.signal(signal.SIGTERM, interrupted)
    print("soak_bench: %s, %d waypoints%s, for %g min of sim time at rate %g; into %s" % (
        s.name, len(s.route), "" if loop_gap(s) < 0.5 else " (not a loop: each lap after the first begins %.1f m "
        "from its first waypoint)" % loop_gap(s), args.minutes, args.rate, args.out), flush=True)
    if s.faults:
        print("soak_bench: the scenario's faults are not injected in a soak: %s" % ", ".join(s.faults), flush=True)
    md, ended = soak.run()
    print(md)
    print("soak_bench: wrote %s (ended: %s)" % (os.path.join(args.out, "summary.md"), ended), flush=True)
    sys.exit(0 if ended == "done" else 1)


if __name__ == "__main__":
    main()
