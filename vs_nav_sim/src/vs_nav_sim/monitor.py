"""Watches one navigation run in the simulator, for scripts/nav_monitor.py and the scenario
rostests (test_scenario.py): subscribes to what the navigator, the tracker, the detector and
the laser pipeline publish and to the ground truth (only this scorer and the tests may),
injects the faults, records a RunRecord and scores it (scoring.score) when the navigator is
done or the time is up. A route run (`route`: a scenario's waypoints) also records the
navigator's current waypoint (NavigatorState.route_waypoint) each time it changes — the
hand-overs, which scoring.score_route checks against the truth at their stamps — and the
NavigateRoute action's result (navigate_route/result); it is done at FAILED, at GOAL_REACHED
on the last waypoint (an intermediate stop waypoint's GOAL_REACHED is a hand-over), or when
the action's result comes. A FAILED before the route began (route_waypoint -1 and none of its
waypoints seen yet) is the end of a goal before it, which an idle navigator keeps repeating:
not this run's end (a monitor started on a running system, as the soak's laps are)."""
import math
import os
import signal
import threading
import xmlrpc.client

import rosgraph
import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image
from vs_nav_msgs.msg import CollisionEvent, Detection, NavigateRouteActionResult, NavigatorState, ObstacleArray, Target
from vs_nav_msgs.srv import InjectFault

from vs_nav_sim import scoring
from vs_nav_sim.geometry import wrap
from vs_nav_sim.scenario import is_process_fault
from vs_nav_sim.world import load_world

TRACKING, ESTIMATED = Target.TRACKING, Target.ESTIMATED
# behaviours entered that are key moments (a spline, a snapshot), by their label
KEY_BEHAVIOURS = {"COLLISION_AVOIDANCE": "avoidance began", "GOAL_REACHED": "goal reached",
                  "TARGET_REACQUISITION": "reacquisition", "FAILED": "failed"}


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class Monitor:
    def __init__(self, world_file, goal, timeout, d0=0.5, snapshots=None, faults=(), route=None,
                 expect_stop_within=None):
        self.world = load_world(world_file)
        self.goal = goal  # x, y, yaw (rad)
        self.route = list(route or [])  # [{pose: [x, y, yaw_deg], mode, switch_distance}]; []: a single goal
        self.last_target_goal = None  # the goal_id of the last target (a new one: a hand-over, no loss)
        self.detected_goals = set()  # route: the goal_ids of the detections found (a waypoint's poster each)
        self.timeout = timeout
        self.d0 = d0
        self.snap_dir = snapshots
        self.faults = list(faults)  # (sensor, t)
        self.expect_stop_within = expect_stop_within  # s, or None (scoring.score)
        self.fault_at = None  # sim time of the first fault injected
        self.lock = threading.Lock()
        self.record = scoring.RunRecord()
        self.detections_found = 0
        self.redetected_this_loss = False
        self.last_state = None  # the navigator's last NavigatorState
        self.last_target_status = None
        self.lost_since = None
        self.estimates = {}  # stamp -> corners of the recent ESTIMATED messages
        self.last_detection_t = None
        self.last_target_t = None
        rs = self.world.robot.start  # odometry starts there at zero
        self.start = (rs[0], rs[1], math.radians(rs[2]))
        self.pending_spline = None
        self.pending_snapshot = None
        self.last_overlay = None
        self.t0 = None
        self.trace = []  # lines: the navigator's state when it changes, else every 0.5 s
        self.trace_key = None
        self.trace_t = -1e9

    # ---- callbacks -----------------------------------------------------------------
    def on_gt(self, m):
        p = m.pose.pose
        with self.lock:
            self.record.gt.append((m.header.stamp.to_sec(), p.position.x, p.position.y, yaw_of(p.orientation)))

    def on_odom(self, m):
        p = m.pose.pose
        sx, sy, sth = self.start
        x, y, th = p.position.x, p.position.y, yaw_of(p.orientation)
        c, s = math.cos(sth), math.sin(sth)
        with self.lock:
            self.record.est.append((m.header.stamp.to_sec(), sx + c * x - s * y, sy + s * x + c * y, wrap(sth + th)))

    def on_collision(self, m):
        with self.lock:
            self.record.collisions.append(m.object)
            self.event(m.header.stamp.to_sec(), "collision", "collision with %s" % m.object)

    def on_detection(self, m):
        # the first detection, and the first one after each loss (a re-detection); the
        # detections the tracker asks for while it still tracks are not events
        rec = self.record
        with self.lock:
            self.last_detection_t = m.header.stamp.to_sec()
            # after the first detection, as untracked_time
            if self.last_target_status != TRACKING and self.detections_found:
                rec.detections_untracked.append((m.header.stamp.to_sec(), m.ms_total))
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
                    rec.recovery_errors.append(sum(math.hypot(e[2 * i] - c[2 * i], e[2 * i + 1] - c[2 * i + 1])
                                                   for i in range(4)) / 4)
            gid, leg = getattr(m, "goal_id", 0), self.current_waypoint()
            if self.route and gid not in self.detected_goals and not again and rec.done_at is None:
                # a route: the first detection of each waypoint's reference (each its own goal_id)
                self.detected_goals.add(gid)
                if not first and leg >= 0:
                    self.event(t, "detected", "poster of waypoint %d detected (%d inliers of %d matches, %.0f ms)" % (
                        leg, m.inliers, m.matches, m.ms_total))
                    self.key_moment(t, "detected")
                    return
            if not (first or again):
                return
            if first:
                self.detections_found = 1
            else:
                rec.re_detections += 1
                self.redetected_this_loss = True
            kind = "detected" if first else "re-detected"
            self.event(t, kind, "poster %s (%d inliers of %d matches, %.0f ms)" % (kind, m.inliers, m.matches,
                                                                                   m.ms_total))
            self.key_moment(t, kind)

    def on_target(self, m):
        rec = self.record
        with self.lock:
            t = m.header.stamp.to_sec()
            prev = self.last_target_status
            self.last_target_status = m.status
            # a new goal's target (a route's next waypoint: the detector has its reference): the
            # change of status that comes with it is no loss and no recovery, nothing was lost
            gid = getattr(m, "goal_id", 0)
            new_goal = self.last_target_goal is not None and gid != self.last_target_goal
            self.last_target_goal = gid
            if new_goal:
                self.lost_since = None
            if prev is not None and prev != TRACKING and self.detections_found and rec.done_at is None:
                rec.untracked_time += max(0.0, t - self.last_target_t)
            self.last_target_t = t
            source = getattr(m, "size_source", "")
            if source and source != rec.size_source and (source != "unknown" or rec.size_source is not None):
                w, h = list(getattr(m, "poster_size", (0, 0)))
                self.event(t, "poster size", "poster size %s%s" % (source, ": %.2f x %.2f m" % (w, h) if w > 0 else ""))
                rec.size_source = source
            if source:
                rec.poster_size = list(m.poster_size)
            if m.status == ESTIMATED:
                self.estimates[m.header.stamp.to_nsec()] = list(m.corners)
                if len(self.estimates) > 200:
                    self.estimates.pop(next(iter(self.estimates)))  # the oldest (insertion order)
            if rec.done_at is not None or prev is None or prev == m.status or new_goal:
                return
            if prev == TRACKING:
                rec.target_losses += 1
                self.lost_since = t
                self.redetected_this_loss = False
                self.event(t, "poster lost", "poster lost (%s)%s" % (
                    m.reason or "not tracked", ", estimated from the motion" if m.status == ESTIMATED else ""))
                self.key_moment(t, "poster lost")
            elif m.status == TRACKING and self.lost_since is not None:
                rec.recoveries += 1
                self.event(t, "poster re-acquired", "poster re-acquired after %.1f s" % (t - self.lost_since))
                self.lost_since = None
                self.key_moment(t, "re-acquired")

    def on_obstacles(self, m):
        with self.lock:
            if self.pending_spline is None or not self.record.gt:
                return
            label = self.pending_spline
            self.pending_spline = None
            _, gx, gy, gth = self.record.gt[-1]  # placed by the true pose of the scan
            c, s = math.cos(gth), math.sin(gth)
            curves = []
            for o in m.obstacles:
                pts = [[gx + c * p.x - s * p.y, gy + s * p.x + c * p.y] for p in o.curve]
                if len(pts) >= 2:
                    curves.append(pts)
            self.record.splines.append((m.header.stamp.to_sec(), label, curves))

    def on_overlay(self, m):
        with self.lock:
            self.last_overlay = m
            if self.pending_snapshot is None:
                return
            label = self.pending_snapshot
            self.pending_snapshot = None
        self.save_snapshot(m, label)

    def on_state(self, m):
        rec = self.record
        with self.lock:
            t = m.header.stamp.to_sec()
            if self.t0 is None:
                self.t0 = t
            prev = self.last_state
            self.last_state = m
            rec.behaviour, rec.failure = m.behaviour, m.failure
            k = getattr(m, "route_waypoint", -1)
            if self.route and (not rec.route_waypoints or rec.route_waypoints[-1][1] != k) and rec.done_at is None:
                if rec.route_waypoints and 0 <= rec.route_waypoints[-1][1] < k:
                    left = rec.route_waypoints[-1][1]
                    self.event(t, "hand-over", "waypoint %d (%s) left for waypoint %d" % (
                        left, self.route[left]["mode"] if left < len(self.route) else "?", k))
                    self.key_moment(t, "waypoint %d" % left)
                rec.route_waypoints.append((t, k))
            rec.route_size = max(rec.route_size, getattr(m, "route_waypoints", 0))
            rec.states.append((t, m.behaviour, m.cmd.linear.x, m.cmd.angular.z, getattr(m, "lambda_", 0.0),
                               m.image_latency, m.missing))
            if getattr(m, "request_detection", False) and self.last_detection_t is not None and rec.done_at is None:
                rec.max_detection_gap = max(rec.max_detection_gap, t - self.last_detection_t)
            if m.last_transition and (prev is None or prev.last_transition != m.last_transition):
                self.event(m.last_transition_time or t, "transition", m.last_transition)
                to = m.last_transition.split(" -> ")[1].split(":")[0] if " -> " in m.last_transition else ""
                if to in KEY_BEHAVIOURS or (prev is not None and prev.behaviour == "COLLISION_AVOIDANCE"):
                    self.key_moment(t, KEY_BEHAVIOURS.get(to, "avoidance ended"))
            if getattr(m, "model_free", False) and not (prev is not None and getattr(prev, "model_free", False)):
                self.event(t, "model-free", "inside the concave part of the obstacle: model-free steps towards its opening")
            if prev is not None and prev.missing != m.missing and m.missing and t - self.t0 > 2.0:
                self.event(t, "missing", "stopped: missing %s" % m.missing)
            if m.behaviour in ("GOAL_REACHED", "FAILED") and rec.done_at is None and self.route_done(m):
                rec.done_at = t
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
            " | " + m.goal_check if m.goal_check else "") + (
            " wp %d/%d" % (getattr(m, "route_waypoint", -1), getattr(m, "route_waypoints", 0)) if self.route else ""))

    def on_route_result(self, m):
        """The NavigateRoute action's result: kept in the document; the run is done."""
        r = m.result
        with self.lock:
            self.record.route_result = {
                "outcome": {0: "GOAL_REACHED", 1: "FAILED", 2: "PREEMPTED"}.get(r.outcome, str(r.outcome)),
                "reason": r.reason, "reached": r.reached, "failed_waypoint": r.failed_waypoint,
                "reached_at": list(r.reached_at), "leg_duration": list(r.leg_duration), "losses": list(r.losses),
                "searches": list(r.searches), "position_error": r.position_error, "heading_error": r.heading_error,
                "duration": r.duration}
            if self.record.done_at is None and self.last_state is not None:
                self.record.done_at = self.last_state.header.stamp.to_sec()

    # ---- helpers (lock held) -------------------------------------------------------
    def current_waypoint(self):
        """The route's current waypoint as the navigator last said (-1: none)."""
        w = self.record.route_waypoints
        return w[-1][1] if w else -1

    def route_done(self, m):
        """Whether a GOAL_REACHED or FAILED state ends the run: always for a single goal; on a
        route, FAILED once the route has begun (before it, -1 and none of its waypoints seen, it
        is an earlier goal's end that the idle navigator repeats), GOAL_REACHED only on its last
        waypoint (or after it, the navigator back to no route): an intermediate stop waypoint's
        is its hand-over."""
        if not self.route:
            return True
        k = getattr(m, "route_waypoint", -1)
        n = getattr(m, "route_waypoints", 0) or len(self.route)
        began = any(w >= 0 for _, w in self.record.route_waypoints)
        if m.behaviour == "FAILED":
            return k >= 0 or began
        return k >= n - 1 or (k < 0 and began)

    def event(self, t, kind, text):
        self.record.events.append((t, kind, text))

    def key_moment(self, t, label):
        self.pending_spline = label
        if self.snap_dir:
            self.pending_snapshot = label

    def save_snapshot(self, m, label):
        try:
            import numpy as np
            import cv2  # python3-opencv comes with cv_bridge
        except ImportError:
            return
        if m.encoding not in ("bgr8", "rgb8", "mono8"):
            return
        ch = 1 if m.encoding == "mono8" else 3
        img = np.frombuffer(m.data, dtype=np.uint8).reshape(m.height, m.width, ch)
        if m.encoding == "rgb8":
            img = img[:, :, ::-1]
        n = len(self.record.snapshots) + 1
        name = "camera_%02d_%s.png" % (n, label.replace(" ", "_").replace("-", "_"))
        img = np.ascontiguousarray(img)
        cv2.putText(img, "t = %.1f s: %s" % (m.header.stamp.to_sec() - (self.t0 or 0), label), (10, m.height - 14),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.7, (255, 255, 255), 2, cv2.LINE_AA)  # bottom left: the overlay writes top left
        cv2.imwrite(os.path.join(self.snap_dir, name), img)
        with self.lock:
            self.record.snapshots.append((m.header.stamp.to_sec(), label, name))

    # ---- the run ---------------------------------------------------------------------
    def run(self):
        subs = [rospy.Subscriber("/ground_truth/odom", Odometry, self.on_gt, queue_size=50),
                rospy.Subscriber("/odom", Odometry, self.on_odom, queue_size=50),
                rospy.Subscriber("/simulator/collision", CollisionEvent, self.on_collision, queue_size=10),
                rospy.Subscriber("/navigator/state", NavigatorState, self.on_state, queue_size=50),
                rospy.Subscriber("/target", Target, self.on_target, queue_size=50),
                rospy.Subscriber("/detection", Detection, self.on_detection, queue_size=10),
                rospy.Subscriber("/obstacles", ObstacleArray, self.on_obstacles, queue_size=2)]
        if self.route:
            subs.append(rospy.Subscriber("/navigate_route/result", NavigateRouteActionResult, self.on_route_result,
                                         queue_size=2))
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
                self.inject(faults.pop(0)[0], now)
            if self.record.done_at is not None or now - begin > self.timeout:
                break
            if self.expect_stop_within is not None and self.stood_still_since_fault(now, 2.0):
                with self.lock:
                    self.record.done_at = now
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

    def stood_still_since_fault(self, now, hold):
        """Whether a fault happened and the robot's true speed has stayed below STILL for
        `hold` s (its last samples, after the fault)."""
        if self.fault_at is None or now - self.fault_at < hold:
            return False
        with self.lock:
            gt = [g for g in self.record.gt if g[0] >= now - hold]
        if len(gt) < 2 or gt[0][0] < self.fault_at:
            return False
        return all(math.hypot(b[1] - a[1], b[2] - a[2]) / max(1e-6, b[0] - a[0]) < scoring.STILL
                   for a, b in zip(gt, gt[1:]))

    def kill_manager(self, what, now):
        """manager:kill: vs_nav's nodelet manager (the node /vs_nav_manager) killed with
        SIGKILL, as a crash would; the outcome is an event."""
        try:
            uri = rosgraph.Master(rospy.get_name()).lookupNode("/vs_nav_manager")
            code, msg, pid = xmlrpc.client.ServerProxy(uri).getPid(rospy.get_name())
            if code != 1:
                raise RuntimeError(msg)
            os.kill(pid, signal.SIGKILL)
            with self.lock:
                self.event(now, "fault", "fault injected: %s (pid %d, SIGKILL)" % (what, pid))
        except (OSError, RuntimeError, rosgraph.MasterException, xmlrpc.client.Error) as e:
            with self.lock:
                self.event(now, "fault refused", "fault injection failed: %s: %s" % (what, e))

    def inject(self, what, now):
        """Starts a fault (scenario.fault's `what`: "camera", "laser:delay=0.3+5", ...) now,
        through the simulator's service (a process fault: here); the outcome is an event."""
        if self.fault_at is None:
            self.fault_at = now
        if is_process_fault(what):
            return self.kill_manager(what, now)
        try:
            rospy.wait_for_service("/simulator/inject_fault", 5.0)
            r = rospy.ServiceProxy("/simulator/inject_fault", InjectFault)(what)
            with self.lock:
                self.event(now, "fault" if r.success else "fault refused",
                           "fault injected: %s (%s)" % (what, r.message))
        except (rospy.ROSException, rospy.ServiceException) as e:
            with self.lock:
                self.event(now, "fault refused", "fault injection failed: %s" % e)

    def result(self, begin):
        with self.lock:  # the callbacks are unregistered; a copy all the same
            rec = scoring.RunRecord(**{k: list(v) if isinstance(v, list) else v for k, v in vars(self.record).items()})
        return scoring.score(rec, self.world, self.goal, begin, self.d0, route=self.route,
                             expect_stop_within=self.expect_stop_within)
