#!/usr/bin/python3
"""./vsnav bench vo [--noise GREY] [--out DIR]: stereo visual odometry against the ground truth.

Runs bench_vo (the simulator's core drives 20 m and more in the shipped worlds; the VO on
every stereo pair, one core) and scores its trajectory and the wheel odometry's of the same
runs with evo (PyPI; installed into .build/venv on first use): translational drift = evo's
RPE of the translation over 1 m steps, in % of the metre; rotational drift = RPE of the
rotation angle over 1 m steps, deg/m; both the mean over all steps; and KITTI-style over
every segment of 2, 5, 10 and 20 m (its error over its length). Also the end-point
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
    for L in (2.0, 5.0, 10.0, 20.0):
        if L > 0.8 * ref.path_length:
            continue
        for rel, acc in ((metrics.PoseRelation.translation_part, seg_t), (metrics.PoseRelation.rotation_angle_deg, seg_r)):
            m = metrics.RPE(rel, delta=L, delta_unit=metrics.Unit.meters, all_pairs=True)
            m.process_data((ref, est))
            acc.append(m.get_statistic(metrics.StatisticsType.mean) / L)
    r["seg_t"] = float(np.mean(seg_t))
    r["seg_r"] = float(np.mean(seg_r))
    r["length"] = float(ref.path_length)
    out[name] = r
print(json.dumps(out))
'''


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "vo"))
    ap.add_argument("--noise", type=float, default=1.0, help="stereo pixel noise, grey levels (default 1)")
    ap.add_argument("--runs", default="", help="comma-separated run names (default: all)")
    ap.add_argument("extra", nargs="*", help="bench_vo options after --, e.g. -- --quality 0.01")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    py = evo_python()
    exe = os.path.join(ROOT, ".build", "devel", "lib", "vs_nav_perception", "bench_vo")
    cmd = [exe, args.out, "--noise", str(args.noise)] + (["--runs", args.runs] if args.runs else []) + args.extra
    t0 = time.time()
    lines = subprocess.check_output(cmd, text=True).strip().splitlines()
    rows = []
    import json
    for line in lines:
        f = line.split()
        name, world, dist, pairs, keys, untrusted = f[0], f[1], float(f[2]), int(f[4]), int(f[6]), int(f[8])
        ms_med, ms_p95, ms_max = float(f[12]), float(f[14]), float(f[16])
        base = os.path.join(args.out, name)
        res = json.loads(subprocess.check_output(
            [py, "-c", SCORE, base + "_gt.tum", base + "_vo.tum", base + "_vo_bridged.tum", base + "_wheel.tum"],
            text=True))
        vo, vb, wh = res[base + "_vo.tum"], res[base + "_vo_bridged.tum"], res[base + "_wheel.tum"]
        rows.append(dict(name=name, world=world, dist=dist, pairs=pairs, keys=keys, untrusted=untrusted,
                         vo_t=100 * vo["t"], vo_r=vo["r"], vo_end=100 * vo["end"] / vo["length"],
                         vb_t=100 * vb["t"], vb_r=vb["r"], vb_end=100 * vb["end"] / vb["length"],
                         wh_t=100 * wh["t"], wh_r=wh["r"], wh_end=100 * wh["end"] / wh["length"],
                         vo_st=100 * vo["seg_t"], vo_sr=vo["seg_r"], vb_st=100 * vb["seg_t"], vb_sr=vb["seg_r"],
                         wh_st=100 * wh["seg_t"], wh_sr=wh["seg_r"], vo_er=vo["end_r"] / vo["length"],
                         vb_er=vb["end_r"] / vb["length"], wh_er=wh["end_r"] / wh["length"],
                         ms_med=ms_med, ms_p95=ms_p95, ms_max=ms_max))
    md = ["# Stereo visual odometry", "",
          "`./vsnav bench vo` (%s): the simulator's stereo pair (640×480, 15 Hz, b = 0.12 m, pixel noise %.1f grey "
          "levels) on runs in the shipped worlds; drift is evo's RPE over 1 m steps (mean), end = end-point error in %% "
          "of the distance (distance-weighted over the runs in the last row). VO: the last velocity held over untrusted "
          "pairs for hold_time, then standstill; VO+wheel: the wheel odometry's increments bridge them (the nodelet's "
          "~bridge_odom_topic). ms per pair on one core (cv::setNumThreads(1))." % (time.strftime("%Y-%m-%d"), args.noise),
          "",
          "| run | world | m | pairs | keys | untrusted | VO drift % | VO deg/m | VO end % | VO+wheel drift % "
          "| VO+wheel deg/m | VO+wheel end % | wheel drift % | wheel deg/m | wheel end % | ms median | ms p95 |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append("| %(name)s | %(world)s | %(dist).1f | %(pairs)d | %(keys)d | %(untrusted)d | %(vo_t).2f | %(vo_r).3f | "
                  "%(vo_end).2f | %(vb_t).2f | %(vb_r).3f | %(vb_end).2f | %(wh_t).2f | %(wh_r).3f | %(wh_end).2f | "
                  "%(ms_med).1f | %(ms_p95).1f |" % r)
    if rows:
        md.append("| **all** | | %.1f | %d | %d | %d | %.2f | %.3f | %.2f | %.2f | %.3f | %.2f | %.2f | %.3f | %.2f | %.1f "
                  "| %.1f |" % (
            sum(r["dist"] for r in rows), sum(r["pairs"] for r in rows), sum(r["keys"] for r in rows),
            sum(r["untrusted"] for r in rows),
            *(sum(r[k] * r["dist"] for r in rows) / sum(r["dist"] for r in rows)
              for k in ("vo_t", "vo_r", "vo_end", "vb_t", "vb_r", "vb_end", "wh_t", "wh_r", "wh_end")),
            statistics.median(r["ms_med"] for r in rows), max(r["ms_p95"] for r in rows)))
    md += ["", "Over segments (KITTI-style, as the libviso2 / ORB-SLAM2 figures are: every segment of 2, 5, 10 and "
           "20 m that fits the run, its end error over its length, the mean over segments and lengths; and the heading "
           "error at the run's end over its length):", "",
           "| run | VO % | VO deg/m | VO+wheel % | VO+wheel deg/m | wheel % | wheel deg/m | end heading error, deg/m: VO "
           "| VO+wheel | wheel |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append("| %(name)s | %(vo_st).2f | %(vo_sr).4f | %(vb_st).2f | %(vb_sr).4f | %(wh_st).2f | %(wh_sr).4f | "
                  "%(vo_er).4f | %(vb_er).4f | %(wh_er).4f |" % r)
    if rows:
        md.append("| **all** | %.2f | %.4f | %.2f | %.4f | %.2f | %.4f | %.4f | %.4f | %.4f |" % tuple(
            sum(r[k] * r["dist"] for r in rows) / sum(r["dist"] for r in rows)
            for k in ("vo_st", "vo_sr", "vb_st", "vb_sr", "wh_st", "wh_sr", "vo_er", "vb_er", "wh_er")))
    md += ["", "Aim (issue 6): ≤ 1 % translation drift, ≤ 0.01 deg/m, ≤ 30 ms per pair. For scale: libviso2 2.44 % "
           "on KITTI at 50 ms, ORB-SLAM2 stereo 1.15 %.", "", "Wall time %.0f s." % (time.time() - t0)]
    open(os.path.join(args.out, "summary.md"), "w").write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
