"""Annotation records (`handforge annotate fit --out ANN.jsonl`, and DATA/annotate/annotations.jsonl
of the browser UI): docs/annotator.md "Output"; the C++ reference is
annotator/track/annotation_record.cpp record_from_json."""
from handforge import fields
from handforge.hand_params import pose_from_json, shape_from_json
from handforge.jsonl import read_jsonl

SOURCES = ("clicks", "tracked", "joints")
TRACKS = ("forward", "backward", "blend")
_ENERGY_TERMS = ("total", "depth", "click3d", "click2d", "limits", "collision", "temporal")


def read_annotations(path):
    """Every record of an annotations file, in file order, each a dict:

    frame (id), index, source (clicks | tracked | joints), track (forward | backward | blend |
    None), tracks_disagree_mm (float | None), xyz_m (21, 3) m, uvd (21, 3) px px mm, pose and
    shape (as in a Dataset frame), energy {total, depth, click3d, click2d, limits, collision,
    temporal}, clicks {visible, occluded, residual3d_mm, residual2d_px (None without such
    clicks)}, nn ({index, rms_mm, candidates} | None), flags, warnings (lists of str), labels
    (path of the label PNG relative to the annotations file's folder | None)."""
    return read_jsonl(path, _record)


def _record(j, where):
    if not isinstance(j, dict):
        fields.fail(where, "record", "a JSON object (an annotation record)", j)
    r = {"frame": fields.string(fields.member(j, "frame", where), where, "frame"),
         "index": fields.integer(fields.member(j, "index", where), where, "index", minimum=0)}
    r["source"] = fields.member(j, "source", where)
    if r["source"] not in SOURCES:
        fields.fail(where, "source", " | ".join(SOURCES), r["source"])
    # Optional: files written before two-way tracking have neither.
    r["track"] = j.get("track")
    if r["track"] is not None and r["track"] not in TRACKS:
        fields.fail(where, "track", " | ".join(TRACKS) + " | null", r["track"])
    r["tracks_disagree_mm"] = _optional_number(j.get("tracks_disagree_mm"), where, "tracks_disagree_mm")
    r["xyz_m"] = fields.joint_points(fields.member(j, "xyz_m", where), where, "xyz_m")
    r["uvd"] = fields.joint_points(fields.member(j, "uvd", where), where, "uvd")
    r["pose"] = pose_from_json(fields.member(j, "pose", where), where)
    r["shape"] = shape_from_json(fields.member(j, "shape", where), where)
    energy = fields.member(j, "energy", where)
    r["energy"] = {k: fields.number(fields.member(energy, k, where, "energy."), where, "energy." + k, allow_null=True)
                   for k in _ENERGY_TERMS}
    r["clicks"] = _clicks(fields.member(j, "clicks", where), where)
    r["nn"] = _nn(fields.member(j, "nn", where), where)
    r["flags"] = fields.strings(fields.member(j, "flags", where), where, "flags")
    r["warnings"] = fields.strings(fields.member(j, "warnings", where), where, "warnings")
    r["labels"] = fields.optional_string(fields.member(j, "labels", where), where, "labels")
    return r


def _clicks(c, where):
    return {"visible": fields.integer(fields.member(c, "visible", where, "clicks."), where, "clicks.visible", 0),
            "occluded": fields.integer(fields.member(c, "occluded", where, "clicks."), where, "clicks.occluded", 0),
            "residual3d_mm": _optional_number(fields.member(c, "residual3d_mm", where, "clicks."), where,
                                              "clicks.residual3d_mm"),
            "residual2d_px": _optional_number(fields.member(c, "residual2d_px", where, "clicks."), where,
                                              "clicks.residual2d_px")}


def _nn(nn, where):
    if nn is None:
        return None
    return {"index": fields.integer(fields.member(nn, "index", where, "nn."), where, "nn.index"),
            "rms_mm": fields.number(fields.member(nn, "rms_mm", where, "nn."), where, "nn.rms_mm"),
            "candidates": fields.integer(fields.member(nn, "candidates", where, "nn."), where, "nn.candidates", 0)}


def _optional_number(value, where, field):
    return None if value is None else fields.number(value, where, field)
