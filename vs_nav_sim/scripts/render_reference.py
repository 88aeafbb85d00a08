#!/usr/bin/python3
"""Render a goal's reference photograph with the running simulator and write it as a
reference folder: DIR/reference.png and DIR/reference.yaml (the poster's region, the
camera's K and D, the pose it was rendered at, optionally the poster's printed size).

  rosrun vs_nav_sim render_reference.py --pose 5.0,0.0,0.0 --out DIR [--size 0.558,0.735]

A running simulator is needed (roslaunch vs_nav_sim sim.launch world:=...). This is the
simulator's stand-in for taking the photograph at the goal on a robot; vs_nav.launch takes
the folder's image and region (reference_image:=DIR/reference.png region:="[...]").
"""
import argparse
import math
import os
import sys

import rospy
import yaml
from cv_bridge import CvBridge
from geometry_msgs.msg import Pose2D
from vs_nav_msgs.srv import RenderCamera


def numbers(text, n, what):
    try:
        v = [float(x) for x in text.split(",")]
    except ValueError:
        sys.exit("render_reference: %s must be %d comma-separated numbers, got %r" % (what, n, text))
    if len(v) != n or not all(math.isfinite(x) for x in v):
        sys.exit("render_reference: %s must be %d finite numbers, got %r" % (what, n, text))
    return v


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pose", required=True, help="x,y,yaw: the goal pose in map (m, m, rad)")
    ap.add_argument("--out", required=True, help="folder to write (created if needed)")
    ap.add_argument("--size", default="", help="w,h: the poster's printed size in m (optional)")
    ap.add_argument("--service", default="/simulator/render_camera", help="the simulator's render service")
    ap.add_argument("--timeout", type=float, default=20.0, help="s to wait for the service")
    a = ap.parse_args(rospy.myargv()[1:])
    x, y, yaw = numbers(a.pose, 3, "--pose")
    size = numbers(a.size, 2, "--size") if a.size else None
    if size and not all(s > 0 for s in size):
        sys.exit("render_reference: --size must be positive")
    rospy.init_node("render_reference", anonymous=True)
    try:
        rospy.wait_for_service(a.service, a.timeout)
    except rospy.ROSException:
        sys.exit("render_reference: no service %s after %.0f s (is the simulator running?)" % (a.service, a.timeout))
    r = rospy.ServiceProxy(a.service, RenderCamera)(Pose2D(x=x, y=y, theta=yaw))
    if not r.success:
        sys.exit("render_reference: the simulator refused: %s" % r.message)
    # the largest poster wholly in view (what a user would mark)
    corners = list(r.poster_corners)
    quads = [corners[k:k + 8] for k in range(0, len(corners) - 7, 8)]
    if not quads:
        sys.exit("render_reference: no poster wholly in view from %s" % a.pose)

    def area(q):
        return 0.5 * abs(sum(q[2 * i] * q[2 * ((i + 1) % 4) + 1] - q[2 * ((i + 1) % 4)] * q[2 * i + 1] for i in range(4)))

    region = max(quads, key=area)
    os.makedirs(a.out, exist_ok=True)
    import cv2
    img = CvBridge().imgmsg_to_cv2(r.image, "bgr8")
    png = os.path.join(a.out, "reference.png")
    if not cv2.imwrite(png, img):
        sys.exit("render_reference: could not write %s" % png)
    info = r.camera_info
    doc = {
        "image": "reference.png",
        "region": [round(float(v), 2) for v in region],  # px, TL TR BR BL
        "width": int(info.width), "height": int(info.height),
        "K": [float(v) for v in info.K],
        "D": [float(v) for v in info.D],
        "distortion_model": info.distortion_model or "plumb_bob",
        "frame_id": info.header.frame_id,
        "stamp": info.header.stamp.to_sec(),
        "rendered_at": {"x": x, "y": y, "yaw": yaw},
    }
    if size:
        doc["poster_size"] = size
    with open(os.path.join(a.out, "reference.yaml"), "w") as f:
        f.write("# a goal's reference (vs_nav_sim render_reference.py): the photograph and the poster's region in it\n")
        yaml.safe_dump(doc, f, default_flow_style=None, sort_keys=False)
    print("render_reference: wrote %s (%dx%d), region %s" % (png, info.width, info.height, doc["region"]))


if __name__ == "__main__":
    main()
