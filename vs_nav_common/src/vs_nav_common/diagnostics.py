"""/diagnostics as a test or a tool watches it: the newest status of each name."""
import rospy
from diagnostic_msgs.msg import DiagnosticArray


class DiagnosticsWatch:
    def __init__(self, topic="/diagnostics"):
        self.latest = {}  # status name -> its newest DiagnosticStatus
        rospy.Subscriber(topic, DiagnosticArray, lambda m: self.latest.update({s.name: s for s in m.status}))

    def wait(self, name, pred, timeout):
        """The status `name` once `pred` holds for it, within `timeout` s; else None."""
        end = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            s = self.latest.get(name)
            if s is not None and pred(s):
                return s
            rospy.sleep(0.05)
        return None

    def describe(self, name):
        s = self.latest.get(name)
        return "%s: %s" % (name, s and (s.level, s.message))
