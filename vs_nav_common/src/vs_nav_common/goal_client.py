"""The client side of vs_nav's goal actions: navigate_to_reference
(vs_nav_msgs/NavigateToReference: one reference) and navigate_route (vs_nav_msgs/NavigateRoute:
a route of waypoints, route.py). Each sends its goal, prints the feedback as it comes and the
result, and returns an exit code. send_goal and the simulator's render_reference.py --send use
it."""
import math
import sys
import time

import actionlib
import rospy
from cv_bridge import CvBridge
from vs_nav_msgs.msg import (NavigateRouteAction, NavigateRouteResult, NavigateToReferenceAction,
                             NavigateToReferenceGoal, NavigateToReferenceResult, RouteWaypoint)

OUTCOMES = {NavigateToReferenceResult.GOAL_REACHED: "GOAL_REACHED", NavigateToReferenceResult.FAILED: "FAILED",
            NavigateToReferenceResult.PREEMPTED: "PREEMPTED"}
ROUTE_OUTCOMES = {NavigateRouteResult.GOAL_REACHED: "GOAL_REACHED", NavigateRouteResult.FAILED: "FAILED",
                  NavigateRouteResult.PREEMPTED: "PREEMPTED"}

# exit codes of the clients
REACHED, NOT_REACHED, BAD_ARGUMENTS, NO_SERVER = 0, 1, 2, 3


def _follow(action, action_type, goal, name, wait, feedback, sent):
    """Sends `goal` on `action` and waits for its end (rospy initialised): (the result, None),
    or (None, the exit code) when there is no server, no result or the wait was cancelled.
    `feedback`: the feedback callback; `sent`: the line printed once the goal is sent.
    Shutdown (Ctrl-C) cancels the goal."""
    client = actionlib.SimpleActionClient(action, action_type)
    if not client.wait_for_server(rospy.Duration(wait)):
        sys.stderr.write("%s: no action server %s after %.0f s (is vs_nav running?)\n" % (name, action, wait))
        return None, NO_SERVER
    client.send_goal(goal, feedback_cb=feedback)
    done = [False]

    def cancel():
        # Ctrl-C: the hook runs before the node's connections close, but the cancel is published
        # from actionlib's queue thread: give it time to get out (without the wait, one run of
        # test_route_client in some twenty lost it)
        if not done[0]:
            client.cancel_goal()
            time.sleep(0.3)

    rospy.on_shutdown(cancel)
    print("%s: %s" % (name, sent), flush=True)
    try:
        while not rospy.is_shutdown() and not client.wait_for_result(rospy.Duration(0.5)):
            pass
    except (KeyboardInterrupt, rospy.ROSInterruptException):
        pass
    if rospy.is_shutdown():
        print("%s: cancelled" % name, flush=True)
        return None, NOT_REACHED
    done[0] = True
    r = client.get_result()
    if r is None:
        print("%s: no result (%s)" % (name, client.get_goal_status_text()), flush=True)
        return None, NOT_REACHED
    return r, None


def _estimate(f):
    """The feedback's estimate: distance and heading error."""
    return "distance %s heading %+.3f rad" % ("%.2f m" % f.distance if f.distance >= 0 else "?", f.heading_error)


def _error(r):
    """The result's estimated final error."""
    return "%.3f m %.2f deg" % (r.position_error, math.degrees(r.heading_error)) if r.position_error >= 0 \
        else "unknown"


def navigate(image, region, poster_size, name="send_goal", action="navigate_to_reference", wait=30.0,
             position_tolerance=0.0, heading_tolerance=0.0, quiet=False):
    """Sends the goal and follows it to its end (rospy initialised); returns an exit code.
    Shutdown (Ctrl-C) cancels the goal."""
    goal = NavigateToReferenceGoal()
    goal.reference = CvBridge().cv2_to_imgmsg(image, "bgr8")
    goal.region = list(region)
    goal.poster_size = list(poster_size)
    goal.position_tolerance = position_tolerance
    goal.heading_tolerance = heading_tolerance
    last = [None]

    def feedback(f):
        if quiet and f.behaviour == last[0]:
            return
        last[0] = f.behaviour
        print("%s: %-22s target %-13s %s, detection %s" % (
            name, f.behaviour, f.target_status, _estimate(f),
            "%.1f s ago" % f.since_detection if f.since_detection >= 0 else "none yet"), flush=True)

    sent = "sent %dx%d reference, region %s, poster size %s" % (
        image.shape[1], image.shape[0], [round(float(v), 2) for v in region] or "the whole image",
        list(poster_size) or "not given")
    r, code = _follow(action, NavigateToReferenceAction, goal, name, wait, feedback, sent)
    if r is None:
        return code
    print("%s: %s: %s (estimated error %s, %.1f s)" % (
        name, OUTCOMES.get(r.outcome, "?"), r.reason, _error(r), r.duration), flush=True)
    return REACHED if r.outcome == NavigateToReferenceResult.GOAL_REACHED else NOT_REACHED


def navigate_route(goal, node_name, action="navigate_route", wait=30.0, quiet=False):
    """Sends a route (vs_nav_msgs/NavigateRouteGoal, e.g. route.to_goal(route.load(FILE))) and
    follows it to its end (rospy initialised); returns an exit code (REACHED only when every
    waypoint was reached). `node_name` prefixes every line. Shutdown (Ctrl-C) cancels it."""
    name = node_name
    n = len(goal.waypoints)
    last = [None]

    def feedback(f):
        key = (f.waypoint, f.behaviour)
        if quiet and key == last[0]:
            return
        last[0] = key
        print("%s: waypoint %d (%d of %d) %-12s %-22s target %-13s %s" % (
            name, f.waypoint, f.waypoint + 1, f.waypoints, f.name or "?", f.behaviour, f.target_status,
            _estimate(f)), flush=True)

    def describe(k, w):
        how = "stop" if w.mode == RouteWaypoint.STOP else "pass"
        fp = "from_previous %.2f m %.2f m %.1f deg" % (w.from_previous[0], w.from_previous[1],
                                                      math.degrees(w.from_previous[2])) \
            if len(w.from_previous) == 3 else "from_previous unknown"
        return "  waypoint %d (%s): %s, %s" % (k, w.name or "?", how, fp)

    sent = "sent a route of %d waypoint(s) (indices 0-based):\n%s" % (
        n, "\n".join("%s: %s" % (name, describe(k, w)) for k, w in enumerate(goal.waypoints)))
    r, code = _follow(action, NavigateRouteAction, goal, name, wait, feedback, sent)
    if r is None:
        return code
    print("%s: %s: %s (reached %d/%d, %.1f s; the last stop waypoint's estimated error %s)" % (
        name, ROUTE_OUTCOMES.get(r.outcome, "?"), r.reason, r.reached, n, r.duration, _error(r)), flush=True)

    def at(values, k, fmt):
        return fmt % values[k] if k < len(values) else "?"

    for k in range(r.reached):
        wname = goal.waypoints[k].name if k < n else "?"
        print("%s:   waypoint %d (%s): reached at %s s (leg %s s), %s loss(es), %s search(es)" % (
            name, k, wname or "?", at(r.reached_at, k, "%.1f"), at(r.leg_duration, k, "%.1f"),
            at(r.losses, k, "%d"), at(r.searches, k, "%d")), flush=True)
    if r.outcome != NavigateRouteResult.GOAL_REACHED and r.failed_waypoint >= 0:
        k = r.failed_waypoint
        wname = goal.waypoints[k].name if k < n else "?"
        print("%s:   ended at waypoint %d (%s), not reached (the reason above)" % (name, k, wname or "?"), flush=True)
    return REACHED if r.outcome == NavigateRouteResult.GOAL_REACHED else NOT_REACHED
