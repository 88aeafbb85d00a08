#!/usr/bin/python3
"""Drives the simulated robot along a scripted list of (duration s, v m/s, w rad/s)
segments, then writes one camera frame and a top-down plot of one laser scan with the
world's walls and obstacles, the true path and the wheel-odometry path.

Parameters (private): ~world (world YAML, for the plot), ~out_dir, ~script (list of
[duration, v, w]; default: round the first box of the thesis world), ~snapshot_at (s
into the script when the scan is kept for the plot)."""
import math
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import rospy  # noqa: E402
from geometry_msgs.msg import Twist  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from sensor_msgs.msg import Image, LaserScan  # noqa: E402
from vs_nav_msgs.msg import CollisionEvent  # noqa: E402
from vs_nav_sim.world import Box, WorldError, load_world  # noqa: E402

# round the first box of the thesis world on its left and come back to the axis
DEFAULT_SCRIPT = [[3.0, 0.4, 0.0], [2.0, 0.35, 0.6], [2.0, 0.35, -0.6], [2.5, 0.35, 0.0],
                  [2.0, 0.35, -0.6], [2.0, 0.35, 0.6], [2.0, 0.3, 0.0]]


def yaw(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def rect(c, sx, sy, a):
    ca, sa = math.cos(a), math.sin(a)
    pts = [(-sx / 2, -sy / 2), (sx / 2, -sy / 2), (sx / 2, sy / 2), (-sx / 2, sy / 2), (-sx / 2, -sy / 2)]
    return [(c[0] + ca * x - sa * y, c[1] + sa * x + ca * y) for x, y in pts]


def draw_world(ax, world):
    for w in world.walls:
        a, b = w.start, w.end
        L = math.hypot(b[0] - a[0], b[1] - a[1])
        poly = rect(((a[0] + b[0]) / 2, (a[1] + b[1]) / 2), L, w.thickness, math.atan2(b[1] - a[1], b[0] - a[0]))
        ax.fill(*zip(*poly), color="0.55")
    for o in world.obstacles:
        if isinstance(o, Box):
            poly = rect(o.center, o.size[0], o.size[1], math.radians(o.yaw_deg))
            ax.fill(*zip(*poly), color=o.color, alpha=0.8)
        else:
            ax.add_patch(plt.Circle(o.center, o.radius, color=o.color, alpha=0.8))
    for p in world.posters:
        a = math.radians(p.yaw_deg)
        r = (-math.sin(a) * p.width / 2, math.cos(a) * p.width / 2)
        c = p.center
        ax.plot([c[0] - r[0], c[0] + r[0]], [c[1] - r[1], c[1] + r[1]], color="gold", lw=4, label="poster")


class Driver:
    def __init__(self):
        self.world = load_world(rospy.get_param("~world"))
        self.out_dir = rospy.get_param("~out_dir")
        self.script = rospy.get_param("~script", DEFAULT_SCRIPT)
        self.snapshot_at = float(rospy.get_param("~snapshot_at", 6.0))
        self.laser = [rospy.get_param("/simulator/laser/" + k, d) for k, d in (("x", 0.2), ("y", 0.0), ("yaw", 0.0))]
        os.makedirs(self.out_dir, exist_ok=True)
        self.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=5)
        self.gt = self.odom = self.scan = self.image = None
        self.true_path, self.odom_path, self.collisions = [], [], []
        rospy.Subscriber("/ground_truth/odom", Odometry, self.on_gt)
        rospy.Subscriber("/odom", Odometry, self.on_odom)
        rospy.Subscriber("/scan", LaserScan, self.on_scan)
        rospy.Subscriber("/camera/image_raw", Image, self.on_image, queue_size=1, buff_size=2 ** 22)
        rospy.Subscriber("/simulator/collision", CollisionEvent, lambda m: self.collisions.append(m))

    def on_gt(self, m):
        self.gt = m
        p = m.pose.pose
        self.true_path.append((p.position.x, p.position.y, yaw(p.orientation)))

    def on_odom(self, m):
        self.odom = m
        p = m.pose.pose
        self.odom_path.append((p.position.x, p.position.y))

    def on_scan(self, m):
        self.scan = m

    def on_image(self, m):
        self.image = m

    def wait_for_data(self):
        t_end = rospy.get_time() + 60.0
        while not rospy.is_shutdown() and (self.gt is None or self.scan is None or self.image is None):
            if rospy.get_time() > t_end:
                raise RuntimeError("no data from the simulator")
            rospy.sleep(0.05)

    def run(self):
        self.wait_for_data()
        start = self.true_path[-1]
        kept = None
        rate = rospy.Rate(20)
        t0 = rospy.get_time()
        for duration, v, w in self.script:
            t_seg = rospy.get_time() + duration
            while not rospy.is_shutdown() and rospy.get_time() < t_seg:
                tw = Twist()
                tw.linear.x, tw.angular.z = v, w
                self.cmd.publish(tw)
                if kept is None and rospy.get_time() - t0 >= self.snapshot_at:
                    kept = (self.scan, self.true_path[-1])
                rate.sleep()
        self.cmd.publish(Twist())
        rospy.sleep(1.0)
        if kept is None:
            kept = (self.scan, self.true_path[-1])
        self.save_camera()
        self.save_plot(kept, start)
        end = self.true_path[-1]
        o = self.odom.pose.pose.position
        dist = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(self.true_path, self.true_path[1:]))
        rospy.loginfo("demo: drove %.2f m in %.1f s of sim time; final pose (%.2f, %.2f, %.1f deg); "
                      "wheel odometry off by %.3f m; %d collision(s)", dist, rospy.get_time() - t0, end[0], end[1],
                      math.degrees(end[2]), math.hypot(o.x - (end[0] - start[0]), o.y - (end[1] - start[1])),
                      len(self.collisions))
        rospy.loginfo("demo: wrote %s", ", ".join(sorted(os.listdir(self.out_dir))))

    def save_camera(self):
        m = self.image
        a = np.frombuffer(m.data, dtype=np.uint8).reshape(m.height, m.width, -1)
        if m.encoding == "bgr8":
            a = a[:, :, ::-1]
        plt.imsave(os.path.join(self.out_dir, "camera_frame.png"), np.ascontiguousarray(a))

    def save_plot(self, kept, start):
        scan, (x, y, th) = kept
        world = self.world
        fig, ax = plt.subplots(figsize=(10, 6.5))
        draw_world(ax, world)
        tp = np.array(self.true_path)
        ax.plot(tp[:, 0], tp[:, 1], "b-", lw=1.5, label="true path")
        # odometry is in the odom frame, which starts at the robot's start pose
        op = np.array(self.odom_path)
        c, s = math.cos(start[2]), math.sin(start[2])
        ax.plot(start[0] + c * op[:, 0] - s * op[:, 1], start[1] + s * op[:, 0] + c * op[:, 1], "--",
                color="darkorange", lw=1.2, label="wheel odometry")
        lx = x + math.cos(th) * self.laser[0] - math.sin(th) * self.laser[1]
        ly = y + math.sin(th) * self.laser[0] + math.cos(th) * self.laser[1]
        a = scan.angle_min + np.arange(len(scan.ranges)) * scan.angle_increment + th + self.laser[2]
        r = np.array(scan.ranges)
        ok = np.isfinite(r)
        ax.plot(lx + r[ok] * np.cos(a[ok]), ly + r[ok] * np.sin(a[ok]), "k.", ms=2.5, label="laser scan")
        ax.add_patch(plt.Circle((x, y), world.robot.radius, fill=False, color="r", lw=1.5))
        ax.plot([x, x + 0.4 * math.cos(th)], [y, y + 0.4 * math.sin(th)], "r-", lw=1.5)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m, map)")
        ax.set_ylabel("y (m, map)")
        ax.set_title("%s: one laser scan (%d beams, stamp %.1f s) seen from the red robot" %
                     (world.name, len(scan.ranges), scan.header.stamp.to_sec()))
        handles, labels = ax.get_legend_handles_labels()
        uniq = dict(zip(labels, handles))
        ax.legend(uniq.values(), uniq.keys(), loc="upper left", fontsize=8)
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(self.out_dir, "scan_topdown.png"), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    rospy.init_node("scripted_drive")
    try:
        Driver().run()
    except (rospy.ROSInterruptException, RuntimeError, WorldError) as e:
        rospy.logerr("demo: %s", e)
        raise SystemExit(1)
