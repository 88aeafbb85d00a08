#!/usr/bin/python3
"""results/nav/summary.md of the scenario benchmark (tools/nav_bench.py): per scenario the
success rate with its Wilson 95 % interval, collisions, timeouts, medians, the poster sizes
given and used, the detection rate while not tracked, the loop's measures; the route
scenarios' table (waypoints reached, stop-waypoint errors, leg times, losses and searches
per leg) when there are any; then the runs flagged, the runs that left processes behind and
the runs that did not succeed.

    tools/nav_summary.py RESULTS [--rate R] [--law L] [--out summary.md] [--csv runs.csv]

re-summarizes a benchmark's results: RESULTS a directory (its runs/*.json, the complete
results, in the order of its runs.csv; without them its runs.csv) or a runs.csv (older files
without the route columns included; the per-loss recovery errors are not in a runs.csv, so
that column is "–"). --csv rewrites runs.csv from the rows (the current columns)."""
import argparse
import csv
import json
import math
import os
import statistics
import sys
import time

try:
    import vs_nav_sim  # noqa: F401 (the devel space's, catkin_python_setup)
except ImportError:  # a source tree without a built devel space
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "vs_nav_sim", "src"))
from vs_nav_sim.scoring import LIVELOCK_EPISODES, PASS_SLACK  # noqa: E402

# runs.csv columns that hold ';'-joined lists (a route's, tools/nav_bench.py ROUTE_COLUMNS)
LIST_COLUMNS = {"waypoint_modes", "leg_times", "leg_losses", "leg_searches", "stop_position_errors",
                "stop_heading_errors_deg", "pass_position_errors"}


def wilson(successes, n, z=1.96):
    if n == 0:
        return (float("nan"), float("nan"))
    p = successes / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def median(rows, key, only_success=False):
    v = [r[key] for r in rows if (r.get("success") or not only_success) and isinstance(r.get(key), (int, float))
         and not math.isnan(r[key])]
    return statistics.median(v) if v else float("nan")


def sizes(rows):
    """The given sizes and what the tracker ended up using, e.g. '0.9x0.9 → given (10)'."""
    counts = {}
    for r in rows:
        k = "%s → %s" % (r.get("poster_size_given", "?"), r.get("size_source") or "?")
        counts[k] = counts.get(k, 0) + 1
    return ", ".join("%s (%d)" % kv for kv in sorted(counts.items()))


def detection_rate(rows):
    n = sum(r.get("detections_untracked", 0) for r in rows)
    t = sum(r.get("untracked_time", 0.0) for r in rows)
    return "%.1f (%.0f)" % (n / t, median(rows, "detection_ms_median")) if t > 0 else "–"


def episodes_text(rows):
    v = [r["max_episodes_one_obstacle"] for r in rows if isinstance(r.get("max_episodes_one_obstacle"), int)]
    return "%g (%d)" % (statistics.median(v), max(v)) if v else "–"


def slowest_text(rows):
    m = median(rows, "time")
    t = [r["time"] for r in rows if isinstance(r.get("time"), (int, float))]
    return "%.1f" % (max(t) / m) if t and m > 0 else "–"


def summary(rows, args):
    lines = ["# Scenario benchmark", "",
             "`./vsnav bench nav` (%s), rate factor %g, law %s. Success: GOAL_REACHED within 10 cm and 5 deg "
             "of the goal by the ground truth, no collision. Intervals: Wilson 95 %%. Medians over all runs "
             "(errors: over the successful runs)." % (time.strftime("%Y-%m-%d"), args.rate, args.law), "",
             "| scenario | runs | success | 95 % CI | collisions | timeouts | final error median (cm) | "
             "heading median (deg) | min clearance (m) | within d0 (%) | path (m) | time (s) | sign changes | "
             "losses / recovered | re-detections | estimate vs re-detection, median px (n) | latency median (ms) | "
             "false successes | poster size given → used | detections while not tracked, per s (median ms) | "
             "avoidance episodes per obstacle, median (max) | livelocks | time per m, median | slowest / median time |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- "
             "| --- | --- | --- | --- | --- | --- | --- |"]
    names = []
    for r in rows:
        if r["scenario"] not in names:
            names.append(r["scenario"])
    allr = []
    for name in names + ["all"]:
        rs = [r for r in rows if r["scenario"] == name] if name != "all" else rows
        n = len(rs)
        ok = sum(1 for r in rs if r.get("success"))
        lo, hi = wilson(ok, n)
        clear = [r["min_clearance"] for r in rs
                 if isinstance(r.get("min_clearance"), (int, float)) and math.isfinite(r["min_clearance"])]
        rec = sorted(e for r in rs for e in (r.get("recovery_errors_px") or []))
        lines.append("| %s | %d | %d/%d | %.0f-%.0f %% | %d | %d | %.1f | %.2f | %.3f | %.1f | %.2f | %.1f | %.0f | %d / %d | %d | %s | %.1f |" % (
            ("**all**" if name == "all" else name), n, ok, n, 100 * lo, 100 * hi,
            sum(1 for r in rs if r.get("collision")), sum(1 for r in rs if r.get("timeout")),
            100 * median(rs, "final_position_error", True), median(rs, "final_heading_error_deg", True),
            min(clear) if clear else float("nan"), median(rs, "time_within_d0_pct"), median(rs, "path_length"),
            median(rs, "time"), median(rs, "w_sign_changes"),
            sum(r.get("target_losses", 0) for r in rs), sum(r.get("recoveries", 0) for r in rs),
            sum(r.get("re_detections", 0) for r in rs),
            ("%.1f (%d)" % (rec[len(rec) // 2], len(rec))) if rec else "–", median(rs, "image_latency_median_ms"))
            + " %d | %s | %s |" % (
                sum(1 for r in rs if r.get("false_success")), sizes(rs), detection_rate(rs))
            + " %s | %d | %.1f | %s |" % (
                episodes_text(rs), sum(1 for r in rs if r.get("livelock")), median(rs, "time_per_metre"),
                slowest_text(rs) if name != "all" else "–"))
    lines += route_table(rows)
    locked = [r for r in rows if r.get("livelock")]
    if locked:
        lines += ["", "## Runs flagged: one obstacle needed more than %d avoidance episodes" % LIVELOCK_EPISODES, ""]
        for r in locked:
            lines.append("- %s run %d (seed %d): %d episodes of one obstacle, %d in all, %.0f s, %s" % (
                r["scenario"], r["run"], r["seed"], r["max_episodes_one_obstacle"], r["avoidance_episodes"],
                r.get("time", float("nan")), r.get("behaviour")))
    left = [r for r in rows if r.get("survivors")]
    if left:
        lines += ["", "## Runs that left processes running (killed; the runs after them were not starved)", ""]
        for r in left:
            lines.append("- %s run %d (seed %d): %s" % (r["scenario"], r["run"], r["seed"], ", ".join(r["survivors"])))
    fails = [r for r in rows if not r.get("success")]
    if fails:
        lines += ["", "## Runs that did not succeed", ""]
        for r in fails:
            lines.append("- %s run %d (seed %d): %s%s%s, final error %.3f m / %.1f deg%s" % (
                r["scenario"], r["run"], r["seed"], r.get("behaviour"), " (timeout)" if r.get("timeout") else "",
                " (FALSE SUCCESS: the truth contradicts it)" if r.get("false_success") else "",
                r.get("final_position_error", float("nan")), r.get("final_heading_error_deg", float("nan")),
                (": " + r["failure"]) if r.get("failure") else "")
                + ("; route %s/%s waypoints: %s" % (r.get("waypoints_reached"), r.get("waypoints"), r["route_failure"])
                   if r.get("route_failure") else ""))
    return "\n".join(lines) + "\n"


def numbers(values):
    """The finite numbers of a list (None, '-' and nan left out)."""
    return [v for v in values or [] if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)]


def per_leg(rs, key, how):
    """'a; b; c': `how` of each leg's values over the runs `rs` (the legs of the longest route)."""
    n = max((len(r.get(key) or []) for r in rs), default=0)
    out = []
    for k in range(n):
        v = numbers([(r.get(key) or [])[k] for r in rs if len(r.get(key) or []) > k])
        out.append(how(v) if v else "–")
    return "; ".join(out) if out else "–"


def stop_errors(rs):
    """(pooled position errors m, heading errors deg, {waypoint: ([m], [deg])}) of the stop
    waypoints handed over in the runs `rs`, by waypoint index (waypoint_modes gives them)."""
    pos, head, by = [], [], {}
    for r in rs:
        modes = r.get("waypoint_modes") or []
        stops = [k for k, m in enumerate(modes) if m != "pass"] or list(range(len(r.get("stop_position_errors") or [])))
        for k, p, h in zip(stops, r.get("stop_position_errors") or [], r.get("stop_heading_errors_deg") or []):
            if numbers([p]) and numbers([h]):
                pos.append(p)
                head.append(h)
                by.setdefault(k, ([], []))[0].append(p)
                by[k][1].append(h)
    return pos, head, by


def route_table(rows):
    """The route scenarios' table (lines, with its heading), [] without a route run."""
    routes = [r for r in rows if r.get("waypoints")]
    if not routes:
        return []
    lines = ["", "## Routes", "",
             "Success: every waypoint reached in order by the ground truth at its hand-over (the moment the "
             "navigator left it for the next; the last: GOAL_REACHED): stop waypoints within 10 cm and 5 deg, "
             "pass waypoints within their switch distance + %.1f m; GOAL_REACHED at the end, no collision. "
             "Waypoints count from 0 as the navigator's; leg k is the drive to waypoint k (the first from the "
             "route's start). Stop errors: medians over the stop waypoints handed over (the worst: the stop "
             "waypoint with the largest median); leg times: medians over the legs that ended; losses and "
             "searches: sums over the runs." % PASS_SLACK, "",
             "| scenario | runs | success | collisions | waypoints reached | stop error median (cm / deg) | "
             "worst stop waypoint, median (cm / deg) | leg time median (s), per leg | losses per leg | "
             "searches per leg |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    names = []
    for r in routes:
        if r["scenario"] not in names:
            names.append(r["scenario"])
    for name in names + (["all"] if len(names) > 1 else []):
        rs = [r for r in routes if r["scenario"] == name] if name != "all" else routes
        ok = sum(1 for r in rs if r.get("success"))
        pos, head, by = stop_errors(rs)
        worst = max(by.items(), key=lambda kv: statistics.median(kv[1][0])) if by else None
        one = name != "all"  # per-leg columns for one scenario (one route)
        lines.append("| %s | %d | %d/%d | %d | %d/%d | %s | %s | %s | %s | %s |" % (
            "**all**" if name == "all" else name, len(rs), ok, len(rs), sum(1 for r in rs if r.get("collision")),
            sum(r.get("waypoints_reached") or 0 for r in rs), sum(r.get("waypoints") or 0 for r in rs),
            "%.1f / %.2f" % (100 * statistics.median(pos), statistics.median(head)) if pos else "–",
            "%d: %.1f / %.2f" % (worst[0], 100 * statistics.median(worst[1][0]), statistics.median(worst[1][1]))
            if worst else "–",
            per_leg(rs, "leg_times", lambda v: "%.1f" % statistics.median(v)) if one else "–",
            per_leg(rs, "leg_losses", lambda v: "%d" % sum(v)) if one else
            "%d" % sum(sum(numbers(r.get("leg_losses"))) for r in rs),
            per_leg(rs, "leg_searches", lambda v: "%d" % sum(v)) if one else
            "%d" % sum(sum(numbers(r.get("leg_searches"))) for r in rs)))
    return lines


def value(column, text):
    """A runs.csv cell as the result had it: '' missing (None), True/False, numbers, lists."""
    if text == "":
        return None
    if column in LIST_COLUMNS:
        return [value("", t) if t != "-" else None for t in text.split(";")]
    if text in ("True", "False"):
        return text == "True"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def read_csv(path):
    """The rows of a runs.csv (any version: the columns it has), typed; empty cells left out."""
    with open(path, newline="") as f:
        return [{c: value(c, t) for c, t in row.items() if t != ""} for row in csv.DictReader(f)]


def read_results(path):
    """A benchmark's rows: a runs.csv, or a directory's runs/*.json in its runs.csv's order
    (the rest after, by name), else its runs.csv."""
    if not os.path.isdir(path):
        return read_csv(path)
    csv_path, log_dir = os.path.join(path, "runs.csv"), os.path.join(path, "runs")
    files = sorted(f for f in os.listdir(log_dir) if f.endswith(".json")) if os.path.isdir(log_dir) else []
    if not files:
        return read_csv(csv_path)
    rows = [json.load(open(os.path.join(log_dir, f))) for f in files]
    order = {}
    if os.path.exists(csv_path):
        for i, r in enumerate(read_csv(csv_path)):
            order[(r.get("scenario"), r.get("run"))] = i
    return sorted(rows, key=lambda r: order.get((r.get("scenario"), r.get("run")), len(order)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results", help="a results directory (runs/*.json, runs.csv) or a runs.csv")
    ap.add_argument("--rate", type=float, default=1.0, help="the benchmark's rate factor (for the heading)")
    ap.add_argument("--law", default="IJP", help="its law (for the heading)")
    ap.add_argument("--out", help="write summary.md here (default: print it)")
    ap.add_argument("--csv", help="write the rows as runs.csv here (tools/nav_bench.py's columns)")
    args = ap.parse_args()
    rows = read_results(args.results)
    if not rows:
        sys.exit("nav_summary: no runs in %s" % args.results)
    md = summary(rows, args)
    if args.out:
        open(args.out, "w").write(md)
    else:
        print(md, end="")
    if args.csv:
        from nav_bench import write_csv
        write_csv(args.csv, rows)


if __name__ == "__main__":
    main()
