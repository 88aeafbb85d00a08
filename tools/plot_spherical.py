#!/usr/bin/python3
"""Plots of the spherical IBVS cases (thesis Appendix C, Fig. 3.19/3.20, §3.6.4) from the CSV
files of vs_nav_control's spherical_cases: tools/plot_spherical.py CSV_DIR OUT_DIR"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def camera_figure(cases, src, out, title):
    fig, axes = plt.subplots(2, len(cases), figsize=(3.6 * len(cases), 6), squeeze=False)
    for j, (name, label) in enumerate(cases):
        d = read(os.path.join(src, name + ".csv"))
        t = d["t"]
        for i in range(8):
            axes[0][j].plot(t, d["e%d" % i], lw=1, label=("e_theta%d" if i % 2 == 0 else "e_phi%d") % (i // 2 + 1))
        axes[0][j].set_title(label, fontsize=9)
        axes[0][j].set_xlabel("t (s)")
        for k, c in zip(("vx", "vy", "vz", "wx", "wy", "wz"), ("C0", "C1", "C2", "C3", "C4", "C5")):
            axes[1][j].plot(t, d[k], lw=1.2, color=c, ls="-" if k[0] == "v" else "--", label=k)
        axes[1][j].set_xlabel("t (s)")
    axes[0][0].set_ylabel("feature error (rad)")
    axes[1][0].set_ylabel("camera velocity (m/s, rad/s)")
    axes[0][-1].legend(fontsize=6, ncol=2)
    axes[1][-1].legend(fontsize=7, ncol=2)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def robot_figure(src, out):
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.5))
    for name in ("constant_v", "error_scaling", "velocity_scaling", "switching"):
        d = read(os.path.join(src, "robot_%s.csv" % name))
        a.plot(d["x"], d["y"], lw=1.5, label=name)
        b.semilogy(d["t"], [max(e, 1e-5) for e in d["e_norm"]], lw=1.5, label=name)
    a.plot(0, 0, "*", ms=14, color="g", label="goal")
    a.plot(1.44, 0, "s", ms=8, color="purple", label="virtual points' plane")
    a.set_aspect("equal")
    a.set_xlabel("x (m, goal frame)")
    a.set_ylabel("y (m)")
    a.legend(fontsize=8)
    a.set_title("§3.6.4: robot paths from (-2, 0.6, 11 deg)")
    b.set_xlabel("t (s)")
    b.set_ylabel("|e| (rad)")
    b.legend(fontsize=8)
    b.set_title("feature error")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    src, dst = sys.argv[1], sys.argv[2]
    os.makedirs(dst, exist_ok=True)
    camera_figure([("C1_z_translation", "C.1 z translation"), ("C2_z_rotation", "C.2 z rotation (pi)"),
                   ("C3_z_both", "C.3 z both")], src, os.path.join(dst, "sibvs_appendix_c_z.png"),
                  "Appendix C: z-axis cases (conventional frame): decoupled exponential decrease")
    camera_figure([("C4_x_translation", "C.4 x translation"), ("C5_x_rotation", "C.5 x rotation (pi/2)"),
                   ("C7_x_both", "C.7 x both")], src, os.path.join(dst, "sibvs_appendix_c_x.png"),
                  "Appendix C: x-axis cases (conventional frame): coupled velocities")
    camera_figure([("F19_conventional", "Fig. 3.19 conventional frame"), ("F20_modified", "Fig. 3.20 modified frame")],
                  src, os.path.join(dst, "sibvs_frames.png"), "Conventional vs modified spherical frame")
    robot_figure(src, os.path.join(dst, "sibvs_robot.png"))
    print("wrote %s/sibvs_{appendix_c_z,appendix_c_x,frames,robot}.png" % dst)
