"""The scoring of a navigation run against the ground truth (vs_nav_sim/README.md, "The
benchmark"): pure functions of what the monitor recorded (a RunRecord) and of a run's result,
no ROS. score() gives the result document nav_monitor.py writes; loop_measures() adds the
behaviour loop's measures nav_bench computes from a result, old results included.

A route run (a scenario's `route:`, issue 21) is scored waypoint by waypoint (score_route):
each waypoint's hand-over is the moment the navigator left it (NavigatorState.route_waypoint
going from k to k+1; for the last, the final GOAL_REACHED), and the true pose at that moment
must be within 10 cm / 5 deg of a stop waypoint, within its switch distance + PASS_SLACK of a
pass waypoint; every waypoint in order, nothing hit."""
import math
from dataclasses import dataclass, field

from vs_nav_sim import geometry

SUCCESS_POSITION = 0.10  # m, by the truth
SUCCESS_HEADING = 5.0    # deg
LIVELOCK_EPISODES = 3    # avoidance episodes of one obstacle in a run beyond which it is flagged
TURNING = 0.02           # rad/s: |w| below this has no sign (w_sign_changes)
STILL = 0.01             # m/s: the robot stands still below this (stop_after_fault)
PASS_SLACK = 0.10        # m: a pass waypoint is reached within its switch distance + this, by the truth
                         # (the navigator hands over on its estimate, which the truth may put a little further)
SWITCH_DEFAULT = 0.6     # m: a pass waypoint's switch distance when it gives 0 (the navigator's RouteParams default)
NAN = float("nan")
INF = float("inf")


@dataclass
class RunRecord:
    """What the monitor saw of one run, times in sim s."""
    gt: list = field(default_factory=list)      # (t, x, y, yaw): the true pose
    est: list = field(default_factory=list)     # (t, x, y, yaw): the wheel odometry placed at the start, map
    states: list = field(default_factory=list)  # (t, behaviour, v, w, lambda, latency, missing): the navigator's
    events: list = field(default_factory=list)  # (t, kind, text) in the order seen
    collisions: list = field(default_factory=list)  # the objects hit
    splines: list = field(default_factory=list)     # (t, label, [[x, y], ...] per obstacle), map
    snapshots: list = field(default_factory=list)   # (t, label, file)
    behaviour: str = None  # the navigator's last behaviour and failure; None: it never said
    failure: str = None
    done_at: float = None  # when it said GOAL_REACHED or FAILED
    size_source: str = None
    poster_size: list = None
    detections_untracked: list = field(default_factory=list)  # (t, ms) of detections while not tracked
    untracked_time: float = 0.0      # s of target messages not TRACKING, after the first detection
    max_detection_gap: float = 0.0   # s: the longest wait for a detection the navigator asked for
    target_losses: int = 0
    recoveries: int = 0
    re_detections: int = 0
    recovery_errors: list = field(default_factory=list)  # px: the estimate against a re-detection, same frame
    # a route run: (t, k) each time NavigatorState.route_waypoint changed (its first value
    # included; -1: no route), the most waypoints it said the route has, the action's result
    route_waypoints: list = field(default_factory=list)
    route_size: int = 0
    route_result: dict = None


def upper_median(values):
    """The upper median of sorted values; nan when there are none."""
    return values[len(values) // 2] if values else NAN


def final_errors(gt, goal):
    """(m, deg) between the last true pose and the goal (x, y, yaw rad); nan without a pose."""
    if not gt:
        return NAN, NAN
    _, x, y, th = gt[-1]
    return math.hypot(x - goal[0], y - goal[1]), abs(math.degrees(geometry.wrap(th - goal[2])))


def succeeded(behaviour, collision, position_error, heading_error_deg):
    """GOAL_REACHED within 10 cm and 5 deg by the truth, nothing hit."""
    return (behaviour == "GOAL_REACHED" and not collision and position_error <= SUCCESS_POSITION and
            heading_error_deg <= SUCCESS_HEADING)


def clearance(gt, rects, circles, radius, d0):
    """min_clearance (the disc's: centre distance - radius), time_within_d0_pct (the centre
    closer than d0 to an obstacle, walls excepted) and path_length over true poses."""
    clear, within, path = INF, 0, 0.0
    for i, (_, x, y, _) in enumerate(gt):
        clear = min(clear, geometry.distance(x, y, rects, circles) - radius)
        if geometry.distance(x, y, rects, circles, obstacles_only=True) < d0:
            within += 1
        if i:
            path += math.hypot(x - gt[i - 1][1], y - gt[i - 1][2])
    return {"min_clearance": clear if gt else NAN, "time_within_d0_pct": 100.0 * within / len(gt) if gt else NAN,
            "path_length": path}


def smoothness(ws, lambdas):
    """mean_abs_dw (per control cycle), w_sign_changes (|w| > TURNING) and lambda_switches
    (crossings of the blending weight through 0.5) of the commands."""
    signs, last_sign = 0, 0
    for w in ws:
        sgn = 1 if w > TURNING else (-1 if w < -TURNING else 0)
        if sgn and last_sign and sgn != last_sign:
            signs += 1
        if sgn:
            last_sign = sgn
    return {"mean_abs_dw": sum(abs(b - a) for a, b in zip(ws, ws[1:])) / max(1, len(ws) - 1),
            "w_sign_changes": signs,
            "lambda_switches": sum(1 for a, b in zip(lambdas, lambdas[1:]) if (a < 0.5) != (b < 0.5))}


def latency_ms(latencies):
    """The image-to-command latency's median and p95 (ms) from s; negative: not known."""
    lat = sorted(v for v in latencies if v >= 0)
    if not lat:
        return NAN, NAN
    return 1000 * lat[len(lat) // 2], 1000 * lat[int(0.95 * (len(lat) - 1))]


def stop_after_fault(events, gt):
    """s from the first injected fault until the robot's true speed stayed below STILL; None
    without a fault or when it never stood still."""
    faults = [e for e in events if e[1] == "fault"]
    if not faults:
        return None
    tf = faults[0][0]
    after = [g for g in gt if g[0] >= tf]
    # the last sample that still moved faster than STILL, scanning back from the end
    for i in range(len(after) - 1, 0, -1):
        a, b = after[i - 1], after[i]
        if math.hypot(b[1] - a[1], b[2] - a[2]) / max(1e-6, b[0] - a[0]) > STILL:
            return round(b[0] - tf, 3) if i < len(after) - 1 else None
    return 0.0 if after else None


def fault_stops(events, states):
    """For each injected fault: (s from it to the navigator's first zero command saying what
    is missing, what it said), or (None, "") when it never did so in the 5 s after; the
    navigator's states are (t, behaviour, v, w, lambda, latency, missing)."""
    out = []
    for t, kind, _ in events:
        if kind != "fault":
            continue
        said = next((s for s in states if t <= s[0] <= t + 5.0 and s[6] and s[2] == 0.0 and s[3] == 0.0), None)
        out.append((round(said[0] - t, 3), said[6]) if said else (None, ""))
    return out


def thin(samples, begin):
    """(t, x, y, yaw) samples at 10 Hz at most, t from `begin`, rounded for the document."""
    out, last_t = [], -1e9
    for s in samples:
        if s[0] - last_t >= 0.1:
            out.append([round(s[0] - begin, 2), round(s[1], 4), round(s[2], 4), round(s[3], 4)])
            last_t = s[0]
    return out


def behaviour_at(states, t):
    """The navigator's behaviour at sim time t (before its first state: OBJECT_RECOGNITION)."""
    b = "OBJECT_RECOGNITION"
    for s in states:
        if s[0] > t:
            break
        b = s[1]
    return b


def pose_at(gt, t):
    """The true pose (x, y, yaw) at sim time t, interpolated between the samples around it
    (held at the ends); None without a sample."""
    if not gt:
        return None
    if t <= gt[0][0]:
        return tuple(gt[0][1:4])
    for a, b in zip(gt, gt[1:]):
        if a[0] <= t <= b[0]:
            u = (t - a[0]) / (b[0] - a[0]) if b[0] > a[0] else 0.0
            return (a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2]),
                    geometry.wrap(a[3] + u * geometry.wrap(b[3] - a[3])))
    return tuple(gt[-1][1:4])


def waypoint_at(changes, t):
    """The route's current waypoint at sim time t from the (t, k) changes of
    NavigatorState.route_waypoint (a change at t counts from t); -1 before the route."""
    k = -1
    for tc, kc in changes:
        if tc > t:
            break
        k = kc
    return k


def route_handovers(changes, behaviour, done_at, n):
    """When the navigator left each of the n waypoints, from its (t, k) changes of
    route_waypoint: k -> k+1 hands k over at t; the last is handed over by the final
    GOAL_REACHED (done_at). Returns (hand-over t or None per waypoint, the route's start t or
    None, the order errors: a waypoint skipped, a step back, a route not begun at 0, the set
    of waypoints skipped)."""
    handover, errors, skipped = [None] * n, [], set()
    start, cur = None, None
    for t, k in changes:
        if k < 0:
            if cur is not None:
                break  # the route ended (the navigator back to no route)
            continue
        if cur is None:
            start, cur = t, k
            if k != 0:
                errors.append("the route began at waypoint %d, not 0" % k)
                skipped.update(range(0, k))
            continue
        if k == cur:
            continue
        if k < cur:
            errors.append("out of order: the navigator went back from waypoint %d to %d" % (cur, k))
        elif k > cur + 1:
            errors.append("waypoint%s %s skipped: the navigator went from waypoint %d to %d" % (
                "s" if k > cur + 2 else "", ", ".join(str(j) for j in range(cur + 1, k)), cur, k))
            skipped.update(range(cur + 1, k))
        if 0 <= cur < n and k > cur and handover[cur] is None:
            handover[cur] = t
        cur = k
    if behaviour == "GOAL_REACHED" and done_at is not None and cur == n - 1 and n:
        handover[n - 1] = done_at
    return handover, start, errors, skipped


def waypoint_ok(w, position_error, heading_error_deg):
    """A waypoint reached by the truth at its hand-over: stop within 10 cm / 5 deg, pass within
    its switch distance (SWITCH_DEFAULT when 0) + PASS_SLACK, heading free."""
    if w["mode"] == "pass":
        return position_error <= (w.get("switch_distance") or SWITCH_DEFAULT) + PASS_SLACK
    return position_error <= SUCCESS_POSITION and heading_error_deg <= SUCCESS_HEADING


def score_route(rec, route, begin, behaviour, collision):
    """The route part of a result: `route` the scenario's waypoints ({pose: [x, y, yaw_deg],
    mode: stop | pass, switch_distance: m}), `rec` the RunRecord. Per waypoint (0-based, as the
    navigator counts): its hand-over (s from `begin`), the true position and heading error
    there, its leg's time (from the previous hand-over; the first from when the navigator
    began the route), its leg's losses (the monitor's "poster lost" events) and searches
    (transitions into SEARCH), whether it was reached; the route's success (every waypoint
    reached in order, GOAL_REACHED at the end, nothing hit) and, when not, why, naming the
    waypoint."""
    n = len(route)
    end = rec.done_at if rec.done_at is not None else INF
    handover, start, errors, skipped = route_handovers(rec.route_waypoints, behaviour, rec.done_at, n)
    reasons = ["collision with %s" % ", ".join(rec.collisions)] if collision else []
    if rec.route_size and rec.route_size != n:
        reasons.append("the navigator's route has %d waypoints, the scenario's %d" % (rec.route_size, n))
    if start is None:
        reasons.append("the navigator never drove the route (route_waypoint stayed -1)")
    reasons += errors
    legs, missing_said = [], False
    for k, w in enumerate(route):
        x, y, yaw_deg = w["pose"]
        leg = {"pose": list(w["pose"]), "mode": w["mode"], "switch_distance": w.get("switch_distance", 0.0),
               "handover_t": None, "position_error": None, "heading_error_deg": None, "leg_time": None,
               "losses": 0, "searches": 0, "reached": False}
        t = handover[k]
        if t is not None and rec.gt:
            px, py, pyaw = pose_at(rec.gt, t)
            leg["handover_t"] = round(t - begin, 3)
            leg["position_error"] = math.hypot(px - x, py - y)
            leg["heading_error_deg"] = abs(math.degrees(geometry.wrap(pyaw - math.radians(yaw_deg))))
            previous = handover[k - 1] if k else start
            leg["leg_time"] = t - previous if previous is not None else None
            leg["reached"] = waypoint_ok(w, leg["position_error"], leg["heading_error_deg"])
            if not leg["reached"]:
                reasons.append("waypoint %d (%s) missed by the truth at its hand-over: %.1f cm / %.1f deg from its "
                               "pose (%s)" % (k, w["mode"], 100 * leg["position_error"], leg["heading_error_deg"],
                                              "10 cm / 5 deg" if w["mode"] != "pass" else "%.2f m + %.2f m" % (
                                                  w.get("switch_distance") or SWITCH_DEFAULT, PASS_SLACK)))
        elif not missing_said and k not in skipped:
            missing_said = True
            reasons.append("waypoint %d (%s) not reached: %s" % (k, w["mode"], (
                "the navigator %s%s" % (behaviour, (": " + rec.failure) if rec.failure else ""))
                if rec.done_at is not None else "timeout (the navigator in %s)" % behaviour))
        legs.append(leg)
    for t, kind, text in rec.events:
        if t > end:
            continue
        k = waypoint_at(rec.route_waypoints, t)
        if not 0 <= k < n:
            continue
        if kind == "poster lost":
            legs[k]["losses"] += 1
        elif kind == "transition" and "-> SEARCH" in text:
            legs[k]["searches"] += 1
    if behaviour != "GOAL_REACHED" and not missing_said and not reasons:
        reasons.append("the navigator %s%s" % (behaviour, (": " + rec.failure) if rec.failure else ""))
    stops = [g for g in legs if g["mode"] != "pass"]
    passes = [g for g in legs if g["mode"] == "pass"]
    return {"waypoints": n, "waypoints_reached": sum(1 for g in legs if g["reached"]),
            "route_success": not reasons and behaviour == "GOAL_REACHED" and all(g["reached"] for g in legs),
            "waypoint_modes": [g["mode"] for g in legs],
            "route_failure": "; ".join(reasons), "route": legs, "route_result": rec.route_result,
            "leg_times": [g["leg_time"] for g in legs], "leg_losses": [g["losses"] for g in legs],
            "leg_searches": [g["searches"] for g in legs],
            "stop_position_errors": [g["position_error"] for g in stops],
            "stop_heading_errors_deg": [g["heading_error_deg"] for g in stops],
            "pass_position_errors": [g["position_error"] for g in passes]}


def score(rec, world, goal, begin, d0=0.5, route=None, expect_stop_within=None):
    """The result document of a run: `rec` a RunRecord, `world` the World it ran in, `goal`
    (x, y, yaw rad), `begin` the sim time it began at, `d0` the envelope distance (m); `route`
    a route scenario's waypoints (Scenario.route; None or []: a single goal): then success is
    score_route's and the document has its fields (single-goal documents are unchanged).
    `expect_stop_within` (s): success is the robot standing still that soon after the first
    fault, without a collision (Scenario.expect_stop_within_s), whatever the navigator said."""
    said = rec.behaviour is not None
    r = {"world": world.name, "goal": [goal[0], goal[1], math.degrees(goal[2])]}
    behaviour = rec.behaviour if said else "NO_NAVIGATOR"
    r["behaviour"] = behaviour
    r["failure"] = rec.failure if said else "the navigator never published its state"
    r["timeout"] = rec.done_at is None and said  # a navigator that never ran is not a timeout
    r["collision"] = len(rec.collisions) > 0
    r["collisions"] = rec.collisions
    r["final_position_error"], r["final_heading_error_deg"] = final_errors(rec.gt, goal)
    r["success"] = succeeded(behaviour, r["collision"], r["final_position_error"], r["final_heading_error_deg"])
    if route:
        r.update(score_route(rec, route, begin, behaviour, r["collision"]))
        r["success"] = r.pop("route_success")
    # a "reached" the truth contradicts: worse than a failure (nothing downstream can tell)
    r["false_success"] = behaviour == "GOAL_REACHED" and not r["success"]
    # a search that gave up while a poster could be seen from where the robot stood
    r["not_found_but_visible"] = bool(
        behaviour == "FAILED" and "not found" in (r["failure"] or "") and rec.gt and
        geometry.poster_findable(world.posters, rec.gt[-1][1:4]))
    r["size_source"] = rec.size_source
    r["poster_size_final"] = rec.poster_size
    lost = [d for d in rec.detections_untracked if d[0] <= (rec.done_at or INF)]
    r["detections_untracked"] = len(lost)
    r["untracked_time"] = rec.untracked_time
    r["max_detection_gap_s"] = rec.max_detection_gap
    r["detection_ms_median"] = upper_median(sorted(d[1] for d in lost))
    end = rec.done_at if rec.done_at is not None else INF
    rects, circles = geometry.shapes(world)
    r.update(clearance([g for g in rec.gt if g[0] <= end], rects, circles, world.robot.radius, d0))
    r["time"] = (rec.done_at if rec.done_at is not None else (rec.states[-1][0] if rec.states else begin)) - begin
    run_states = [s for s in rec.states if s[0] <= end]
    r.update(smoothness([s[3] for s in run_states], [s[4] for s in run_states]))
    r["image_latency_median_ms"], r["image_latency_p95_ms"] = latency_ms([s[5] for s in run_states])
    r["target_losses"] = rec.target_losses
    r["recoveries"] = rec.recoveries
    r["re_detections"] = rec.re_detections
    r["estimated_losses"] = sum(1 for _, k, x in rec.events if k == "poster lost" and "estimated from the motion" in x)
    r["recovery_errors_px"] = [round(e, 2) for e in rec.recovery_errors]
    r["recovery_error_median_px"] = upper_median(sorted(rec.recovery_errors))
    r["events"] = [{"t": round(t - begin, 2), "kind": k, "text": x} for t, k, x in sorted(rec.events)]
    r["stop_after_fault_s"] = stop_after_fault(rec.events, rec.gt)
    if expect_stop_within is not None:
        r["expect_stop_within_s"] = expect_stop_within
        s = r["stop_after_fault_s"]
        r["success"] = s is not None and s <= expect_stop_within and not r["collision"]
        r["false_success"] = False
    r["fault_stops"] = [{"after_s": a, "missing": m} for a, m in fault_stops(sorted(rec.events), rec.states)]
    # paths, thinned to 10 Hz, the true one with the behaviour
    r["gt_path"] = [p + [behaviour_at(rec.states, p[0] + begin)] for p in thin(rec.gt, begin)]
    if route:  # and the waypoint the robot was on (-1 before the route began)
        for p in r["gt_path"]:
            p.append(waypoint_at(rec.route_waypoints, p[0] + begin))
    r["est_path"] = thin(rec.est, begin)
    r["splines"] = [{"t": round(t - begin, 2), "label": l, "curves": c} for t, l, c in rec.splines]
    r["snapshots"] = [{"t": round(t - begin, 2), "label": l, "file": f} for t, l, f in rec.snapshots]
    return r


def _pose_at(gt_path, t):
    best = None
    for p in gt_path:
        if best is None or abs(p[0] - t) < abs(best[0] - t):
            best = p
    return best


def loop_measures(r, world):
    """Adds to a result `r` (its events, gt_path, goal, time) in `world` the behaviour loop's
    measures: avoidance_episodes, max_episodes_one_obstacle (each episode attributed by the
    truth to the nearest obstacle group), livelock, time_per_metre (of straight-line distance
    from the start to the goal; a route's: from the start through every waypoint) and
    model_free_steps (steps model-free out of a concavity)."""
    rects, circles = geometry.shapes(world)
    groups = geometry.obstacle_groups(rects, circles, 2 * world.robot.radius)
    counts = [0] * len(groups)
    episodes = 0
    gt = r.get("gt_path") or []
    for e in r.get("events") or []:
        if e.get("kind") != "transition" or "-> COLLISION_AVOIDANCE" not in e.get("text", ""):
            continue
        episodes += 1
        p = _pose_at(gt, e["t"])
        if p is None or not groups:
            continue
        d = [geometry.distance(p[1], p[2], g[0], g[1]) for g in groups]
        counts[d.index(min(d))] += 1
    r["avoidance_episodes"] = episodes
    r["model_free_steps"] = sum(1 for e in r.get("events") or [] if e.get("kind") == "model-free")
    r["max_episodes_one_obstacle"] = max(counts) if counts else 0
    r["livelock"] = r["max_episodes_one_obstacle"] > LIVELOCK_EPISODES
    goal = r.get("goal")
    if gt and goal:
        via = [w["pose"] for w in r.get("route") or []] or [goal]
        straight = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip([gt[0][1:3]] + via, via))
        r["time_per_metre"] = r.get("time", NAN) / straight if straight > 0.1 else NAN
    else:
        r["time_per_metre"] = NAN
    return r
