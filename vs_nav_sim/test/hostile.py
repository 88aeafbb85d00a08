"""Hostile variants of ROS messages: every float field of a valid message, one at a time,
made NaN, +inf or -inf; and the paths of the non-finite floats of a received message. Generic
over genpy messages (their __slots__ and _slot_types)."""
import copy
import math

FLOAT_TYPES = ("float32", "float64")
PRIMITIVES = FLOAT_TYPES + ("bool", "byte", "char", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64",
                            "uint64", "string", "time", "duration")
HOSTILE_FLOATS = (float("nan"), float("inf"), float("-inf"))


def _fields(msg):
    for name, kind in zip(msg.__slots__, msg._slot_types):
        yield name, kind.split("[")[0], "[" in kind


def _indices(n):
    """The elements of an array of n to spoil: all of a short one (K, P, a quaternion), the
    first, the middle and the last of a long one (a scan's ranges, a covariance)."""
    return list(range(n)) if n <= 12 else sorted({0, n // 2, n - 1})


def float_paths(msg, prefix=()):
    """Every float field's path in msg, as a tuple of attribute names and array indices (an
    array of messages: its first element's)."""
    for name, base, is_array in _fields(msg):
        value = getattr(msg, name)
        if base in FLOAT_TYPES:
            if is_array:
                for i in _indices(len(value)):
                    yield prefix + (name, i)
            else:
                yield prefix + (name,)
        elif base in PRIMITIVES:
            continue
        elif is_array:
            if len(value):
                yield from float_paths(value[0], prefix + (name, 0))
        else:
            yield from float_paths(value, prefix + (name,))


def set_path(msg, path, value):
    """msg with the field at path set to value (in place; fixed arrays may be tuples)."""
    obj = msg
    for i, key in enumerate(path[:-1]):
        nxt = path[i + 1]
        if isinstance(key, int):
            continue
        child = getattr(obj, key)
        if isinstance(nxt, int):
            if i + 1 == len(path) - 1:  # a float array: set its element
                items = list(child)
                items[nxt] = value
                setattr(obj, key, items)
                return msg
            obj = child[nxt]
        else:
            obj = child
    setattr(obj, path[-1], value)
    return msg


def name(path):
    return ".".join("[%d]" % p if isinstance(p, int) else p for p in path).replace(".[", "[")


def float_variants(msg, values=HOSTILE_FLOATS):
    """(description, message) for every float field of msg and every value."""
    for path in float_paths(msg):
        for v in values:
            yield "%s = %s" % (name(path), v), set_path(copy.deepcopy(msg), path, v)


def non_finite(msg, allowed=()):
    """The paths (names) of msg's non-finite floats, except those named in allowed."""
    out = []

    def walk(m, prefix):
        for field, base, is_array in _fields(m):
            value = getattr(m, field)
            if base in FLOAT_TYPES:
                items = enumerate(value) if is_array else [(None, value)]
                for i, x in items:
                    if not math.isfinite(x):
                        p = name(prefix + ((field, i) if i is not None else (field,)))
                        if field not in allowed and p not in allowed:
                            out.append(p)
            elif base in PRIMITIVES:
                continue
            elif is_array:
                for i, sub in enumerate(value):
                    walk(sub, prefix + (field, i))
            else:
                walk(value, prefix + (field,))

    walk(msg, ())
    return out
