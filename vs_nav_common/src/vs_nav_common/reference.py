"""A goal's reference folder, as capture_reference and render_reference.py write it and
send_goal reads it: DIR/reference.png (the photograph taken at the goal, a pinhole image)
and DIR/reference.yaml (the poster's region in it, px TL TR BR BL; the camera's K and D;
where and when it was taken; optionally the poster's printed size, m)."""
import math
import os

import yaml


class ReferenceError(ValueError):
    """A reference folder or a command-line value that cannot be used (the message says why)."""


def numbers(text, n, what):
    """`n` finite numbers from "a,b,c" or "[a, b, c]"; "" or "[]" gives [] (not given)."""
    t = text.replace(" ", "").strip("[]")
    if not t:
        return []
    try:
        v = [float(x) for x in t.split(",")]
    except ValueError:
        raise ReferenceError("%s must be %d comma-separated numbers, got %r" % (what, n, text))
    if len(v) != n or not all(math.isfinite(x) for x in v):
        raise ReferenceError("%s must be %d finite numbers, got %r" % (what, n, text))
    return v


def check_region(region, w, h):
    """"" when `region` (px, TL TR BR BL: u0 v0 .. u3 v3) is empty (the whole image) or a convex,
    not degenerate quadrilateral inside the w x h image, else why not. The detector's own rules
    (vs_nav_perception: LandmarkDetector, isConvexQuad; vs_nav_common/reference_format.h):
    8 finite numbers, every corner within half a pixel of the image, every turn the same way."""
    if len(region) == 0:
        return ""
    try:
        p = [float(v) for v in region]
    except (TypeError, ValueError):
        return "the region must be 8 numbers (u0 v0 .. u3 v3, px) or empty, got %r" % (region,)
    if len(p) != 8 or not all(math.isfinite(v) for v in p):
        return "the region must be 8 finite numbers (u0 v0 .. u3 v3, px) or empty, got %d" % len(p)
    q = [(p[2 * i], p[2 * i + 1]) for i in range(4)]
    if any(u < -0.5 or v < -0.5 or u > w - 0.5 or v > h - 0.5 for u, v in q):
        return "the region leaves the %dx%d image" % (w, h)
    turns = []
    for i in range(4):
        a, b, c = q[i], q[(i + 1) % 4], q[(i + 2) % 4]
        turns.append((b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]))
    if not (all(z > 1e-9 for z in turns) or all(z < -1e-9 for z in turns)):
        return "the region is not a convex quadrilateral (corners in the order TL TR BR BL?)"
    return ""


def check_poster_size(size):
    """"" when `size` is empty (not given) or [width, height] in m, both finite and > 0, else why not
    (vs_nav_common/reference_format.h: checkPosterSize)."""
    if len(size) == 0:
        return ""
    try:
        s = [float(v) for v in size]
    except (TypeError, ValueError):
        s = []
    if len(s) == 2 and all(math.isfinite(v) and v > 0 for v in s):
        return ""
    return "poster_size must be [width, height] in m, both > 0, or empty, got %r" % (list(size),)


def load(path):
    """(BGR image, region or [], poster size or []) from a reference folder or an image file."""
    import cv2
    region, size = [], []
    if os.path.isdir(path):
        meta = os.path.join(path, "reference.yaml")
        doc = {}
        if os.path.exists(meta):
            try:
                with open(meta, encoding="utf-8") as f:
                    doc = yaml.safe_load(f) or {}
            except yaml.YAMLError as e:
                raise ReferenceError("%s is not YAML: %s" % (meta, e))
            except UnicodeDecodeError as e:
                raise ReferenceError("%s is not UTF-8 text: %s" % (meta, e))
            if not isinstance(doc, dict):
                raise ReferenceError("%s must be a mapping (image:, region:, poster_size:, ...)" % meta)
        name = doc.get("image", "reference.png")
        if not isinstance(name, str) or not name:
            raise ReferenceError("%s: image must be the image file's name, got %r" % (meta, name))
        image = os.path.join(path, name)
        try:
            region = [float(v) for v in doc.get("region", [])]
            size = [float(v) for v in doc.get("poster_size", [])]
        except (TypeError, ValueError):
            raise ReferenceError("%s: region and poster_size must be lists of numbers" % meta)
    else:
        image = path
    img = cv2.imread(image, cv2.IMREAD_COLOR)
    if img is None:
        raise ReferenceError("cannot read the reference image %s" % image)
    return img, region, size


def write(folder, image, region, camera_info, source, extra=None, poster_size=None, K=None):
    """Writes folder/reference.png and folder/reference.yaml; returns the png's path.
    `camera_info`: the sensor_msgs/CameraInfo the image was taken with; `K`: the intrinsics
    of `image` when it is not camera_info's (a rectified frame: 9 numbers, then D is zero);
    `source`: the tool, for the file's first line; `extra`: more keys."""
    import cv2
    os.makedirs(folder, exist_ok=True)
    png = os.path.join(folder, "reference.png")
    if not cv2.imwrite(png, image):
        raise ReferenceError("could not write %s" % png)
    h, w = image.shape[:2]
    doc = {
        "image": "reference.png",
        "region": [round(float(v), 2) for v in region],  # px, TL TR BR BL
        "width": int(w), "height": int(h),
        "K": [float(v) for v in (K if K is not None else camera_info.K)],
        "D": [0.0] * 5 if K is not None else [float(v) for v in camera_info.D],
        "distortion_model": "plumb_bob" if K is not None else (camera_info.distortion_model or "plumb_bob"),
        "frame_id": camera_info.header.frame_id,
        "stamp": camera_info.header.stamp.to_sec(),
    }
    doc.update(extra or {})
    if poster_size:
        doc["poster_size"] = [float(v) for v in poster_size]
    with open(os.path.join(folder, "reference.yaml"), "w") as f:
        f.write("# a goal's reference (%s): the photograph and the poster's region in it\n" % source)
        yaml.safe_dump(doc, f, default_flow_style=None, sort_keys=False)
    return png
