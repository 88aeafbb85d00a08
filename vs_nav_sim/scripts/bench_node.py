#!/usr/bin/python3
"""Subscribes to every sensor topic of the simulator (so every message is serialised and
sent) and prints the node's own /simulator/stats averaged over a wall-clock window."""
import time

import rospy
from vs_nav_msgs.msg import SimulatorStats

TOPICS = ["/camera/image_raw", "/camera/camera_info", "/stereo/left/image_raw", "/stereo/right/image_raw",
          "/stereo/left/camera_info", "/stereo/right/camera_info", "/scan", "/odom", "/tf"]

if __name__ == "__main__":
    rospy.init_node("bench_node")
    counts = {t: 0 for t in TOPICS}
    for t in TOPICS:
        rospy.Subscriber(t, rospy.AnyMsg, lambda m, t=t: counts.__setitem__(t, counts[t] + 1), queue_size=50)
    stats = []
    rospy.Subscriber("/simulator/stats", SimulatorStats, stats.append)
    window = float(rospy.get_param("~seconds", 15.0))
    t0 = time.time()
    while time.time() - t0 < window + 3 and not rospy.is_shutdown():
        time.sleep(0.2)
    s = stats[2:]  # skip the start-up seconds
    if not s:
        print("bench: no statistics received")
    else:
        n = len(s)
        rtf = sum(x.real_time_factor for x in s) / n
        img = sum(x.render_ms_mean * x.images for x in s) / max(1, sum(x.images for x in s))
        scan = sum(x.scan_us_mean * x.scans for x in s) / max(1, sum(x.scans for x in s))
        print("bench: real-time factor %.2fx over %d s (mono 30 Hz + stereo 15 Hz + laser 10 Hz)" % (rtf, n))
        print("bench: %.2f ms per rendered image, %.0f us per laser scan" % (img, scan))
        sim_s = s[-1].sim_time - s[0].sim_time + 1e-9
        print("bench: received per sim second: " + ", ".join(
            "%s %.1f" % (t, counts[t] / (s[-1].sim_time + 1e-9)) for t in TOPICS[:1] + TOPICS[2:3] + TOPICS[6:7]))
    rospy.signal_shutdown("done")
