"""Pose and shape parameters in their JSON forms (render/hand/pose_io.h) as arrays in the
model's orders (handforge.skeleton: ANGLE_NAMES, FINGER_NAMES)."""
import math

import numpy as np

from handforge import fields
from handforge.errors import FormatError
from handforge.skeleton import ANGLE_NAMES, FINGER_NAMES, OPTIONAL_ANGLE

_POSE_KEYS = {"translation_m", "rotation_wxyz", "angles_rad", "angles_deg"}
_SHAPE_SCALARS = ("hand_length_m", "hand_width_m", "palm_width_delta_m", "palm_height_delta_m")
_SHAPE_KEYS = set(_SHAPE_SCALARS) | {"finger_length_delta_m", "side"}


def pose_from_json(j, where, field="pose"):
    """{"translation_m": (3,) m, "rotation_wxyz": (4,) unit quaternion model -> camera,
    "angles_rad": (21,) in ANGLE_NAMES order}; a missing thumb_mcp_abd is 0."""
    _known_keys(j, _POSE_KEYS, where, field)
    rotation = fields.numbers(fields.member(j, "rotation_wxyz", where, field + "."), 4, where, field + ".rotation_wxyz")
    if abs(float(np.linalg.norm(rotation)) - 1.0) > 1e-6:
        fields.fail(where, field + ".rotation_wxyz", "a unit quaternion", rotation.tolist())
    in_rad, in_deg = "angles_rad" in j, "angles_deg" in j
    if in_rad == in_deg:
        raise FormatError(f"{where}: {field}: expected exactly one of angles_rad or angles_deg")
    key = field + (".angles_rad" if in_rad else ".angles_deg")
    named = j["angles_rad" if in_rad else "angles_deg"]
    _known_keys(named, set(ANGLE_NAMES), where, key)
    unit = 1.0 if in_rad else math.pi / 180.0
    angles = np.zeros(len(ANGLE_NAMES), dtype=np.float64)
    for a, name in enumerate(ANGLE_NAMES):
        if name in named:
            angles[a] = fields.number(named[name], where, f"{key}.{name}") * unit
        elif name != OPTIONAL_ANGLE:
            raise FormatError(f"{where}: {key}.{name}: missing (all 20 angles are required)")
    return {
        "translation_m": fields.numbers(fields.member(j, "translation_m", where, field + "."), 3, where,
                                        field + ".translation_m"),
        "rotation_wxyz": rotation,
        "angles_rad": angles,
    }


def shape_from_json(j, where, field="shape"):
    """{"hand_length_m", "hand_width_m", "palm_width_delta_m", "palm_height_delta_m": float (m),
    "finger_length_delta_m": (5,) m in FINGER_NAMES order, "side": "left" | "right"}."""
    _known_keys(j, _SHAPE_KEYS, where, field)
    shape = {k: fields.number(fields.member(j, k, where, field + "."), where, f"{field}.{k}") for k in _SHAPE_SCALARS}
    fingers = fields.member(j, "finger_length_delta_m", where, field + ".")
    _known_keys(fingers, set(FINGER_NAMES), where, field + ".finger_length_delta_m")
    shape["finger_length_delta_m"] = np.array(
        [fields.number(fields.member(fingers, f, where, field + ".finger_length_delta_m."), where,
                       f"{field}.finger_length_delta_m.{f}") for f in FINGER_NAMES], dtype=np.float64)
    side = fields.member(j, "side", where, field + ".")
    if side not in ("left", "right"):
        fields.fail(where, field + ".side", '"left" or "right"', side)
    shape["side"] = side
    return shape


def _known_keys(j, known, where, field):
    if not isinstance(j, dict):
        fields.fail(where, field, "a JSON object", j)
    for key in j:
        if key not in known:
            raise FormatError(f"{where}: {field}.{key}: unknown key, expected one of {', '.join(sorted(known))}")
