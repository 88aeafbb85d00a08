#!/usr/bin/python3
"""Watches one navigation run in the simulator and scores it against the ground truth.

    rosrun vs_nav_sim nav_monitor.py --world W.yaml --goal X Y YAW_DEG [--timeout S]
        [--out run.json] [--snapshots DIR] [--fault SENSOR@SECONDS ...]

Subscribes to what the navigator, the tracker, the detector and the laser pipeline publish
and to the simulator's ground truth (only this scorer and the tests may), and ends when the
navigator reports GOAL_REACHED or FAILED, or after --timeout s of sim time. Writes a JSON
document: the metrics of the scenario benchmark (vs_nav_sim/README.md, "Scenario
benchmark"), the timeline of events, the true and estimated paths coloured by behaviour,
the obstacle splines at key moments (in map, placed by the true pose of their scan) and,
with --snapshots, the tracker's overlay (tracked corners green, estimated orange) at the
key moments. --fault camera@20 silences the camera 20 s into the run (fault tests).
Exit status 0 when the run succeeded (GOAL_REACHED within 10 cm and 5 deg by the truth,
no collision), 1 otherwise.
"""
import argparse
import json
import math
import os
import sys
import threading

import rospy
import yaml
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image
from vs_nav_msgs.msg import CollisionEvent, Detection, NavigatorState, ObstacleArray, Target
from vs_nav_msgs.srv import SetSensorEnabled

SUCCESS_POSITION = 0.10  # m
SUCCESS_HEADING = 5.0    # deg
TRACKING, ESTIMATED = 0, 1
# the simulator's forward camera (config/simulator.yaml): K, size, mounting
CAMERA = {"fx": 554.0, "fy": 554.0, "cx": 319.5, "cy": 239.5, "width": 640, "height": 480, "z": 0.9}


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def wrap(a):
    return math.remainder(a, 2 * math.pi)


# ---- the world's true geometry (for the clearance) ------------------------------------
def load_geometry(world_file):
    """Rectangles (cx, cy, half_x, half_y, yaw) and circles (cx, cy, r) of every wall and
    obstacle, and the robot's radius."""
    w = yaml.safe_load(open(world_file))
    rects, circles = [], []
    for wall in w.get("walls", []) or []:
        (x0, y0), (x1, y1) = wall["from"], wall["to"]
        length = math.hypot(x1 - x0, y1 - y0)
        rects.append(((x0 + x1) / 2, (y0 + y1) / 2, length / 2, wall.get("thickness", 0.1) / 2,
                      math.atan2(y1 - y0, x1 - x0), "wall"))
    for i, o in enumerate(w.get("obstacles", []) or []):
        if o["type"] == "box":
            rects.append((o["center"][0], o["center"][1], o["size"][0] / 2, o["size"][1] / 2,
                          math.radians(o.get("yaw_deg", 0.0)), "obstacle[%d]" % i))
        else:
            circles.append((o["center"][0], o["center"][1], o["radius"], "obstacle[%d]" % i))
    radius = (w.get("robot") or {}).get("radius", 0.25)
    return w, rects, circles, radius


def poster_corners(p):
    """A world poster's corners TL, TR, BR, BL (as a camera facing it sees them), map."""
    viewer = math.radians(p["yaw_deg"]) + math.pi
    rx, ry = math.sin(viewer), -math.cos(viewer)  # the viewer's right
    (cx, cy, cz), hw, hh = p["center"], p["width"] / 2, p["height"] / 2
    return [(cx - hw * rx, cy - hw * ry, cz + hh), (cx + hw * rx, cy + hw * ry, cz + hh),
            (cx + hw * rx, cy + hw * ry, cz - hh), (cx - hw * rx, cy - hw * ry, cz - hh)]


def project(pose, point, camera=CAMERA):
    """Pixel of a map point in the forward camera of a robot at pose (x, y, yaw rad); None behind."""
    x, y, th = pose
    dx, dy, dz = point[0] - x, point[1] - y, point[2] - camera["z"]
    fwd = dx * math.cos(th) + dy * math.sin(th)
    left = -dx * math.sin(th) + dy * math.cos(th)
    if fwd <= 0.05:
        return None
    return (camera["cx"] - camera["fx"] * left / fwd, camera["cy"] - camera["fy"] * dz / fwd)


def poster_in_view(world, pose, camera=CAMERA):
    """The world's poster wholly in the forward camera's view from pose with the largest
    image (occlusion not considered), as (index, poster, area px²), or None: the one the
    detector takes as the goal's when no region is given."""
    best = None
    for i, p in enumerate(world.get("posters", []) or []):
        px = [project(pose, c, camera) for c in poster_corners(p)]
        if any(q is None or not (0 <= q[0] <= camera["width"] - 1 and 0 <= q[1] <= camera["height"] - 1) for q in px):
            continue
        area = 0.5 * abs(sum(px[k][0] * px[(k + 1) % 4][1] - px[(k + 1) % 4][0] * px[k][1] for k in range(4)))
        if best is None or area > best[2]:
            best = (i, p, area)
    return best


def poster_findable(world, pose, camera=CAMERA):
    """Some heading from pose's position shows a world poster wholly (occlusion not considered)."""
    for p in world.get("posters", []) or []:
        bearing = math.atan2(p["center"][1] - pose[1], p["center"][0] - pose[0])
        if poster_in_view({"posters": [p]}, (pose[0], pose[1], bearing), camera):
            return True
    return False


def distance_to_geometry(x, y, rects, circles, obstacles_only=False):
    best = float("inf")
    for cx, cy, hx, hy, yaw, name in rects:
        if obstacles_only and name == "wall":
            continue
        c, s = math.cos(yaw), math.sin(yaw)
        lx, ly = c * (x - cx) + s * (y - cy), -s * (x - cx) + c * (y - cy)
        dx, dy = max(abs(lx) - hx, 0.0), max(abs(ly) - hy, 0.0)
        if abs(lx) <= hx and abs(ly) <= hy:
            d = -min(hx - abs(lx), hy - abs(ly))
        else:
            d = math.hypot(dx, dy)
        best = min(best, d)
    for cx, cy, r, _ in circles:
        best = min(best, math.hypot(x - cx, y - cy) - r)
    return best


class Monitor:
    def __init__(self, world_file, goal, timeout, d0=0.5, snapshots=None, faults=()):
        self.world, self.rects, self.circles, self.radius = load_geometry(world_file)
        self.goal = goal  # x, y, yaw (rad)
        self.timeout = timeout
        self.d0 = d0
        self.snap_dir = snapshots
        self.faults = list(faults)  # (sensor, t)
        self.lock = threading.Lock()
        self.gt = []          # (t, x, y, yaw)
        self.est = []         # (t, x, y, yaw) odom pose placed at the start pose in map
        self.states = []      # (t, behaviour, v, w, lambda, latency)
        self.events = []      # (t, kind, text)
        self.collisions = []
        self.splines = []     # (t, label, [[x, y], ...] per obstacle) in map
        self.snapshots = []   # (t, label, file)
        self.detections_found = 0
        self.re_detections = 0
        self.redetected_this_loss = False
        self.last_state = None
        self.last_target_status = None
        self.target_losses = 0
        self.recoveries = 0
        self.lost_since = None
        self.estimates = {}         # stamp -> corners of the recent ESTIMATED messages
        self.detections_untracked = []  # (t, ms) of every detection made while the poster was not tracked
        self.size_source = None
        self.poster_size = None
        self.untracked_time = 0.0   # s of target messages not TRACKING (after the first detection)
        self.last_detection_t = None
        self.max_detection_gap = 0.0  # s: the longest wait for a detection while the navigator asked for one
        self.last_target_t = None
        self.recovery_errors = []   # px: the estimate's corners against a re-detection's on the same frame
        self.start = None     # the world's start pose (map), odometry starts there at zero
        rs = (self.world.get("robot") or {}).get("start", [0, 0, 0])
        self.start = (rs[0], rs[1], math.radians(rs[2]))
        self.pending_spline = None
        self.pending_snapshot = None
        self.last_overlay = None
        self.t0 = None
        self.done_at = None
        self.trace = []       # lines: the navigator's state when it changes, else every 0.5 s
        self.trace_key = None
        self.trace_t = -1e9

    # ---- callbacks -----------------------------------------------------------------
    def on_gt(self, m):
        p = m.pose.pose
        with self.lock:
            self.gt.append((m.header.stamp.to_sec(), p.position.x, p.position.y, yaw_of(p.orientation)))

    def on_odom(self, m):
        p = m.pose.pose
        sx, sy, sth = self.start
        x, y, th = p.position.x, p.position.y, yaw_of(p.orientation)
        c, s = math.cos(sth), math.sin(sth)
        with self.lock:
            self.est.append((m.header.stamp.to_sec(), sx + c * x - s * y, sy + s * x + c * y, wrap(sth + th)))

    def on_collision(self, m):
        with self.lock:
            self.collisions.append(m.object)
            self.event(m.header.stamp.to_sec(), "collision", "collision with %s" % m.object)

    def on_detection(self, m):
        # the first detection, and the first one after each loss (a re-detection); the
        # detections the tracker asks for while it still tracks are not events
        with self.lock:
            self.last_detection_t = m.header.stamp.to_sec()
            # after the first detection, as untracked_time
            if self.last_target_status != TRACKING and self.detections_found:
                self.detections_untracked.append((m.header.stamp.to_sec(), m.ms_total))
        if not m.found:
            return
        with self.lock:
            t = m.header.stamp.to_sec()
            first = self.detections_found == 0
            again = self.lost_since is not None and t > self.lost_since + 0.05 and not self.redetected_this_loss
            if self.lost_since is not None:
                # how well the motion-based estimate predicted the poster: its corners against
                # the detection's on the same frame (the first detection of each loss)
                e = self.estimates.get(m.header.stamp.to_nsec())
                if e is not None and not self.redetected_this_loss:
                    c = list(m.corners)
                    self.recovery_errors.append(sum(math.hypot(e[2 * i] - c[2 * i], e[2 * i + 1] - c[2 * i + 1])
                                                    for i in range(4)) / 4)
            if not (first or again):
                return
            if first:
                self.detections_found = 1
            else:
                self.re_detections += 1
                self.redetected_this_loss = True
            kind = "detected" if first else "re-detected"
            self.event(t, kind, "poster %s (%d inliers of %d matches, %.0f ms)" % (kind, m.inliers, m.matches,
                                                                                   m.ms_total))
            self.key_moment(t, kind)

    def on_target(self, m):
        with self.lock:
            t = m.header.stamp.to_sec()
            prev = self.last_target_status
            self.last_target_status = m.status
            if prev is not None and prev != TRACKING and self.detections_found and self.done_at is None:
                self.untracked_time += max(0.0, t - self.last_target_t)
            self.last_target_t = t
            source = getattr(m, "size_source", "")
            if source and source != self.size_source and (source != "unknown" or self.size_source is not None):
                w, h = list(getattr(m, "poster_size", (0, 0)))
                self.event(t, "poster size", "poster size %s%s" % (source, ": %.2f x %.2f m" % (w, h) if w > 0 else ""))
                self.size_source = source
            if source:
                self.poster_size = list(m.poster_size)
            if m.status == ESTIMATED:
                self.estimates[m.header.stamp.to_nsec()] = list(m.corners)
                if len(self.estimates) > 200:
                    self.estimates.pop(next(iter(self.estimates)))  # the oldest (insertion order)
            if self.done_at is not None or prev is None or prev == m.status:
                return
            if prev == TRACKING:
                self.target_losses += 1
                self.lost_since = t
                self.redetected_this_loss = False
                self.event(t, "poster lost", "poster lost (%s)%s" % (
                    m.reason or "not tracked", ", estimated from the motion" if m.status == ESTIMATED else ""))
                self.key_moment(t, "poster lost")
            elif m.status == TRACKING and self.lost_since is not None:
                self.recoveries += 1
                self.event(t, "poster re-acquired", "poster re-acquired after %.1f s" % (t - self.lost_since))
                self.lost_since = None
                self.key_moment(t, "re-acquired")

    def on_obstacles(self, m):
        with self.lock:
            if self.pending_spline is None or not self.gt:
                return
            label = self.pending_spline
            self.pending_spline = None
            _, gx, gy, gth = self.gt[-1]
            c, s = math.cos(gth), math.sin(gth)
            curves = []
            for o in m.obstacles:
                pts = [[gx + c * p.x - s * p.y, gy + s * p.x + c * p.y] for p in o.curve]
                if len(pts) >= 2:
                    curves.append(pts)
            self.splines.append((m.header.stamp.to_sec(), label, curves))

    def on_overlay(self, m):
        with self.lock:
            self.last_overlay = m
            if self.pending_snapshot is None:
                return
            label = self.pending_snapshot
            self.pending_snapshot = None
        self.save_snapshot(m, label)

    def on_state(self, m):
        with self.lock:
            t = m.header.stamp.to_sec()
            if self.t0 is None:
                self.t0 = t
            prev = self.last_state
            self.last_state = m
            self.states.append((t, m.behaviour, m.cmd.linear.x, m.cmd.angular.z, getattr(m, "lambda_", 0.0),
                                m.image_latency, m.missing))
            if getattr(m, "request_detection", False) and self.last_detection_t is not None and self.done_at is None:
                self.max_detection_gap = max(self.max_detection_gap, t - self.last_detection_t)
            if m.last_transition and (prev is None or prev.last_transition != m.last_transition):
                self.event(m.last_transition_time or t, "transition", m.last_transition)
                to = m.last_transition.split(" -> ")[1].split(":")[0] if " -> " in m.last_transition else ""
                if to in ("COLLISION_AVOIDANCE", "GOAL_REACHED", "TARGET_REACQUISITION", "FAILED") or (
                        prev is not None and prev.behaviour == "COLLISION_AVOIDANCE"):
                    label = {"COLLISION_AVOIDANCE": "avoidance began", "GOAL_REACHED": "goal reached",
                             "TARGET_REACQUISITION": "reacquisition", "FAILED": "failed"}.get(to, "avoidance ended")
                    self.key_moment(t, label)
            if getattr(m, "model_free", False) and not (prev is not None and getattr(prev, "model_free", False)):
                self.event(t, "model-free", "inside the concave part of the obstacle: model-free steps towards its opening")
            if prev is not None and prev.missing != m.missing and m.missing and t - self.t0 > 2.0:
                self.event(t, "missing", "stopped: missing %s" % m.missing)
            if m.behaviour in ("GOAL_REACHED", "FAILED") and self.done_at is None:
                self.done_at = t
            self.trace_state(t, m)

    def trace_state(self, t, m):
        key = (m.behaviour, m.controller, m.positioning_step, m.missing, m.goal_check, m.emergency_stop)
        if key == self.trace_key and t - self.trace_t < 0.5:
            return
        self.trace_key, self.trace_t = key, t
        g = m.goal_pose
        self.trace.append("%.2f %s %s step %d v %.3f w %.3f goal %s fe %.4f lat %.3f%s%s%s" % (
            t - self.t0, m.behaviour, m.controller, m.positioning_step, m.cmd.linear.x, m.cmd.angular.z,
            "%.3f %.3f %.3f" % (g.x, g.y, g.theta) if m.goal_pose_known else "-", m.feature_error,
            m.image_latency, " missing " + m.missing if m.missing else "", " e-stop" if m.emergency_stop else "",
            " | " + m.goal_check if m.goal_check else ""))

    # ---- helpers (lock held) -------------------------------------------------------
    def event(self, t, kind, text):
        self.events.append((t, kind, text))

    def key_moment(self, t, label):
        self.pending_spline = label
        if self.snap_dir:
            self.pending_snapshot = label

    def save_snapshot(self, m, label):
        try:
            import numpy as np
            import cv2  # noqa: F401 (python3-opencv comes with cv_bridge)
        except ImportError:
            return
        if m.encoding not in ("bgr8", "rgb8", "mono8"):
            return
        ch = 1 if m.encoding == "mono8" else 3
        img = np.frombuffer(m.data, dtype=np.uint8).reshape(m.height, m.width, ch)
        if m.encoding == "rgb8":
            img = img[:, :, ::-1]
        import cv2
        n = len(self.snapshots) + 1
        name = "camera_%02d_%s.png" % (n, label.replace(" ", "_").replace("-", "_"))
        img = np.ascontiguousarray(img)
        cv2.putText(img, "t = %.1f s: %s" % (m.header.stamp.to_sec() - (self.t0 or 0), label), (10, m.height - 14),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.7, (255, 255, 255), 2, cv2.LINE_AA)  # bottom left: the overlay writes top left
        cv2.imwrite(os.path.join(self.snap_dir, name), img)
        with self.lock:
            self.snapshots.append((m.header.stamp.to_sec(), label, name))

    # ---- the run ---------------------------------------------------------------------
    def run(self):
        subs = [rospy.Subscriber("/ground_truth/odom", Odometry, self.on_gt, queue_size=50),
                rospy.Subscriber("/odom", Odometry, self.on_odom, queue_size=50),
                rospy.Subscriber("/simulator/collision", CollisionEvent, self.on_collision, queue_size=10),
                rospy.Subscriber("/navigator/state", NavigatorState, self.on_state, queue_size=50),
                rospy.Subscriber("/target", Target, self.on_target, queue_size=50),
                rospy.Subscriber("/detection", Detection, self.on_detection, queue_size=10),
                rospy.Subscriber("/obstacles", ObstacleArray, self.on_obstacles, queue_size=2)]
        if self.snap_dir:
            os.makedirs(self.snap_dir, exist_ok=True)
            subs.append(rospy.Subscriber("/target/overlay", Image, self.on_overlay, queue_size=2, buff_size=2 ** 24))
        self.subscribers = subs
        try:
            rospy.set_param("/nav_monitor_ready", True)  # the runner starts the nodes after this
        except Exception:  # noqa: BLE001 (no master: the loop below ends at shutdown)
            pass
        try:
            while not rospy.is_shutdown() and rospy.Time.now().to_sec() == 0.0:
                rospy.sleep(0.05)
        except rospy.ROSInterruptException:
            pass
        begin = rospy.Time.now().to_sec()
        faults = sorted(self.faults, key=lambda f: f[1])
        while not rospy.is_shutdown():
            now = rospy.Time.now().to_sec()
            while faults and now - begin >= faults[0][1]:
                sensor, at = faults.pop(0)
                try:
                    rospy.wait_for_service("/simulator/set_sensor_enabled", 5.0)
                    r = rospy.ServiceProxy("/simulator/set_sensor_enabled", SetSensorEnabled)(sensor, False)
                    with self.lock:
                        self.event(now, "fault" if r.success else "fault refused",
                                   "fault injected: %s silent (%s)" % (sensor, r.message))
                except (rospy.ROSException, rospy.ServiceException) as e:
                    with self.lock:
                        self.event(now, "fault refused", "fault injection failed: %s" % e)
            if self.done_at is not None or now - begin > self.timeout:
                break
            try:
                rospy.sleep(0.1)
            except rospy.ROSInterruptException:
                break
        try:
            rospy.sleep(1.0)  # the final state, still stopped
        except rospy.ROSInterruptException:
            pass
        for sub in self.subscribers:
            sub.unregister()
        return self.result(begin)

    def result(self, begin):
        with self.lock:  # the callbacks are unregistered; copies all the same
            gt = list(self.gt)
            states = list(self.states)
            last = self.last_state
            self.collisions = list(self.collisions)
            self.events = list(self.events)
            self.est = list(self.est)
            self.splines = list(self.splines)
            self.snapshots = list(self.snapshots)
        r = {"world": self.world.get("name"), "goal": [self.goal[0], self.goal[1], math.degrees(self.goal[2])]}
        behaviour = last.behaviour if last else "NO_NAVIGATOR"
        r["behaviour"] = behaviour
        r["failure"] = last.failure if last else "the navigator never published its state"
        r["timeout"] = self.done_at is None and last is not None  # a navigator that never ran is not a timeout
        r["collision"] = len(self.collisions) > 0
        r["collisions"] = self.collisions
        if gt:
            _, x, y, th = gt[-1]
            r["final_position_error"] = math.hypot(x - self.goal[0], y - self.goal[1])
            r["final_heading_error_deg"] = abs(math.degrees(wrap(th - self.goal[2])))
        else:
            r["final_position_error"] = r["final_heading_error_deg"] = float("nan")
        r["success"] = (behaviour == "GOAL_REACHED" and not r["collision"] and
                        r["final_position_error"] <= SUCCESS_POSITION and
                        r["final_heading_error_deg"] <= SUCCESS_HEADING)
        # a "reached" the truth contradicts: worse than a failure (nothing downstream can tell)
        r["false_success"] = behaviour == "GOAL_REACHED" and not r["success"]
        # a search that gave up while a poster could be seen from where the robot stood
        r["not_found_but_visible"] = bool(
            behaviour == "FAILED" and "not found" in (r["failure"] or "") and gt and
            poster_findable(self.world, gt[-1][1:4]))
        r["size_source"] = self.size_source
        r["poster_size_final"] = self.poster_size
        lost = [d for d in self.detections_untracked if d[0] <= (self.done_at or float("inf"))]
        r["detections_untracked"] = len(lost)
        r["untracked_time"] = self.untracked_time
        r["max_detection_gap_s"] = self.max_detection_gap
        ms = sorted(d[1] for d in lost)
        r["detection_ms_median"] = ms[len(ms) // 2] if ms else float("nan")
        # clearance to the true geometry, the disc's (centre distance - radius)
        clear, within, path = float("inf"), 0, 0.0
        end = self.done_at if self.done_at is not None else float("inf")
        run_gt = [g for g in gt if g[0] <= end]
        for i, (t, x, y, _) in enumerate(run_gt):
            d = distance_to_geometry(x, y, self.rects, self.circles)
            clear = min(clear, d - self.radius)
            if distance_to_geometry(x, y, self.rects, self.circles, obstacles_only=True) < self.d0:
                within += 1
            if i:
                path += math.hypot(x - run_gt[i - 1][1], y - run_gt[i - 1][2])
        r["min_clearance"] = clear if run_gt else float("nan")
        r["time_within_d0_pct"] = 100.0 * within / len(run_gt) if run_gt else float("nan")
        r["path_length"] = path
        r["time"] = (self.done_at if self.done_at is not None else (states[-1][0] if states else begin)) - begin
        run_states = [s for s in states if s[0] <= end]
        ws = [s[3] for s in run_states]
        r["mean_abs_dw"] = sum(abs(b - a) for a, b in zip(ws, ws[1:])) / max(1, len(ws) - 1)
        signs, last_sign = 0, 0
        for w in ws:
            sgn = 1 if w > 0.02 else (-1 if w < -0.02 else 0)
            if sgn and last_sign and sgn != last_sign:
                signs += 1
            if sgn:
                last_sign = sgn
        r["w_sign_changes"] = signs
        lam = [s[4] for s in run_states]
        r["lambda_switches"] = sum(1 for a, b in zip(lam, lam[1:]) if (a < 0.5) != (b < 0.5))
        lat = sorted(s[5] for s in run_states if s[5] >= 0)
        r["image_latency_median_ms"] = 1000 * lat[len(lat) // 2] if lat else float("nan")
        r["image_latency_p95_ms"] = 1000 * lat[int(0.95 * (len(lat) - 1))] if lat else float("nan")
        r["target_losses"] = self.target_losses
        r["recoveries"] = self.recoveries
        r["re_detections"] = self.re_detections
        r["estimated_losses"] = sum(1 for _, k, x in self.events if k == "poster lost" and "estimated from the motion" in x)
        errs = sorted(self.recovery_errors)
        r["recovery_errors_px"] = [round(e, 2) for e in self.recovery_errors]
        r["recovery_error_median_px"] = errs[len(errs) // 2] if errs else float("nan")
        r["events"] = [{"t": round(t - begin, 2), "kind": k, "text": x} for t, k, x in sorted(self.events)]
        r["stop_after_fault_s"] = self.stop_after_fault(begin, gt)
        # paths, thinned to 10 Hz, with the behaviour
        def behaviour_at(t):
            b = "OBJECT_RECOGNITION"
            for s in states:
                if s[0] > t:
                    break
                b = s[1]
            return b
        def thin(samples):
            out, last_t = [], -1e9
            for s in samples:
                if s[0] - last_t >= 0.1:
                    out.append([round(s[0] - begin, 2), round(s[1], 4), round(s[2], 4), round(s[3], 4)])
                    last_t = s[0]
            return out
        r["gt_path"] = [p + [behaviour_at(p[0] + begin)] for p in thin(gt)]
        r["est_path"] = thin(self.est)
        r["splines"] = [{"t": round(t - begin, 2), "label": l, "curves": c} for t, l, c in self.splines]
        r["snapshots"] = [{"t": round(t - begin, 2), "label": l, "file": f} for t, l, f in self.snapshots]
        return r

    def stop_after_fault(self, begin, gt):
        """s from the first injected fault until the robot's true speed stayed below 1 cm/s."""
        faults = [e for e in self.events if e[1] == "fault"]
        if not faults:
            return None
        tf = faults[0][0]
        after = [g for g in gt if g[0] >= tf]
        # the last sample that still moved faster than 1 cm/s, scanning back from the end
        for i in range(len(after) - 1, 0, -1):
            a, b = after[i - 1], after[i]
            if math.hypot(b[1] - a[1], b[2] - a[2]) / max(1e-6, b[0] - a[0]) > 0.01:
                return round(b[0] - tf, 3) if i < len(after) - 1 else None
        return 0.0 if after else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--world", required=True)
    ap.add_argument("--goal", nargs=3, type=float, required=True, metavar=("X", "Y", "YAW_DEG"))
    ap.add_argument("--timeout", type=float, default=180.0, help="s of sim time")
    ap.add_argument("--d0", type=float, default=0.5, help="m, the envelope distance (time within d0)")
    ap.add_argument("--out", help="JSON result file")
    ap.add_argument("--snapshots", help="directory for camera snapshots at key moments")
    ap.add_argument("--fault", action="append", default=[], help="SENSOR@SECONDS: silence a sensor")
    ap.add_argument("--trace", help="text file: the navigator's state (behaviour, controller, positioning step, "
                    "command, goal pose, feature error, missing inputs) when it changes, else every 0.5 s")
    args = ap.parse_args(rospy.myargv()[1:])
    faults = []
    for f in args.fault:
        sensor, _, at = f.partition("@")
        faults.append((sensor, float(at)))
    # the scorer may start before the launch file sets /use_sim_time: rospy reads it once
    import rosgraph
    rosgraph.Master("/nav_monitor").setParam("/use_sim_time", True)
    rospy.init_node("nav_monitor", anonymous=True, disable_signals=False)
    m = Monitor(args.world, (args.goal[0], args.goal[1], math.radians(args.goal[2])), args.timeout, args.d0,
                args.snapshots, faults)
    r = m.run()
    if args.out:
        with open(args.out, "w") as f:
            json.dump(r, f, indent=1, allow_nan=True)
    if args.trace:
        with open(args.trace, "w") as f:
            f.write("\n".join(m.trace) + "\n")
    print("nav_monitor: %s%s, final error %.3f m %.2f deg, %d collisions, %.1f s" % (
        r["behaviour"], " (timeout)" if r["timeout"] else "", r["final_position_error"],
        r["final_heading_error_deg"], len(r["collisions"]), r["time"]))
    sys.exit(0 if r["success"] else 1)


if __name__ == "__main__":
    main()
