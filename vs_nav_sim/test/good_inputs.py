"""Good inputs for every vs_nav nodelet, as a robot would send them (the robustness tests'):
the thesis reference's photograph as the camera image (the detector finds its poster in
it), a textured stereo pair, a 240-degree scan of a wall 3 m ahead, odometry at rest, a
tracked poster ahead for the navigator, one obstacle 3 m ahead. Stamps are the caller's."""
import math
import os
import random
import threading

import cv2
import numpy as np
import rospy
from geometry_msgs.msg import Point
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from vs_nav_msgs.msg import Detection, GoalReference, Obstacle, ObstacleArray, Target

HERE = os.path.dirname(os.path.abspath(__file__))
REFERENCE = os.path.join(HERE, "data", "thesis_reference", "reference.png")
REGION = [212.16, 98.11, 426.84, 98.11, 426.84, 380.89, 212.16, 380.89]
K = [554.0, 0.0, 319.5, 0.0, 554.0, 239.5, 0.0, 0.0, 1.0]
BASELINE = 0.12
# the reference corners (normalized) and the current ones: the same, half the size (the
# poster straight ahead, farther than at the goal; test_navigator_inputs.py's)
DESIRED = [(-0.2, -0.25), (0.2, -0.25), (0.2, 0.25), (-0.2, 0.25)]
# which source file is each nodelet's: a /rosout line from it is that nodelet's warning
SOURCES = {
    "landmark_detector": "landmark_detector_nodelet.cpp",
    "target_tracker": "target_tracker_nodelet.cpp",
    "laser_obstacles": "laser_obstacles_nodelet.cpp",
    "laser_odometry": "laser_odometry_nodelet.cpp",
    "stereo_odometry": "stereo_odometry_nodelet.cpp",
    "navigator": "navigator_nodelet.cpp",
}


def camera_info(frame, tx=0.0):
    m = CameraInfo(width=640, height=480, distortion_model="plumb_bob", D=[0.0] * 5, K=K,
                   R=[1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0], P=[554.0, 0, 319.5, tx, 0, 554.0, 239.5, 0, 0, 0, 1.0, 0])
    m.header.frame_id = frame
    return m


def image_msg(mat, frame, encoding):
    h, w = mat.shape[:2]
    m = Image(height=h, width=w, encoding=encoding, step=w * (1 if mat.ndim == 2 else 3), data=mat.tobytes())
    m.header.frame_id = frame
    return m



def good_messages():
    g = {}
    ref = cv2.imread(REFERENCE, cv2.IMREAD_COLOR)
    assert ref is not None, REFERENCE
    g["image"] = image_msg(ref, "camera_optical", "bgr8")
    g["info"] = camera_info("camera_optical")
    rnd = random.Random(7)
    texture = np.array([[rnd.randrange(256) for _ in range(80)] for _ in range(60)], dtype=np.uint8)
    texture = cv2.resize(texture, (680, 480), interpolation=cv2.INTER_LINEAR)
    g["left"] = image_msg(np.ascontiguousarray(texture[:, 40:]), "stereo_left_optical", "mono8")
    g["right"] = image_msg(np.ascontiguousarray(texture[:, 20:660]), "stereo_left_optical", "mono8")
    g["left_info"] = camera_info("stereo_left_optical")
    g["right_info"] = camera_info("stereo_left_optical", -554.0 * BASELINE)
    s = LaserScan(angle_min=-2.094, angle_max=2.094, range_min=0.02, range_max=5.6, scan_time=0.1)
    n = 683
    s.angle_increment = (s.angle_max - s.angle_min) / (n - 1)
    s.ranges = [min(5.0, 3.0 / max(0.05, math.cos(s.angle_min + i * s.angle_increment))) for i in range(n)]
    s.header.frame_id = "laser"
    g["scan"] = s
    o = Odometry(child_frame_id="base_link")
    o.header.frame_id = "odom"
    o.pose.pose.orientation.w = 1.0
    g["odom"] = o
    t = Target(status=Target.TRACKING, H_N=[0.5, 0, 0, 0, 0.5, 0, 0, 0, 1], G=[0.5, 0, 0, 0, 0.5, 0, 0, 0, 1],
               corners_normalized=[c * 0.5 for xy in DESIRED for c in xy], corners=[300.0] * 8,
               quality=1.0, time_since_seen=0.0, position_sigma=-1.0, bearing_sigma=-1.0, scale_sigma=0.05)
    t.header.frame_id = "camera_optical"
    g["target"] = t
    a = ObstacleArray(status="ok")
    a.header.frame_id = "base_link"
    ob = Obstacle(distance=3.0)
    for y in (-0.3, -0.1, 0.1, 0.3):
        ob.points.append(Point(3.0, y, 0))
        ob.knots.append(Point(3.0, y, 0))
        ob.convex_chain.append(Point(3.0, y, 0))
    ob.closest = Point(3.0, 0, 0)
    a.obstacles.append(ob)
    g["obstacles"] = a
    d = Detection(found=True, method="2pt", G=[1, 0, 0, 0, 1, 0, 0, 0, 1], H_N=[1, 0, 0, 0, 1, 0, 0, 0, 1],
                  corners=REGION, reference_region=REGION, inliers=50, ncc=0.9)
    d.header.frame_id = "camera_optical"
    g["detection"] = d
    r = GoalReference(goal_id=7, reference=g["image"], region=REGION, poster_size=[0.558, 0.735])
    g["goal"] = r
    return g



class Feeder:
    """Good inputs for every nodelet at 10 Hz, stamped now."""

    def __init__(self, goods):
        self.goods = goods
        topics = [("/camera/image_raw", Image, "image"), ("/camera/camera_info", CameraInfo, "info"),
                  ("/stereo/left/image_raw", Image, "left"), ("/stereo/right/image_raw", Image, "right"),
                  ("/stereo/left/camera_info", CameraInfo, "left_info"),
                  ("/stereo/right/camera_info", CameraInfo, "right_info"), ("/scan", LaserScan, "scan"),
                  ("/odom", Odometry, "odom"), ("/nav_in/odom", Odometry, "odom"),
                  ("/nav_in/target", Target, "target"), ("/nav_in/obstacles", ObstacleArray, "obstacles"),
                  ("/nav_in/camera_info", CameraInfo, "info")]
        self.pubs = [(rospy.Publisher(t, k, queue_size=5), key) for t, k, key in topics]
        self.stop = False
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        r = rospy.Rate(10)
        while not self.stop and not rospy.is_shutdown():
            now = rospy.Time.now()
            for pub, key in self.pubs:
                m = self.goods[key]
                m.header.stamp = now
                pub.publish(m)
            r.sleep()
