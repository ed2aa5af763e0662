"""The HANDS 2017 challenge / BigHand2.2M training layout (docs/formats.md "HANDS 2017"), as the
challenge distributes it and as `handforge dataset export --format hands2017` writes it:

    DIR/images/image_D00000001.png   640 x 480 16-bit greyscale PNG, depth z in mm, 0 = none
    DIR/Training_Annotation.txt      per frame: the image name, then 21 x "x y z" in mm, camera
                                     frame (x right, y down, z forward), hands21 order

Frames are read in the annotation's order; each is a dict with the depth in metres (float32, as
handforge's own reader gives it), the 21 canonical joints and the file's own."""
from pathlib import Path

import numpy as np

from handforge.errors import FormatError
from handforge.joint_sets import HANDS21_TO_CANONICAL
from handforge.png import decode_depth_png

ANNOTATION = "Training_Annotation.txt"
# The camera preset hands2017 (render/sensor/camera_presets.cpp): the intrinsics published with the
# challenge data (Intel RealSense SR300).
CAMERA = {"preset": "hands2017", "width": 640, "height": 480,
          "fx": 475.065948, "fy": 475.065857, "cx": 315.944855, "cy": 245.287079}
_JOINTS = len(HANDS21_TO_CANONICAL)


class Hands2017:
    """Indexable and iterable frames of a HANDS 2017 training folder. Raises FormatError (one line
    naming the file and line) for a missing folder or annotation, a line with the wrong number of
    values or a non-number; reading a frame whose image is missing or not 16-bit names the
    annotation line and the image."""

    def __init__(self, path):
        self.path = Path(path)
        if not (self.path / "images").is_dir():
            raise FormatError(f"{self.path / 'images'}: no such folder (a HANDS 2017 layout has "
                              f"images/image_D%08d.png and {ANNOTATION})")
        self.annotation = self.path / ANNOTATION
        try:
            text = self.annotation.read_text()
        except OSError as e:
            raise FormatError(f"{self.annotation}: cannot read the file ({e.strerror})") from None
        self._frames = [frame for number, line in enumerate(text.split("\n"), 1)
                        if (frame := self._parse(line, number)) is not None]

    def __len__(self):
        return len(self._frames)

    def __iter__(self):
        return (self[i] for i in range(len(self)))

    def __getitem__(self, i):
        number, name, file_mm = self._frames[i]
        image = self.path / "images" / name
        where = f"{self.annotation}:{number}"
        try:
            data = image.read_bytes()
        except OSError as e:
            raise FormatError(f"{where}: {image}: no such file ({e.strerror})") from None
        depth = decode_depth_png(data, f"{where}: {image}")
        if depth.shape != (CAMERA["height"], CAMERA["width"]):
            raise FormatError(f"{where}: {image}: {depth.shape[1]}x{depth.shape[0]}, expected 640x480")
        xyz_m = np.empty((_JOINTS, 3))
        xyz_m[list(HANDS21_TO_CANONICAL)] = file_mm / 1000.0
        return {"name": name, "file": f"images/{name}", "depth": depth, "xyz_m": xyz_m,
                "file_xyz_mm": file_mm, "camera": dict(CAMERA)}

    def _parse(self, line, number):
        fields = line.split()
        if not fields:
            return None
        where = f"{self.annotation}:{number}"
        if len(fields) != 1 + 3 * _JOINTS:
            raise FormatError(f"{where}: {len(fields) - 1} values after the file name, expected "
                              f"{3 * _JOINTS} (21 joints x y z)")
        name = fields[0]
        parts = Path(name).parts
        if Path(name).is_absolute() or ".." in parts or not name.endswith(".png"):
            raise FormatError(f"{where}: file name '{name}', expected a .png path below images/ without '..'")
        try:
            values = np.array([float(v) for v in fields[1:]])
        except ValueError:
            bad = next(v for v in fields[1:] if not _is_number(v))
            raise FormatError(f"{where}: '{bad}' is not a number") from None
        if not np.isfinite(values).all():
            raise FormatError(f"{where}: a joint coordinate is not a finite number")
        return number, name, values.reshape(_JOINTS, 3)


def _is_number(token):
    try:
        float(token)
        return True
    except ValueError:
        return False
