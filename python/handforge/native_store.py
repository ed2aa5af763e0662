"""The files of a native dataset folder (docs/formats.md "Dataset format v1"): frames.jsonl, one
record per line, indexed by byte offset so any frame is read without reading the others, and the
image files it names, which must lie inside the folder."""
import os
from array import array

from handforge.errors import FormatError
from handforge.jsonl import parse_json


class NativeStore:
    def __init__(self, directory, info):
        self.directory = directory
        self.frames_path = os.path.join(directory, "frames.jsonl")
        self.offsets = _line_offsets(self.frames_path)
        expected = info.end - info.first
        if len(self.offsets) != expected:
            raise FormatError(f"{self.frames_path}: {len(self.offsets)} lines, expected {expected} "
                              f"(dataset.json frames [{info.first}, {info.end}))")

    def record(self, position):
        """(the parsed record of the position-th line, "frames.jsonl:line")."""
        with open(self.frames_path, "rb") as f:
            f.seek(self.offsets[position])
            line = f.readline()
        where = f"{self.frames_path}:{position + 1}"
        return parse_json(line, where), where

    def read(self, position, name, where, field):
        """(bytes, path) of the file a record names (position: unused, the folder holds them all)."""
        if os.path.isabs(name) or name.startswith(("/", "\\")) or ".." in name.replace("\\", "/").split("/"):
            raise FormatError(f"{where}: {field} '{name}': expected a path inside the dataset folder "
                              "(relative, without '..')")
        path = os.path.join(self.directory, name)
        try:
            with open(path, "rb") as f:
                return f.read(), path
        except FileNotFoundError:
            raise FormatError(f"{where}: {field} '{name}': no such file {path}") from None
        except OSError as e:
            raise FormatError(f"{where}: {field} '{name}': cannot read {path} ({e.strerror})") from None


def _line_offsets(path):
    offsets = array("Q")
    try:
        f = open(path, "rb")
    except OSError as e:
        raise FormatError(f"{path}: cannot read the file ({e.strerror})") from None
    with f:
        position = 0
        for line in f:
            offsets.append(position)
            position += len(line)
    return offsets
