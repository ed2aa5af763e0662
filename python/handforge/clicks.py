"""Clicks files for the annotator (`handforge annotate fit --clicks`, docs/annotator.md "The clicks
file"): one line per frame, the joints a person clicked (left = visible, right = occluded, thesis
§4.1.1). Written as annotator/click/click_file.cpp clicks_line writes them: compact JSON, keys
sorted, joints by name in canonical order."""
import json
import math
import numbers

import numpy as np

from handforge.atomic_file import write_lines_atomic
from handforge.errors import FormatError
from handforge.skeleton import JOINT_COUNT, JOINT_NAMES, frame_id


def write_clicks(path, frames):
    """Writes a clicks file (atomically). frames: an iterable of
    ``{"frame": id or global index, "clicks": [{"joint": name or 0..20, "u": px, "v": px,
    "visible": bool}, ...]}``. u, v are pixels with pixel centres at integers. Raises
    FormatError naming the frame and click on an unknown joint, a joint clicked twice, a
    coordinate that is not a finite number or a frame given twice; nothing is written then."""
    lines, seen = [], set()
    for k, f in enumerate(frames):
        where = f"{path}: frames[{k}]"
        frame, line = _line(f, where)
        if frame in seen:
            raise FormatError(f"{where}: frame {frame}: given twice")
        seen.add(frame)
        lines.append(line)
    write_lines_atomic(path, lines)


def _line(frame, where):
    """(frame id, the line)."""
    if not isinstance(frame, dict) or set(frame) != {"frame", "clicks"} or not isinstance(frame["clicks"], (list, tuple)):
        raise FormatError(f"{where}: expected {{\"frame\": id or index, \"clicks\": [...]}}, got {frame!r:.80}")
    by_joint = {}
    for i, click in enumerate(frame["clicks"]):
        field = f"clicks[{i}]"
        if not isinstance(click, dict) or set(click) != {"joint", "u", "v", "visible"}:
            raise FormatError(f"{where}: {field}: expected {{joint, u, v, visible}}, got {click!r:.80}")
        joint = _joint(click["joint"], where, field + ".joint")
        if joint in by_joint:
            raise FormatError(f"{where}: {field}.joint {JOINT_NAMES[joint]}: clicked twice on this frame")
        visible = click["visible"]
        if not isinstance(visible, (bool, np.bool_)):
            raise FormatError(f"{where}: {field}.visible {visible!r}: expected True or False")
        by_joint[joint] = {"joint": JOINT_NAMES[joint], "u": _pixel(click["u"], where, field + ".u"),
                           "v": _pixel(click["v"], where, field + ".v"), "visible": bool(visible)}
    name = _frame(frame["frame"], where)
    line = {"clicks": [by_joint[j] for j in sorted(by_joint)], "frame": name}
    return name, json.dumps(line, separators=(",", ":"), sort_keys=True)


def _frame(value, where):
    if isinstance(value, numbers.Integral) and not isinstance(value, bool) and value >= 0:
        return frame_id(int(value))
    if isinstance(value, str) and value:
        return value
    raise FormatError(f"{where}: frame {value!r}: expected a frame id string or a non-negative integer index")


def _joint(value, where, field):
    if isinstance(value, numbers.Integral) and not isinstance(value, bool) and 0 <= value < JOINT_COUNT:
        return int(value)
    if isinstance(value, str) and value in JOINT_NAMES:
        return JOINT_NAMES.index(value)
    raise FormatError(f"{where}: {field} {value!r}: expected a joint name (wrist, thumb_cmc, ..., little_tip) "
                      "or an index 0..20")


def _pixel(value, where, field):
    if isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value):
        return float(value)
    raise FormatError(f"{where}: {field} {value!r}: expected a finite number (pixels)")
