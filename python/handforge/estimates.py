"""Live estimates (`handforge run --out DIR` writes DIR/estimates.jsonl; docs/evaluation.md "Live";
the C++ writer is estimator/live/live_runner.cpp EstimateLog)."""
from handforge import fields
from handforge.jsonl import read_jsonl
from handforge.skeleton import JOINT_COUNT


def read_estimates(path):
    """Every line of an estimates file, in file order, each a dict: index (position in the
    stream), name (the frame's file name or stream position), found (bool), latency_ms,
    processing_ms; and when found, xyz_m (21, 3) m camera frame and confidence (21,) (NaN where
    the file has null)."""
    return read_jsonl(path, _estimate)


def _estimate(j, where):
    e = {"index": fields.integer(fields.member(j, "index", where), where, "index", minimum=0),
         "name": fields.string(fields.member(j, "name", where), where, "name"),
         "found": fields.boolean(fields.member(j, "found", where), where, "found"),
         "latency_ms": fields.number(fields.member(j, "latency_ms", where), where, "latency_ms"),
         "processing_ms": fields.number(fields.member(j, "processing_ms", where), where, "processing_ms")}
    if e["found"]:
        e["xyz_m"] = fields.joint_points(fields.member(j, "xyz_m", where), where, "xyz_m")
        e["confidence"] = fields.numbers(fields.member(j, "confidence", where), JOINT_COUNT, where, "confidence",
                                         allow_null=True)
    return e
