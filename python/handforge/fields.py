"""Checked access to parsed JSON: each helper returns the value or raises FormatError
"<where>: <field>: expected <what>, got <value>" (where = "file:line" or "file: member")."""
import json
import math

import numpy as np

from handforge.errors import FormatError
from handforge.skeleton import JOINT_COUNT


def fail(where, field, expected, value):
    shown = json.dumps(value)
    if len(shown) > 80:
        shown = shown[:77] + "..."
    raise FormatError(f"{where}: {field}: expected {expected}, got {shown}")


def member(obj, key, where, prefix=""):
    """obj[key]; obj must be a JSON object holding key."""
    field = prefix + key
    if not isinstance(obj, dict):
        fail(where, prefix.rstrip(".") or "record", "a JSON object", obj)
    if key not in obj:
        raise FormatError(f"{where}: {field}: missing")
    return obj[key]


def number(value, where, field, allow_null=False):
    if allow_null and value is None:
        return math.nan
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        fail(where, field, "a number" + (" or null" if allow_null else ""), value)
    return float(value)


def integer(value, where, field, minimum=None):
    if isinstance(value, bool) or not isinstance(value, int) or (minimum is not None and value < minimum):
        fail(where, field, "an integer" + (f" >= {minimum}" if minimum is not None else ""), value)
    return value


def string(value, where, field):
    if not isinstance(value, str):
        fail(where, field, "a string", value)
    return value


def optional_string(value, where, field):
    return None if value is None else string(value, where, field)


def boolean(value, where, field):
    if not isinstance(value, bool):
        fail(where, field, "true or false", value)
    return value


def strings(value, where, field):
    if not isinstance(value, list) or not all(isinstance(s, str) for s in value):
        fail(where, field, "an array of strings", value)
    return list(value)


def numbers(value, count, where, field, allow_null=False):
    """An array of exactly `count` numbers as float64 (null -> NaN when allowed)."""
    if not isinstance(value, list) or len(value) != count:
        fail(where, field, f"an array of {count} numbers", value)
    return np.array([number(v, where, field, allow_null) for v in value], dtype=np.float64)


def joint_points(value, where, field):
    """The 21 canonical joints as a (21, 3) float64 array; null coordinates become NaN (a joint
    behind the camera has no pixel: docs/formats.md)."""
    expected = f"{JOINT_COUNT} [x, y, z] triples"
    if not isinstance(value, list) or len(value) != JOINT_COUNT:
        fail(where, field, expected, value)
    out = np.empty((JOINT_COUNT, 3), dtype=np.float64)
    for i, p in enumerate(value):
        if not isinstance(p, list) or len(p) != 3:
            fail(where, field, expected, value)
        out[i] = [number(c, where, field, allow_null=True) for c in p]
    return out


def joint_flags(value, where, field):
    """21 booleans as a (21,) bool array."""
    if not isinstance(value, list) or len(value) != JOINT_COUNT or not all(isinstance(v, bool) for v in value):
        fail(where, field, f"{JOINT_COUNT} booleans", value)
    return np.array(value, dtype=bool)
