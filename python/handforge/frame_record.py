"""One frames.jsonl record (docs/formats.md "frames.jsonl"; the C++ reference is
generator/dataset/dataset_frame.cpp frame_from_json) as the arrays of a frame, without its images."""
from handforge import fields
from handforge.hand_params import pose_from_json, shape_from_json
from handforge.skeleton import frame_id

_VIEW_ANGLES = ("roll", "pitch", "yaw", "inplane")


def parse_frame(record, where, index):
    """(files, frame) of the record of global frame `index`.

    files: {"depth": name, "depth_noisy": name or None, "label": name or None, "amodal": name or
    None} as the record names them. frame: "id", "index" and, where the record has them (generated frames have all; imported
    captures only joints, and those only when labelled), "xyz_m", "uvd", "visible", "pose",
    "shape", "view"."""
    frame = {"id": fields.string(fields.member(record, "id", where), where, "id"),
             "index": fields.integer(fields.member(record, "index", where), where, "index", minimum=0)}
    if frame["index"] != index or frame["id"] != frame_id(index):
        fields.fail(where, "id, index", f'frame {index} ("{frame_id(index)}") at this position',
                    [frame["id"], frame["index"]])
    files = fields.member(record, "files", where)
    paths = {"depth": fields.string(fields.member(files, "depth", where, "files."), where, "files.depth")}
    for key in ("depth_noisy", "label", "amodal"):
        paths[key] = fields.optional_string(files.get(key), where, "files." + key)
    joints = fields.member(record, "joints", where)
    if joints is not None:
        frame["xyz_m"] = fields.joint_points(fields.member(joints, "xyz_m", where, "joints."), where, "joints.xyz_m")
        frame["uvd"] = fields.joint_points(fields.member(joints, "uvd", where, "joints."), where, "joints.uvd")
        visible = fields.member(joints, "visible", where, "joints.")
        if visible is not None:
            frame["visible"] = fields.joint_flags(visible, where, "joints.visible")
    if (pose := fields.member(record, "pose", where)) is not None:
        frame["pose"] = pose_from_json(pose, where)
    if (shape := fields.member(record, "shape", where)) is not None:
        frame["shape"] = shape_from_json(shape, where)
    if (view := fields.member(record, "view", where)) is not None:
        frame["view"] = _view(view, where)
    return paths, frame


def _view(j, where):
    """{"class": 0..134 (-1 outside the grid), "roll", "pitch", "yaw", "inplane": degrees}."""
    view = {"class": fields.integer(fields.member(j, "class", where, "view."), where, "view.class", minimum=-1)}
    for key in _VIEW_ANGLES:
        view[key] = fields.number(fields.member(j, key, where, "view."), where, "view." + key)
    return view
