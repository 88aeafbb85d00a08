#!/usr/bin/python3
"""./vsnav bench vo [--noise GREY] [--out DIR]: stereo visual odometry against the ground truth.

Runs bench_vo (the simulator's core drives 20 m and more in the shipped worlds; the VO on
every stereo pair, one core) and scores its trajectory and the wheel odometry's of the same
runs with evo (PyPI; installed into .build/venv on first use): translational drift = evo's
RPE of the translation over 1 m steps, in % of the metre; rotational drift = RPE of the
rotation angle over 1 m steps, deg/m; both the mean over all steps; and KITTI-style over
every segment of 2, 5, 10 and 20 m (its error over its length; by length, up to 80 m on the
long run). Also the end-point
error in % of the distance and the ms per stereo pair. Writes DIR/summary.md (default
results/vo/) beside the TUM files, which evo's command-line tools read as they are
(e.g. `evo_traj tum results/vo/room_loop_*.tum --ref results/vo/room_loop_gt.tum -p`).
"""
import argparse
import csv
import os
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV = os.path.join(ROOT, ".build", "venv")
EVO = "evo==1.38.1"


def evo_python():
    py = os.path.join(VENV, "bin", "python")
    ok = os.path.exists(py) and subprocess.call([py, "-c", "import evo"], stderr=subprocess.DEVNULL) == 0
    if not ok:
        print("vo_bench: installing %s into %s (PyPI)" % (EVO, VENV), flush=True)
        subprocess.check_call([sys.executable, "-m", "venv", VENV])
        subprocess.check_call([os.path.join(VENV, "bin", "pip"), "install", "-q", EVO])
    return py


SCORE = r'''
import json, sys
from evo.tools import file_interface
from evo.core import metrics, sync
import numpy as np
gt = file_interface.read_tum_trajectory_file(sys.argv[1])
out = {}
for name in sys.argv[2:]:
    est = file_interface.read_tum_trajectory_file(name)
    ref, est = sync.associate_trajectories(gt, est, max_diff=0.01)
    r = {}
    for key, rel in (("t", metrics.PoseRelation.translation_part), ("r", metrics.PoseRelation.rotation_angle_deg)):
        m = metrics.RPE(rel, delta=1.0, delta_unit=metrics.Unit.meters, all_pairs=False)
        m.process_data((ref, est))
        r[key] = m.get_statistic(metrics.StatisticsType.mean)
        r[key + "_max"] = m.get_statistic(metrics.StatisticsType.max)
    # the end point: both trajectories expressed from their first pose
    a = np.linalg.inv(ref.poses_se3[0]) @ ref.poses_se3[-1]
    b = np.linalg.inv(est.poses_se3[0]) @ est.poses_se3[-1]
    r["end"] = float(np.linalg.norm(a[:3, 3] - b[:3, 3]))
    d = np.linalg.inv(a[:3, :3]) @ b[:3, :3]
    r["end_r"] = float(np.degrees(np.arccos(np.clip((np.trace(d) - 1) / 2, -1, 1))))
    # KITTI-style: every segment of 2, 5, 10 and 20 m that fits the run, its error over its length
    seg_t, seg_r = [], []
    r["by_length"] = {}
    for L in (2.0, 5.0, 10.0, 20.0, 50.0, 80.0, 100.0, 150.0):
        if L > 0.8 * ref.path_length:
            continue
        e = []
        for rel in (metrics.PoseRelation.translation_part, metrics.PoseRelation.rotation_angle_deg):
            m = metrics.RPE(rel, delta=L, delta_unit=metrics.Unit.meters, all_pairs=True)
            m.process_data((ref, est))
            e.append(m.get_statistic(metrics.StatisticsType.mean) / L)
        r["by_length"]["%g" % L] = e
        if L <= 20.0:  # the headline mean: the lengths every run has
            seg_t.append(e[0])
            seg_r.append(e[1])
    r["seg_t"] = float(np.mean(seg_t))
    r["seg_r"] = float(np.mean(seg_r))
    r["length"] = float(ref.path_length)
    out[name] = r
print(json.dumps(out))
'''

# Where the heading error of VO+wheel comes from: its yaw error (against the ground truth)
# summed over the pairs of each kind, by the timing CSV's trusted flag and the true turn.
BUDGET = r'''
import csv, json, sys
import numpy as np
from scipy.spatial.transform import Rotation
gt, est = np.loadtxt(sys.argv[1]), np.loadtxt(sys.argv[2])
rows = list(csv.DictReader(open(sys.argv[3])))
assert len(gt) == len(est) == len(rows)
yaw = lambda a: np.unwrap(Rotation.from_quat(a[:, 4:8]).as_euler("xyz")[:, 2])
yg, ye = yaw(gt), yaw(est)
de, dg = np.diff(ye - yg), np.diff(yg)
step = np.linalg.norm(np.diff(gt[:, 1:3], axis=0), axis=1)
trusted = np.array([r["trusted"] == "1" for r in rows])[1:]
turning = np.abs(dg) > 1e-3  # rad per pair
out = {}
for name, m in (("turns", turning & trusted), ("straight", ~turning & trusted), ("bridged", ~trusted)):
    out[name] = dict(pairs=int(m.sum()), error=float(np.degrees(de[m].sum())), turned=float(np.degrees(np.abs(dg[m]).sum())),
                     driven=float(step[m].sum()))
print(json.dumps(out))
'''


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "vo"))
    ap.add_argument("--noise", type=float, default=1.0, help="stereo pixel noise, grey levels (default 1)")
    ap.add_argument("--runs", default="room_loop,corridor_return,room_long",
                    help="comma-separated run names (default: all three; room_long is the room six times round, 101 m; "
                         "room_200, twelve times round for 100 and 150 m segments, only when named)")
    ap.add_argument("--score-only", action="store_true",
                    help="score the files of the last run in --out again (its bench_vo output, DIR/bench_vo.out)")
    ap.add_argument("extra", nargs="*", help="bench_vo options after --, e.g. -- --quality 0.01")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    py = evo_python()
    exe = os.path.join(ROOT, ".build", "devel", "lib", "vs_nav_perception", "bench_vo")
    cmd = [exe, args.out, "--noise", str(args.noise), "--runs", args.runs] + args.extra
    t0 = time.time()
    saved = os.path.join(args.out, "bench_vo.out")
    if args.score_only:
        lines = open(saved).read().strip().splitlines()
    else:
        lines = subprocess.check_output(cmd, text=True).strip().splitlines()
        open(saved, "w").write("\n".join(lines) + "\n")
    rows = []
    import json
    for line in lines:
        f = line.split()
        name, world, dist, pairs, keys, untrusted = f[0], f[1], float(f[2]), int(f[4]), int(f[6]), int(f[8])
        ms_med, ms_p95, ms_max = float(f[12]), float(f[14]), float(f[16])
        base = os.path.join(args.out, name)
        res = json.loads(subprocess.check_output(
            [py, "-c", SCORE, base + "_gt.tum", base + "_vo.tum", base + "_vo_bridged.tum", base + "_wheel.tum",
             base + "_vo_laser.tum", base + "_laser.tum", base + "_vo_heading.tum"],
            text=True))
        vo, vb, wh = res[base + "_vo.tum"], res[base + "_vo_bridged.tum"], res[base + "_wheel.tum"]
        vl, lo, vh = res[base + "_vo_laser.tum"], res[base + "_laser.tum"], res[base + "_vo_heading.tum"]
        rows.append(dict(name=name, world=world, dist=dist, pairs=pairs, keys=keys, untrusted=untrusted,
                         vo_t=100 * vo["t"], vo_r=vo["r"], vo_end=100 * vo["end"] / vo["length"],
                         vb_t=100 * vb["t"], vb_r=vb["r"], vb_end=100 * vb["end"] / vb["length"],
                         wh_t=100 * wh["t"], wh_r=wh["r"], wh_end=100 * wh["end"] / wh["length"],
                         vo_st=100 * vo["seg_t"], vo_sr=vo["seg_r"], vb_st=100 * vb["seg_t"], vb_sr=vb["seg_r"],
                         wh_st=100 * wh["seg_t"], wh_sr=wh["seg_r"], vo_er=vo["end_r"] / vo["length"],
                         vb_er=vb["end_r"] / vb["length"], wh_er=wh["end_r"] / wh["length"],
                         ms_med=ms_med, ms_p95=ms_p95, ms_max=ms_max,
                         vb_len=vb["by_length"], wh_len=wh["by_length"], vl=vl, lo=lo, vh=vh,
                         heading_aided=int(f[24]),
                         scans=int(f[20]), scans_matched=int(f[22]),
                         budget_laser=json.loads(subprocess.check_output(
                             [py, "-c", BUDGET, base + "_gt.tum", base + "_vo_laser.tum", base + "_timing.csv"],
                             text=True)),
                         budget=json.loads(subprocess.check_output(
                             [py, "-c", BUDGET, base + "_gt.tum", base + "_vo_bridged.tum", base + "_timing.csv"],
                             text=True))))
    md = ["# Stereo visual odometry", "",
          "`./vsnav bench vo` (%s): the simulator's stereo pair (640×480, 15 Hz, b = 0.12 m, pixel noise %.1f grey "
          "levels) on runs in the shipped worlds; drift is evo's RPE over 1 m steps (mean), end = end-point error in %% "
          "of the distance (distance-weighted over the runs in the last row). VO: the last velocity held over untrusted "
          "pairs for hold_time, then standstill; VO+wheel: the wheel odometry's increments bridge them (the nodelet's "
          "~bridge_odom_topic). Both in 2-D mode (two_d_mode, the default: each step taken as its motion along the floor). "
          "ms per pair on one core (cv::setNumThreads(1))." % (time.strftime("%Y-%m-%d"), args.noise),
          "",
          "| run | world | m | pairs | keys | untrusted | VO drift % | VO deg/m | VO end % | VO+wheel drift % "
          "| VO+wheel deg/m | VO+wheel end % | wheel drift % | wheel deg/m | wheel end % | ms median | ms p95 |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append("| %(name)s | %(world)s | %(dist).1f | %(pairs)d | %(keys)d | %(untrusted)d | %(vo_t).2f | %(vo_r).3f | "
                  "%(vo_end).2f | %(vb_t).2f | %(vb_r).3f | %(vb_end).2f | %(wh_t).2f | %(wh_r).3f | %(wh_end).2f | "
                  "%(ms_med).1f | %(ms_p95).1f |" % r)
    # the "all" rows: the two runs of 20-34 m (room_long repeats the room; it has its own row)
    short = [r for r in rows if r["name"] not in ("room_long", "room_200")]
    if short:
        md.append("| **all** (room_loop, corridor_return) | | %.1f | %d | %d | %d | %.2f | %.3f | %.2f | %.2f | %.3f | %.2f | %.2f | %.3f | %.2f | %.1f "
                  "| %.1f |" % (
            sum(r["dist"] for r in short), sum(r["pairs"] for r in short), sum(r["keys"] for r in short),
            sum(r["untrusted"] for r in short),
            *(sum(r[k] * r["dist"] for r in short) / sum(r["dist"] for r in short)
              for k in ("vo_t", "vo_r", "vo_end", "vb_t", "vb_r", "vb_end", "wh_t", "wh_r", "wh_end")),
            statistics.median(r["ms_med"] for r in short), max(r["ms_p95"] for r in short)))
    md += ["", "Over segments (KITTI-style, as the libviso2 / ORB-SLAM2 figures are: every segment of 2, 5, 10 and "
           "20 m that fits the run, its end error over its length, the mean over segments and lengths; and the heading "
           "error at the run's end over its length):", "",
           "| run | VO % | VO deg/m | VO+wheel % | VO+wheel deg/m | wheel % | wheel deg/m | end heading error, deg/m: VO "
           "| VO+wheel | wheel |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append("| %(name)s | %(vo_st).2f | %(vo_sr).4f | %(vb_st).2f | %(vb_sr).4f | %(wh_st).2f | %(wh_sr).4f | "
                  "%(vo_er).4f | %(vb_er).4f | %(wh_er).4f |" % r)
    if short:
        md.append("| **all** (room_loop, corridor_return) | %.2f | %.4f | %.2f | %.4f | %.2f | %.4f | %.4f | %.4f | %.4f |" % tuple(
            sum(r[k] * r["dist"] for r in short) / sum(r["dist"] for r in short)
            for k in ("vo_st", "vo_sr", "vb_st", "vb_sr", "wh_st", "wh_sr", "vo_er", "vb_er", "wh_er")))
    lengths = sorted({float(L) for r in rows for L in r["vb_len"]})
    md += ["", "By segment length (VO+wheel, the nodelet's default; wheel odometry in brackets): translation %, "
           "rotation deg/m. KITTI's protocol (100-800 m segments) is what the libviso2 / ORB-SLAM2 figures use; a "
           "heading error that wanders (a random walk) falls per metre as 1/sqrt(L), one that drifts steadily does not; "
           "the 101 m run shows how much of it drifts.", "",
           "| run | " + " | ".join("%g m" % L for L in lengths) + " |", "|---|" + "---|" * len(lengths)]
    for r in rows:
        cells = []
        for L in lengths:
            k = "%g" % L
            cells.append("%.2f %% / %.4f (%.2f / %.3f)" % (100 * r["vb_len"][k][0], r["vb_len"][k][1], 100 * r["wh_len"][k][0],
                                                          r["wh_len"][k][1]) if k in r["vb_len"] else "")
        md.append("| %s | " % r["name"] + " | ".join(cells) + " |")
    md += ["", "Where the heading error of VO+wheel comes from: its yaw error summed over the pairs of each kind (turns "
           "on the spot and straight driving where the VO is trusted; the untrusted pairs bridged by the wheel odometry), "
           "with what the robot turned and drove over them; the VO's own drift per metre over its trusted pairs.", "",
           "| run | turns, trusted | straight, trusted | bridged | trusted, deg/m |", "|---|---|---|---|---|"]
    for r in rows:
        b = r["budget"]
        own = (b["turns"]["error"] + b["straight"]["error"]) / max(1e-9, b["turns"]["driven"] + b["straight"]["driven"])
        md.append("| %s | %+.2f° over %.0f° (%d pairs) | %+.2f° over %.1f m (%d pairs) | %+.2f° over %.0f° and %.1f m (%d pairs) "
                  "| %.4f |" % (r["name"], b["turns"]["error"], b["turns"]["turned"], b["turns"]["pairs"], b["straight"]["error"],
                                b["straight"]["driven"], b["straight"]["pairs"], b["bridged"]["error"], b["bridged"]["turned"],
                                b["bridged"]["driven"], b["bridged"]["pairs"], abs(own)))
    md += ["", "VO+laser: the laser odometry bridges the untrusted pairs instead of the wheels (vs_nav_obstacles' "
           "LaserOdometry: each scan matched point-to-line against a key scan, the match's heading and the wheels' "
           "distance; the laser_odometry nodelet's /laser_odom as the VO nodelet's ~bridge_odom_topic, without the "
           "bridge calibration). The laser odometry alone beside it, at its scans (10 Hz).", "",
           "| run | scans matched | VO+laser drift % / deg/m (1 m) | segments 2-20 m % / deg/m | by length: "
           + " / ".join("%g m" % L for L in lengths) + " | end % | end heading deg/m | bridged error | laser odometry "
           "alone, segments % / deg/m |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        vl, lo, b = r["vl"], r["lo"], r["budget_laser"]["bridged"]
        md.append("| %s | %d / %d | %.2f / %.3f | %.2f / %.4f | %s | %.2f | %.4f | %+.2f° over %.0f° (%d pairs) | %.2f / %.4f |" % (
            r["name"], r["scans_matched"], r["scans"], 100 * vl["t"], vl["r"], 100 * vl["seg_t"], vl["seg_r"],
            " / ".join("%.4f" % vl["by_length"]["%g" % L][1] if "%g" % L in vl["by_length"] else "-" for L in lengths),
            100 * vl["end"] / vl["length"], vl["end_r"] / vl["length"], b["error"], b["turned"], b["pairs"],
            100 * lo["seg_t"], lo["seg_r"]))
    md += ["", "VO+wheel with the laser odometry's heading (the nodelet's ~heading_odom_topic: laser_odom): the pose "
           "takes the laser odometry's heading (anchored at the start; plus the VO's turn since its fix; per pair "
           "heading_gain of the way from the VO's turn to it) and the VO's translation steps, re-chained along it; the "
           "wheels bridge the untrusted pairs as in VO+wheel. The navigate.launch configuration.", "",
           "| run | pairs aided | drift % / deg/m (1 m) | segments 2-20 m % / deg/m | by length, deg/m: "
           + " / ".join("%g m" % L for L in lengths) + " | end % | end heading deg/m |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        vh = r["vh"]
        md.append("| %s | %d / %d | %.2f / %.3f | %.2f / %.4f | %s | %.2f | %.4f |" % (
            r["name"], r["heading_aided"], r["pairs"], 100 * vh["t"], vh["r"], 100 * vh["seg_t"], vh["seg_r"],
            " / ".join("%.4f" % vh["by_length"]["%g" % L][1] if "%g" % L in vh["by_length"] else "-" for L in lengths),
            100 * vh["end"] / vh["length"], vh["end_r"] / vh["length"]))
    if short:
        getters = (lambda r: 100 * r["vh"]["t"], lambda r: r["vh"]["r"], lambda r: 100 * r["vh"]["seg_t"],
                   lambda r: r["vh"]["seg_r"], lambda r: 100 * r["vh"]["end"] / r["vh"]["length"],
                   lambda r: r["vh"]["end_r"] / r["vh"]["length"])
        md.append("| **all** (room_loop, corridor_return) | | %.2f / %.3f | %.2f / %.4f | | %.2f | %.4f |" % tuple(
            sum(g(r) * r["dist"] for r in short) / sum(r["dist"] for r in short) for g in getters))
    md += ["", "Aim (issue 6): ≤ 1 % translation drift, ≤ 0.01 deg/m, ≤ 30 ms per pair. For scale: libviso2 2.44 % "
           "on KITTI at 50 ms, ORB-SLAM2 stereo 1.15 %.", "", "Wall time %.0f s." % (time.time() - t0)]
    open(os.path.join(args.out, "summary.md"), "w").write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
