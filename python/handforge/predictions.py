"""Predictions in the public "u v d per line" format of the ICVL, NYU and MSRA benchmarks
(docs/evaluation.md "Public format"), written as `handforge eval --export-pred` writes them
(estimator/eval/public_prediction_writer.cpp), so `handforge eval --gt GT --pred FILE --format F`
and the public evaluation scripts score them."""
import math
import re
from dataclasses import dataclass

from handforge.atomic_file import write_lines_atomic
from handforge.errors import FormatError
from handforge.joint_sets import JOINT_SETS, map_joints
from handforge.skeleton import JOINT_COUNT


@dataclass(frozen=True)
class PublicFormat:
    name: str
    joint_set: str
    fx: float
    fy: float  # NYU's is negative in the scripts (world y up); the projection uses |fy|
    cx: float
    cy: float


# The intrinsics of the shared scripts' get_param() (estimator/eval/public_format.cpp).
PUBLIC_FORMATS = {
    "icvl": PublicFormat("icvl", "icvl16", 240.99, 240.96, 160.0, 120.0),
    "nyu": PublicFormat("nyu", "nyu14", 588.03, -587.07, 320.0, 240.0),
    "msra": PublicFormat("msra", "msra21", 241.42, 241.42, 160.0, 120.0),
}

_NUMBER = re.compile(r"[+-]?(\d+\.?\d*([eE][+-]?\d+)?|\.\d+([eE][+-]?\d+)?|nan|inf|infinity)", re.IGNORECASE)


def write_predictions(path, joints, format, names=None):
    """Writes one line per frame (atomically): the frame's name when `names` is given, then u v d
    (three decimals) of each joint of the format's joint set.

    joints: per frame the 21 canonical joints in m, camera frame (an array (21, 3), or (N, 21, 3)
    for all frames), or None for a frame without an estimate (written as zeros: it scores as a
    failure). format: "icvl", "nyu" or "msra". names: one token per frame (no whitespace, not a
    number), e.g. the frames' depth files as `handforge eval` writes them."""
    if format not in PUBLIC_FORMATS:
        raise FormatError(f"{path}: format '{format}': unknown, expected one of {', '.join(PUBLIC_FORMATS)}")
    f = PUBLIC_FORMATS[format]
    table = JOINT_SETS[f.joint_set]
    joints = list(joints)
    if names is not None and len(names) != len(joints):
        raise FormatError(f"{path}: {len(names)} names for {len(joints)} frames, expected one name per frame")
    lines = []
    for k, xyz in enumerate(joints):
        name = "" if names is None else _name(names[k], path, k)
        uvd = [(0.0, 0.0, 0.0)] * len(table) if xyz is None else [_uvd(f, p) for p in map_joints(table, _checked(xyz, path, k))]
        lines.append(" ".join(([name] if name else []) + ["%.3f %.3f %.3f" % p for p in uvd]))
    write_lines_atomic(path, lines)


def _uvd(f, xyz_m):
    """public_xyz_m_to_uvd: pixels of the format's images and depth in mm; a point not in front of
    the camera has no pixel and is written as zeros."""
    x, y, z = (c * 1000.0 for c in xyz_m)
    if not z > 0.0:
        return (0.0, 0.0, 0.0)
    return (x * f.fx / z + f.cx, y * abs(f.fy) / z + f.cy, z)


def _checked(xyz, path, k):
    rows = [list(p) for p in xyz]
    if len(rows) != JOINT_COUNT or any(len(p) != 3 for p in rows):
        raise FormatError(f"{path}: frame {k}: expected {JOINT_COUNT} [x, y, z] joints (m), got {len(rows)} rows")
    if not all(math.isfinite(float(c)) for p in rows for c in p):
        raise FormatError(f"{path}: frame {k}: a joint coordinate is not a finite number (use None for no estimate)")
    return rows


def _name(name, path, k):
    if not isinstance(name, str) or not name or any(c.isspace() for c in name) or _NUMBER.fullmatch(name):
        raise FormatError(f"{path}: frame {k}: name {name!r}: expected one token that is not a number "
                          "(readers take a leading number for a value)")
    return name
