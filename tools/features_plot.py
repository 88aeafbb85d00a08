#!/usr/bin/python3
"""The feature study's figures, as the thesis's Figs. 1.9-1.11 (§1.5.2): from the CSV that
`./vsnav bench features --out DIR` writes (DIR/features.csv), per sequence (scale,
viewpoint, blur) the number and the percentage of true matches against the step, with the
views the whole pipeline found marked, and the cost per frame and per keypoint.

usage: tools/features_plot.py CSV OUT_DIR
Writes OUT_DIR/features_<sequence>.png and OUT_DIR/features_cost.png."""
import collections
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


UNITS = {"scale": "the poster smaller by (x)", "viewpoint": "viewpoint (deg)", "blur": "motion blur (px)"}


def load(path):
    rows = collections.defaultdict(lambda: collections.defaultdict(list))  # sequence -> feature -> rows
    with open(path) as f:
        for r in csv.DictReader(f):
            rows[r["sequence"]][r["feature"]].append(r)
    return rows


def slug(name):
    return "".join(c if c.isalnum() else "_" for c in name.split(" (")[0]).strip("_").lower()


def plot_sequence(name, by_feature, out_dir):
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    for feature, rs in sorted(by_feature.items()):
        steps = [float(r["step"]) for r in rs]
        true = [int(r["true_matches"]) for r in rs]
        share = [100.0 * int(r["true_matches"]) / max(1, int(r["matches"])) for r in rs]
        line, = a.plot(steps, true, marker="o", label=feature)
        b.plot(steps, share, marker="o", color=line.get_color(), label=feature)
        found = [(s, t) for s, t, r in zip(steps, true, rs) if r["found"] == "1"]
        if found:  # the pipeline found the poster: a filled marker
            a.plot(*zip(*found), linestyle="none", marker="o", markersize=9, markerfacecolor="none",
                   color=line.get_color())
    a.set_yscale("symlog", linthresh=10)
    unit = next((u for k, u in UNITS.items() if name.startswith(k)), "step")
    a.set_xlabel(unit)
    a.set_ylabel("true matches (circled: the pipeline found the poster)")
    b.set_xlabel(unit)
    b.set_ylabel("true matches, % of the ratio-test matches")
    b.set_ylim(0, 105)
    for ax in (a, b):
        ax.grid(alpha=0.3)
    a.legend(fontsize=8)
    fig.suptitle(name)
    fig.tight_layout()
    path = os.path.join(out_dir, "features_%s.png" % slug(name))
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def plot_cost(rows, out_dir):
    features = sorted({f for seq in rows.values() for f in seq})
    ms, us = [], []
    for f in features:
        m = sorted(float(r["ms"]) for seq in rows.values() for r in seq.get(f, []))
        u = sorted(float(r["us_per_keypoint"]) for seq in rows.values() for r in seq.get(f, []))
        ms.append(m[len(m) // 2] if m else 0)
        us.append(u[len(u) // 2] if u else 0)
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 3.5))
    a.bar(features, ms, color="tab:blue")
    a.set_ylabel("ms per frame (median, one core)")
    a.set_yscale("log")
    b.bar(features, us, color="tab:orange")
    b.set_ylabel("µs per keypoint (median)")
    b.set_yscale("log")
    for ax in (a, b):
        ax.grid(alpha=0.3, axis="y")
    fig.suptitle("the cost of each feature (detection + description, 640x480)")
    fig.tight_layout()
    path = os.path.join(out_dir, "features_cost.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def main():
    if len(sys.argv) != 3 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) == 2 else 2
    rows = load(sys.argv[1])
    if not rows:
        print("features_plot: no rows in %s" % sys.argv[1], file=sys.stderr)
        return 1
    os.makedirs(sys.argv[2], exist_ok=True)
    for name, by_feature in rows.items():
        if len({r["step"] for rs in by_feature.values() for r in rs}) > 1:  # a sequence, not one pair
            print(plot_sequence(name, by_feature, sys.argv[2]))
    print(plot_cost(rows, sys.argv[2]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
