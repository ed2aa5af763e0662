"""The PNG kinds of a dataset (docs/formats.md): 16-bit greyscale depth in millimetres, 8-bit
greyscale part labels and the optional 16-bit amodal part masks. The header is checked before decoding (render/image/image_io.cpp
refuses other bit depths too), so an 8-bit file is never read as depth."""
import io
import struct
import zlib

import numpy as np
from PIL import Image

from handforge.errors import FormatError

_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_GREYSCALE = 0  # IHDR colour type
LABEL_COUNT = 19  # values 0..18: background, palm, 15 finger segments, forearm, scene object
# Metres per millimetre as handforge's C++ reader applies it (render/image/image_io.cpp: a float32
# multiply by 0.001f), so that Python and C++ read the same depth bits; mm / 1000 differs in the
# last bit on some values.
M_PER_MM = np.float32(0.001)


def decode_depth_png(data, source):
    """Depth in metres, float32 (H, W): the PNG's millimetres x 0.001 in float32, 0 = no depth."""
    mm = _decode(data, source, 16, "16-bit greyscale (depth, millimetres)")
    return mm.astype(np.float32) * M_PER_MM


def decode_label_png(data, source):
    """Part labels, uint8 (H, W), values 0..18."""
    labels = _decode(data, source, 8, "8-bit greyscale (part labels)")
    if labels.size and labels.max() >= LABEL_COUNT:
        raise FormatError(f"{source}: label value {int(labels.max())}, expected 0..{LABEL_COUNT - 1}")
    return labels


def decode_amodal_png(data, source):
    """Amodal part mask, uint16 (H, W): bit k - 1 set where hand part k (1..16) projects."""
    return _decode(data, source, 16, "16-bit greyscale (amodal part mask)")


def read_depth_png(path):
    """A depth PNG file (dataset depth, annotate and run inputs) in metres, float32 (H, W)."""
    return decode_depth_png(_read(path), str(path))


def read_label_png(path):
    """A part-label PNG file (dataset labels, annotation label maps), uint8 (H, W)."""
    return decode_label_png(_read(path), str(path))


def _read(path):
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError as e:
        raise FormatError(f"{path}: cannot read the file ({e.strerror})") from None


def _decode(data, source, bit_depth, expected):
    if len(data) < 33 or data[:8] != _SIGNATURE or data[12:16] != b"IHDR":
        raise FormatError(f"{source}: not a PNG file, expected {expected}")
    depth, colour = data[24], data[25]
    if depth != bit_depth or colour != _GREYSCALE:
        raise FormatError(f"{source}: PNG of bit depth {depth}, colour type {colour}, expected {expected}")
    width, height = struct.unpack(">II", data[16:24])
    try:
        with Image.open(io.BytesIO(data)) as image:
            image.load()
            pixels = np.array(image)
    except (OSError, SyntaxError, ValueError, EOFError, zlib.error) as e:
        raise FormatError(f"{source}: cannot decode the PNG ({e}), expected {expected}") from None
    if pixels.shape != (height, width):
        raise FormatError(f"{source}: decoded {pixels.shape}, expected {height} x {width} greyscale")
    # Pillow gives 16-bit greyscale as int32 ("I") or uint16 ("I;16"), depending on its version.
    return pixels.astype(np.uint16 if bit_depth == 16 else np.uint8, copy=False)
