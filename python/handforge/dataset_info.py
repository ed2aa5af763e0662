"""dataset.json (docs/formats.md "dataset.json"): what the package needs of it, checked."""
import json
import os
from dataclasses import dataclass

from handforge import fields
from handforge.errors import FormatError

LAYOUTS = ("native", "webdataset")


@dataclass(frozen=True)
class DatasetInfo:
    raw: dict            # the whole dataset.json
    camera: dict         # fx, fy, cx, cy (px), width, height (px)
    first: int           # the folder holds global frames [first, end)
    end: int
    layout: str          # "native" or "webdataset"
    frames_per_shard: int  # webdataset: frames per tar; 0 for native


def read_dataset_info(directory):
    path = os.path.join(directory, "dataset.json")
    try:
        with open(path, "rb") as f:
            raw = json.load(f)
    except FileNotFoundError:
        raise FormatError(f"{path}: no such file (not a finished handforge dataset)") from None
    except OSError as e:
        raise FormatError(f"{path}: cannot read the file ({e.strerror})") from None
    except ValueError as e:
        raise FormatError(f"{path}: invalid JSON ({e})") from None
    if fields.member(raw, "format", path) != "handforge-dataset":
        fields.fail(path, "format", '"handforge-dataset"', raw["format"])
    if fields.member(raw, "version", path) != 1:
        fields.fail(path, "version", "1 (dataset format v1)", raw["version"])
    frames = fields.member(raw, "frames", path)
    first = fields.integer(fields.member(frames, "first", path, "frames."), path, "frames.first", minimum=0)
    end = fields.integer(fields.member(frames, "end", path, "frames."), path, "frames.end", minimum=first)
    layout = fields.member(raw, "layout", path)
    kind = fields.member(layout, "kind", path, "layout.")
    if kind not in LAYOUTS:
        fields.fail(path, "layout.kind", " or ".join(f'"{k}"' for k in LAYOUTS), kind)
    per_shard = 0
    if kind == "webdataset":
        per_shard = fields.integer(fields.member(layout, "frames_per_shard", path, "layout."), path,
                                   "layout.frames_per_shard", minimum=1)
    return DatasetInfo(raw, _camera(raw, path), first, end, kind, per_shard)


def _camera(raw, path):
    camera = fields.member(raw, "camera", path)
    out = {k: fields.number(fields.member(camera, k, path, "camera."), path, "camera." + k)
           for k in ("fx", "fy", "cx", "cy")}
    for k in ("width", "height"):
        out[k] = fields.integer(fields.member(camera, k, path, "camera."), path, "camera." + k, minimum=1)
    return out
