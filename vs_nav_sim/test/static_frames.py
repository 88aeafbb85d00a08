#!/usr/bin/python3
"""Static transforms from the command line, as tf2_ros' static_transform_publisher (not in
Debian's packages) gives them: static_frames.py PARENT CHILD X Y Z YAW PITCH ROLL [...]
(m, rad; several transforms, 8 words each), latched on /tf_static until shutdown."""
import math
import sys

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped


def quaternion(yaw, pitch, roll):
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def main():
    args = rospy.myargv()[1:]
    if not args or len(args) % 8:
        sys.exit("static_frames.py: PARENT CHILD X Y Z YAW PITCH ROLL [...], 8 words per transform")
    rospy.init_node("static_frames", anonymous=True)
    out = []
    for k in range(0, len(args), 8):
        parent, child = args[k], args[k + 1]
        x, y, z, yaw, pitch, roll = (float(v) for v in args[k + 2:k + 8])
        T = TransformStamped()
        T.header.stamp = rospy.Time(0)
        T.header.frame_id, T.child_frame_id = parent, child
        T.transform.translation.x, T.transform.translation.y, T.transform.translation.z = x, y, z
        q = T.transform.rotation
        q.x, q.y, q.z, q.w = quaternion(yaw, pitch, roll)
        out.append(T)
    tf2_ros.StaticTransformBroadcaster().sendTransform(out)
    rospy.spin()


if __name__ == "__main__":
    main()
