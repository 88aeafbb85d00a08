#!/usr/bin/python3
"""Merges the shards of a scenario benchmark into one output, as the sequential run's.

    ./vsnav bench merge --out DIR [--partial] SHARD_DIR ...

Each SHARD_DIR is the --out of `./vsnav bench nav --shard i/N` (tools/nav_shard.py): its
shard.json says which benchmark it is part of and which of its runs finished, its runs/ holds
every run's files (NAME_runKK.json with every field, the log, the trace, the world, the ROS
logs). The shards must be of one benchmark (the same scenarios, runs, scenario files and run
arguments, the same N) and each shard given once, else nothing is written and the exit
status is 1. A shard not given, or a run a shard did not finish, is reported with the runs
missing; then nothing is written either, unless --partial: DIR gets what there is (and a
SHARD_DIR that does not exist, a task that never began, is a shard not given). DIR/runs/
gets a copy of every run's files (the JSON's world_file pointing at DIR's copy) and DIR gets
runs.csv and summary.md from the runs in the sequential order, by nav_bench's own writer:
what `./vsnav bench nav --out DIR` would have written. No ROS, no build: files only."""
import argparse
import json
import os
import shutil
import sys
from types import SimpleNamespace

from nav_bench import write_results
from nav_shard import MANIFEST, plan, read_manifest, run_name, shard_runs


MANIFEST_KEYS = {"shard", "shards", "scenarios", "args", "done"}  # what nav_shard.manifest writes


class MergeError(Exception):
    """The shards cannot be merged (the message says why); nothing was written."""


def read_shard(d):
    """The manifest of shard directory d; MergeError when d is not a shard's output."""
    if not os.path.isdir(d):
        raise MergeError("%s: no such directory" % d)
    try:
        m = read_manifest(d)
    except ValueError as e:
        raise MergeError("%s: %s is not JSON: %s" % (d, MANIFEST, e)) from None
    if m is None:
        if os.path.isdir(os.path.join(d, "runs")):
            raise MergeError("%s is a benchmark output but not a shard's (no %s: run ./vsnav bench nav "
                             "with --shard i/N)" % (d, MANIFEST))
        raise MergeError("%s is not a benchmark output (no %s, no runs/)" % (d, MANIFEST))
    if not os.path.isdir(os.path.join(d, "runs")):
        raise MergeError("%s: %s but no runs/" % (d, MANIFEST))
    if not isinstance(m, dict) or not MANIFEST_KEYS <= set(m):
        raise MergeError("%s: %s is not nav_bench's (which has the keys %s)" % (
            d, MANIFEST, ", ".join(sorted(MANIFEST_KEYS))))
    return m


def check_same_benchmark(shards):
    """MergeError unless every (dir, manifest) of `shards` is of the first one's benchmark and
    no shard index comes twice."""
    d0, m0 = shards[0]
    for d, m in shards[1:]:
        if m["shards"] != m0["shards"]:
            raise MergeError("%s is shard %d/%d, %s shard %d/%d: not shards of one benchmark" % (
                d0, m0["shard"], m0["shards"], d, m["shard"], m["shards"]))
        if m["scenarios"] != m0["scenarios"]:
            raise MergeError("%s and %s are not shards of one benchmark: the scenarios (name, runs, file "
                             "digest) differ: %s vs %s" % (d0, d, scenarios_text(m0), scenarios_text(m)))
        for a in sorted(set(m0["args"]) | set(m["args"])):
            if m0["args"].get(a) != m["args"].get(a):
                raise MergeError("%s and %s are not shards of one benchmark: --%s %r vs %r" % (
                    d0, d, a.replace("_", "-"), m0["args"].get(a), m["args"].get(a)))
    seen = {}
    for d, m in shards:
        if m["shard"] in seen:
            raise MergeError("shard %d/%d given twice: %s and %s" % (m["shard"], m["shards"], seen[m["shard"]], d))
        seen[m["shard"]] = d


def scenarios_text(m):
    return ", ".join("%s x%d (%s)" % (s["name"], s["runs"], s["sha256"][:8]) for s in m["scenarios"])


def runs_text(runs):
    return ", ".join("%s:%d" % (r.scenario.name, r.k) for r in runs)


def collect(shards):
    """(the benchmark's runs in the sequential order, {index: (shard dir, result)} of those the
    shards finished, [lines saying what is missing]); MergeError when a run's JSON is not the
    run the benchmark has there."""
    m0 = shards[0][1]
    n = m0["shards"]
    runs = plan([SimpleNamespace(name=s["name"], runs=s["runs"]) for s in m0["scenarios"]])
    given = {m["shard"]: (d, m) for d, m in shards}
    found, missing = {}, []
    for i in range(n):
        mine = shard_runs(runs, i, n)
        if i not in given:
            missing.append("shard %d/%d not given: its %d runs missing: %s" % (i, n, len(mine), runs_text(mine)))
            continue
        d, m = given[i]
        done = set(m["done"])
        lacking = []
        for r in mine:
            path = os.path.join(d, "runs", run_name(r.scenario.name, r.k) + ".json")
            # a run not in done may have a file from an earlier invocation in the same --out
            if r.index not in done or not os.path.isfile(path):
                lacking.append(r)
                continue
            with open(path) as f:
                res = json.load(f)
            if (res.get("scenario"), res.get("run"), res.get("seed")) != (r.scenario.name, r.k, r.seed):
                raise MergeError("%s is scenario %r run %r seed %r, the benchmark's run %d is %s run %d seed %d" % (
                    path, res.get("scenario"), res.get("run"), res.get("seed"), r.index, r.scenario.name, r.k, r.seed))
            found[r.index] = (d, res)
        if lacking:
            missing.append("shard %d/%d (%s): %d of its %d runs not finished: %s" % (
                i, n, d, len(lacking), len(mine), runs_text(lacking)))
    return runs, found, missing


def copy_run_files(src_runs, name, dst_runs):
    """Copies run `name`'s files (NAME.*, NAME_*) but its JSON from src_runs into dst_runs."""
    for f in sorted(os.listdir(src_runs)):
        if not (f.startswith(name + ".") or f.startswith(name + "_")) or f == name + ".json":
            continue
        src, dst = os.path.join(src_runs, f), os.path.join(dst_runs, f)
        if os.path.isdir(dst) and not os.path.islink(dst):
            shutil.rmtree(dst)
        if os.path.isdir(src):
            shutil.copytree(src, dst, symlinks=True)
        else:
            shutil.copy2(src, dst)


def merge(out, dirs, partial=False):
    """Merges the shard directories `dirs` into `out` (above); returns (the rows written, in the
    sequential order, [lines saying what is missing]). MergeError: nothing written."""
    if not dirs:
        raise MergeError("no shard directories given")
    out = os.path.abspath(out)
    dirs = [os.path.abspath(d) for d in dirs]
    if out in dirs:
        raise MergeError("--out %s is one of the shards" % out)
    # a task that never began leaves no directory: with --partial, its shard is missing
    absent = [d for d in dirs if partial and not os.path.exists(d)]
    shards = [(d, read_shard(d)) for d in dirs if d not in absent]
    if not shards:
        raise MergeError("none of %s exists" % ", ".join(dirs))
    check_same_benchmark(shards)
    runs, found, missing = collect(shards)
    missing = ["%s: no such directory" % d for d in absent] + missing
    if missing and not partial:
        raise MergeError("runs missing (--partial merges what there is):\n  " + "\n  ".join(missing))
    if not found:
        raise MergeError("no finished run in %s" % ", ".join(dirs))
    dst_runs = os.path.join(out, "runs")
    os.makedirs(dst_runs, exist_ok=True)
    rows = []
    for r in runs:
        if r.index not in found:
            continue
        d, res = found[r.index]
        name = run_name(r.scenario.name, r.k)
        copy_run_files(os.path.join(d, "runs"), name, dst_runs)
        if res.get("world_file"):  # the copy, as a run into `out` would have it
            res["world_file"] = os.path.join(dst_runs, os.path.basename(res["world_file"]))
        with open(os.path.join(dst_runs, name + ".json"), "w") as f:
            json.dump(res, f, indent=1)
        rows.append(res)
    a = shards[0][1]["args"]
    write_results(out, rows, SimpleNamespace(rate=a["rate"], law=a["law"]))
    return rows, missing


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("shards", nargs="*", metavar="SHARD_DIR", help="the shards' --out directories")
    ap.add_argument("--out", required=True, help="the merged output (runs/, runs.csv, summary.md)")
    ap.add_argument("--partial", action="store_true", help="merge what there is when shards or runs are missing")
    args = ap.parse_args(argv)
    try:
        rows, missing = merge(args.out, args.shards, args.partial)
    except MergeError as e:
        sys.exit("nav_merge: %s" % e)
    for line in missing:
        print("nav_merge: PARTIAL: %s" % line, flush=True)
    print("nav_merge: %d runs from %d shards into %s (runs/, runs.csv, summary.md)" % (
        len(rows), len(args.shards), os.path.abspath(args.out)), flush=True)


if __name__ == "__main__":
    main()
