"""The members of a WebDataset folder (docs/formats.md "WebDataset layout"): shard-%06d.tar t
holds frames [t F, (t + 1) F), each as <id>.json plus the images it names. A shard's headers are
indexed when one of its frames is first read."""
import os

from handforge.errors import FormatError
from handforge.jsonl import parse_json
from handforge.skeleton import frame_id
from handforge.tar_index import index_tar


class ShardStore:
    def __init__(self, directory, info):
        self.directory = directory
        self.first = info.first
        self.per_shard = info.frames_per_shard
        self.members = {}  # shard number -> index_tar of it
        if info.end > info.first:
            for t in range(info.first // self.per_shard, (info.end - 1) // self.per_shard + 1):
                if not os.path.isfile(self._path(t)):
                    raise FormatError(f"{self._path(t)}: no such file (the shard of frames "
                                      f"[{t * self.per_shard}, {(t + 1) * self.per_shard}))")

    def record(self, position):
        """(the parsed <id>.json of the position-th frame, "shard-T.tar: <id>.json")."""
        index = self.first + position
        name = frame_id(index) + ".json"
        tar = self._path(self._shard(position))
        data = self._member(position, name, f"{tar}: no member '{name}', expected the record of frame {index}")
        where = f"{tar}: {name}"
        return parse_json(data, where), where

    def read(self, position, name, where, field):
        """(bytes, "shard-T.tar: member") of a member named by the frame's record."""
        tar = self._path(self._shard(position))
        return self._member(position, name, f"{where}: {field} '{name}': no such member in {tar}"), f"{tar}: {name}"

    def _member(self, position, name, missing):
        t = self._shard(position)
        if t not in self.members:
            self.members[t] = index_tar(self._path(t))
        if name not in self.members[t]:
            raise FormatError(missing)
        offset, size = self.members[t][name]
        with open(self._path(t), "rb") as f:
            f.seek(offset)
            return f.read(size)

    def _shard(self, position):
        return (self.first + position) // self.per_shard

    def _path(self, t):
        return os.path.join(self.directory, f"shard-{t:06d}.tar")
