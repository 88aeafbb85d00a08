"""The scenario benchmark's runs in their sequential order, and one shard's share of them
(tools/nav_bench.py --shard i/N; tools/nav_merge.py puts the shards back together).

Run k of the i-th scenario (in scenario.scenario_files' order) has seed k + 1000 i and the
global index g, its position in the scenario-major list of every run. Shard i of N runs the
runs with g % N == i: N shards are the sequential benchmark run for run, seed for seed, and
interleaved so that every shard gets some runs of every scenario (the scenarios' durations
differ a lot). A shard's --out holds shard.json: which benchmark it is part of (the
scenarios with their runs and file digests, the arguments that change a run) and which of
its runs finished, rewritten after each, so that a merge never takes a stale run file."""
import hashlib
import json
import os
from collections import namedtuple

MANIFEST = "shard.json"
# the arguments that change what a run does: shards of one benchmark must agree on them
RUN_ARGS = ("rate", "law", "poster_size", "poster_size_factor", "launch_arg", "cpu_hog")

Run = namedtuple("Run", "index scenario k seed")  # index: g; scenario: its Scenario (or name and runs)


def plan(scenarios, runs=None):
    """Every run of the benchmark in the sequential order: `scenarios` as sorted (each with
    .name and .runs), `runs` the runs per scenario when given (--runs), else each one's."""
    out = []
    for i, s in enumerate(scenarios):
        for k in range(runs or s.runs):
            out.append(Run(len(out), s, k, k + 1000 * i))
    return out


def parse_shard(text):
    """(i, n) from "i/N" with 0 <= i < N; ValueError saying what is wrong."""
    i, sep, n = str(text).partition("/")
    try:
        i, n = int(i), int(n)
    except ValueError:
        i = n = None
    if not sep or i is None or n < 1 or not 0 <= i < n:
        raise ValueError("must be i/N with 0 <= i < N, e.g. 0/4; got %r" % (text,))
    return i, n


def shard_runs(runs, i, n):
    """The runs of shard i of n: those whose global index g has g % n == i."""
    return [r for r in runs if r.index % n == i]


def run_name(name, k):
    """The stem of run k's files in OUT/runs/ (NAME_runKK.json, NAME_runKK_world.yaml, ...)."""
    return "%s_run%02d" % (name, k)


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def manifest(scenarios, runs, args, i, n):
    """shard.json's document for shard i of n of the benchmark of `scenarios` (Scenario, read
    from files) with `runs` per scenario (None: each one's), nothing finished yet."""
    return {"shard": i, "shards": n,
            "scenarios": [{"name": s.name, "runs": runs or s.runs, "sha256": digest(s.file)} for s in scenarios],
            "args": {a: getattr(args, a) for a in RUN_ARGS},
            "done": []}


def write_manifest(out, doc):
    """Writes shard.json into `out` whole or not at all (a merge may read it while the shard runs)."""
    path = os.path.join(out, MANIFEST)
    with open(path + ".tmp", "w") as f:
        json.dump(doc, f, indent=1)
    os.replace(path + ".tmp", path)


def read_manifest(out):
    """The shard.json of `out`, or None when it has none."""
    path = os.path.join(out, MANIFEST)
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        return json.load(f)
