"""Reads every NAME.png of a folder with Pillow and compares it with NAME.raw (the expected pixels:
native-endian uint8 or uint16, HEIGHT x WIDTH, both in NAME.txt as "bits width height").
Used by tests/render/png_encoder_test.cpp; prints one line per mismatch, exit status 1 if any."""
import pathlib
import sys

import numpy as np
from PIL import Image

bad = 0
for png in sorted(pathlib.Path(sys.argv[1]).glob("*.png")):
    bits, width, height = (int(x) for x in png.with_suffix(".txt").read_text().split())
    expected = np.fromfile(png.with_suffix(".raw"), dtype=np.uint16 if bits == 16 else np.uint8)
    expected = expected.reshape(height, width)
    with Image.open(png) as image:
        image.verify()  # chunk CRCs and structure
    with Image.open(png) as image:
        pixels = np.array(image).astype(np.int64)
    if pixels.shape != expected.shape or not np.array_equal(pixels, expected.astype(np.int64)):
        print(f"{png.name}: Pillow read {pixels.shape} pixels that differ from the written ones")
        bad += 1
print(f"{len(list(pathlib.Path(sys.argv[1]).glob('*.png')))} PNGs read by Pillow, {bad} differ")
sys.exit(1 if bad else 0)
