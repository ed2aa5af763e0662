"""A handforge dataset folder, native or WebDataset (docs/formats.md), as a sequence of frames."""
import operator
import os

import numpy as np

from handforge.dataset_info import read_dataset_info
from handforge.errors import FormatError
from handforge.frame_record import parse_frame
from handforge.native_store import NativeStore
from handforge.png import decode_amodal_png, decode_depth_png, decode_label_png
from handforge.shard_store import ShardStore


AMODAL_PART_COUNT = 16  # bits of an amodal mask: hand parts 1..16 (docs/formats.md)


def amodal_parts(amodal):
    """The (..., H, W) uint16 amodal mask (numpy array or torch tensor) as a (..., H, W, 16) bool
    array of the same kind: channel k - 1 is True where hand part k projects, visible or hidden."""
    bits = [(amodal >> k) & 1 for k in range(AMODAL_PART_COUNT)]
    if isinstance(amodal, np.ndarray):
        return np.stack(bits, axis=-1).astype(bool)
    import torch  # only a tensor gets here, so torch is importable
    return torch.stack(bits, dim=-1).bool()


class Dataset:
    """The frames of a finished dataset folder (`handforge generate`, `dataset import`, `pair`).

    ``len(ds)``, ``ds[i]`` (0 <= i < len, negative from the end) and iteration in frame order.
    Each frame is a dict (docs/python.md):

    - ``id`` (str), ``index`` (global frame index)
    - ``depth``: float32 (H, W), clean depth in m (imported captures: the captured depth), 0 = none
    - ``depth_noisy``: float32 (H, W) m, through the sensor noise model (when the dataset has noise)
    - ``labels``: uint8 (H, W) part labels 0..18 (when the frame has them)
    - ``amodal``: uint16 (H, W) amodal part mask, bit k - 1 set where hand part k (1..16)
      projects, visible or hidden (when the dataset was generated with ``--amodal``);
      ``amodal_parts(frame["amodal"])`` gives the (H, W, 16) bool view
    - ``xyz_m`` (21, 3) m camera frame, ``uvd`` (21, 3) px px mm, ``visible`` (21,) bool
    - ``camera``: fx, fy, cx, cy (px), width, height
    - ``pose``: translation_m (3,), rotation_wxyz (4,), angles_rad (21,) in ANGLE_NAMES order
    - ``shape``: hand_length_m, hand_width_m, finger_length_delta_m (5,), palm_width_delta_m,
      palm_height_delta_m, side
    - ``view``: class (0..134, -1 outside the grid), roll, pitch, yaw, inplane (deg)

    A key is absent when the frame has no such data (joints, labels, pose, shape, view of imported
    captures), so the frames of one corpus all have the same keys. ``record(i)`` is the frame's
    whole JSON record, ``info`` the whole dataset.json. Bad input raises FormatError naming the
    file and line (or tar member).
    """

    def __init__(self, path):
        self.path = os.fspath(path)
        self._info = read_dataset_info(self.path)
        store = NativeStore if self._info.layout == "native" else ShardStore
        self._store = store(self.path, self._info)

    @property
    def info(self):
        return self._info.raw

    @property
    def camera(self):
        return dict(self._info.camera)

    @property
    def layout(self):
        return self._info.layout

    def __len__(self):
        return self._info.end - self._info.first

    def __getitem__(self, i):
        position = self._position(i)
        record, where = self._store.record(position)
        files, frame = parse_frame(record, where, self._info.first + position)
        frame["depth"] = self._image(decode_depth_png, position, files["depth"], where, "files.depth")
        if files["depth_noisy"] is not None:
            frame["depth_noisy"] = self._image(decode_depth_png, position, files["depth_noisy"], where,
                                               "files.depth_noisy")
        if files["label"] is not None:
            frame["labels"] = self._image(decode_label_png, position, files["label"], where, "files.label")
        if files["amodal"] is not None:
            frame["amodal"] = self._image(decode_amodal_png, position, files["amodal"], where, "files.amodal")
        frame["camera"] = self.camera
        return frame

    def __iter__(self):
        for position in range(len(self)):
            yield self[position]

    def record(self, i):
        """The frame's record exactly as frames.jsonl (or the shard's <id>.json) holds it."""
        return self._store.record(self._position(i))[0]

    def _position(self, i):
        i = operator.index(i)
        n = len(self)
        if not -n <= i < n:
            raise IndexError(f"frame {i} of a dataset of {n} frames ({self.path})")
        return i + n if i < 0 else i

    def _image(self, decode, position, name, where, field):
        data, source = self._store.read(position, name, where, field)
        image = decode(data, source)
        expected = (self._info.camera["height"], self._info.camera["width"])
        if image.shape != expected:
            raise FormatError(f"{source}: {image.shape[1]} x {image.shape[0]} pixels, expected the "
                              f"dataset camera's {expected[1]} x {expected[0]}")
        return image
