"""A stand-in for sensor_msgs/CameraInfo as reference.write reads it (the simulator's camera),
shared by the reference and route tests."""


def camera_info(stamp=0.0, D=None):
    """An object with header.frame_id, header.stamp.to_sec(), K, D and distortion_model."""

    class Stamp:
        @staticmethod
        def to_sec():
            return stamp

    class Header:
        frame_id = "camera_optical"

    Header.stamp = Stamp

    class Info:
        header = Header
        K = [554.0, 0, 319.5, 0, 554.0, 239.5, 0, 0, 1]
        distortion_model = "plumb_bob"

    Info.D = list(D) if D is not None else [0.0] * 5
    return Info
