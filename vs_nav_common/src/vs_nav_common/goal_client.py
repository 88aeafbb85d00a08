"""The client side of vs_nav's goal action (navigate_to_reference,
vs_nav_msgs/NavigateToReference): send a reference, print the feedback as it comes, wait for
the result. send_goal and the simulator's render_reference.py --send use it."""
import math
import sys

import actionlib
import rospy
from cv_bridge import CvBridge
from vs_nav_msgs.msg import NavigateToReferenceAction, NavigateToReferenceGoal, NavigateToReferenceResult

OUTCOMES = {NavigateToReferenceResult.GOAL_REACHED: "GOAL_REACHED", NavigateToReferenceResult.FAILED: "FAILED",
            NavigateToReferenceResult.PREEMPTED: "PREEMPTED"}

# exit codes of the clients
REACHED, NOT_REACHED, BAD_ARGUMENTS, NO_SERVER = 0, 1, 2, 3


def navigate(image, region, poster_size, name="send_goal", action="navigate_to_reference", wait=30.0,
             position_tolerance=0.0, heading_tolerance=0.0, quiet=False):
    """Sends the goal and follows it to its end (rospy initialised); returns an exit code.
    Shutdown (Ctrl-C) cancels the goal."""
    client = actionlib.SimpleActionClient(action, NavigateToReferenceAction)
    if not client.wait_for_server(rospy.Duration(wait)):
        sys.stderr.write("%s: no action server %s after %.0f s (is vs_nav running?)\n" % (name, action, wait))
        return NO_SERVER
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
        print("%s: %-22s target %-13s distance %s heading %+.3f rad, detection %s" % (
            name, f.behaviour, f.target_status, "%.2f m" % f.distance if f.distance >= 0 else "?", f.heading_error,
            "%.1f s ago" % f.since_detection if f.since_detection >= 0 else "none yet"), flush=True)

    client.send_goal(goal, feedback_cb=feedback)
    done = [False]
    # Ctrl-C: the hook runs before the node's connections close, so the cancel gets out
    rospy.on_shutdown(lambda: None if done[0] else client.cancel_goal())
    print("%s: sent %dx%d reference, region %s, poster size %s" % (
        name, image.shape[1], image.shape[0], [round(float(v), 2) for v in region] or "the whole image",
        list(poster_size) or "not given"),
        flush=True)
    try:
        while not rospy.is_shutdown() and not client.wait_for_result(rospy.Duration(0.5)):
            pass
    except (KeyboardInterrupt, rospy.ROSInterruptException):
        pass
    if rospy.is_shutdown():
        print("%s: cancelled" % name, flush=True)
        return NOT_REACHED
    done[0] = True
    r = client.get_result()
    if r is None:
        print("%s: no result (%s)" % (name, client.get_goal_status_text()), flush=True)
        return NOT_REACHED
    print("%s: %s: %s (estimated error %s, %.1f s)" % (
        name, OUTCOMES.get(r.outcome, "?"), r.reason, "%.3f m %.2f deg" % (r.position_error, math.degrees(r.heading_error))
        if r.position_error >= 0 else "unknown", r.duration), flush=True)
    return REACHED if r.outcome == NavigateToReferenceResult.GOAL_REACHED else NOT_REACHED
