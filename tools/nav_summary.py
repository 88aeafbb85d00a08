"""results/nav/summary.md of the scenario benchmark (tools/nav_bench.py): per scenario the
success rate with its Wilson 95 % interval, collisions, timeouts, medians, the poster sizes
given and used, the detection rate while not tracked, the loop's measures; then the runs
flagged, the runs that left processes behind and the runs that did not succeed."""
import math
import statistics
import time

from vs_nav_sim.scoring import LIVELOCK_EPISODES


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
                (": " + r["failure"]) if r.get("failure") else ""))
    return "\n".join(lines) + "\n"
