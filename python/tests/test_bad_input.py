"""Bad input gives one FormatError naming the file and line (or tar member, or byte), never a
silently wrong value."""
import io
import json
import os
import re
import shutil
import tarfile

import numpy as np
import pytest
from PIL import Image

import handforge


def rewrite_line(path, number, edit):
    """Replaces the JSON object on 1-based line `number` of a JSONL file by edit(object)."""
    lines = path.read_text().splitlines()
    lines[number - 1] = json.dumps(edit(json.loads(lines[number - 1])))
    path.write_text("\n".join(lines) + "\n")


def test_format_error_is_a_value_error():
    assert issubclass(handforge.FormatError, ValueError)


def test_a_missing_png_names_the_record_and_the_file(native_copy):
    os.remove(native_copy / "depth" / "00000003.png")
    ds = handforge.Dataset(native_copy)
    assert ds[2]["index"] == 2  # the other frames still read
    with pytest.raises(handforge.FormatError, match=r"frames\.jsonl:4: files\.depth 'depth/00000003\.png': no such file"):
        ds[3]


def test_a_missing_member_names_the_tar_and_the_record(webdataset_copy):
    shard = webdataset_copy / "shard-000000.tar"
    with tarfile.open(shard) as tar:
        members = [(m, tar.extractfile(m).read()) for m in tar.getmembers()]
    os.remove(shard)
    with tarfile.open(shard, "w", format=tarfile.USTAR_FORMAT) as tar:
        for member, data in members:
            if member.name != "00000001.label.png":
                tar.addfile(member, io.BytesIO(data))
    ds = handforge.Dataset(webdataset_copy)
    assert "labels" in ds[0]
    with pytest.raises(handforge.FormatError,
                       match=r"shard-000000\.tar: 00000001\.json: files\.label '00000001\.label\.png': no such member"):
        ds[1]


@pytest.mark.parametrize("cut", ["in_member", "at_header"])
def test_a_truncated_tar_names_the_file_and_byte(webdataset_copy, cut):
    shard = webdataset_copy / "shard-000001.tar"  # frames 4 and 5
    data = shard.read_bytes()
    # in_member: inside the first member's data; at_header: after that member, before the next header.
    size = 512 + 100 if cut == "in_member" else 512 + (int(data[124:135], 8) + 511) // 512 * 512
    shard.write_bytes(data[:size])
    ds = handforge.Dataset(webdataset_copy)
    assert ds[3]["index"] == 3  # the first shard is intact
    expected = (r"shard-000001\.tar: byte 0: member size beyond the end of the file" if cut == "in_member"
                else rf"shard-000001\.tar: truncated archive at byte {size}, expected a header")
    with pytest.raises(handforge.FormatError, match=expected):
        ds[4]


@pytest.mark.parametrize("where", ["parent", "absolute"])
def test_a_path_outside_the_dataset_folder_is_refused(native_copy, tmp_path, where):
    outside = tmp_path / "outside.png"
    shutil.copy(native_copy / "depth" / "00000001.png", outside)  # a valid PNG: it must not be read
    name = "../outside.png" if where == "parent" else str(outside)
    rewrite_line(native_copy / "frames.jsonl", 2, lambda r: {**r, "files": {**r["files"], "depth": name}})
    ds = handforge.Dataset(native_copy)
    with pytest.raises(handforge.FormatError,
                       match=rf"frames\.jsonl:2: files\.depth '{re.escape(name)}': expected a path inside the dataset folder"):
        ds[1]


def test_a_record_with_the_wrong_number_of_joints_names_the_line(native_copy):
    rewrite_line(native_copy / "frames.jsonl", 5,
                 lambda r: {**r, "joints": {**r["joints"], "uvd": r["joints"]["uvd"][:20]}})
    with pytest.raises(handforge.FormatError, match=r"frames\.jsonl:5: joints\.uvd: expected 21 \[x, y, z\] triples"):
        handforge.Dataset(native_copy)[4]


def test_a_record_out_of_order_names_the_line(native_copy):
    path = native_copy / "frames.jsonl"
    lines = path.read_text().splitlines(keepends=True)
    lines[1], lines[2] = lines[2], lines[1]
    path.write_text("".join(lines))
    with pytest.raises(handforge.FormatError, match=r"frames\.jsonl:2: id, index: expected frame 1"):
        handforge.Dataset(native_copy)[1]


def test_invalid_json_names_the_line(native_copy):
    path = native_copy / "frames.jsonl"
    lines = path.read_text().splitlines(keepends=True)
    lines[2] = lines[2][: len(lines[2]) // 2] + "\n"
    path.write_text("".join(lines))
    with pytest.raises(handforge.FormatError, match=r"frames\.jsonl:3: invalid JSON"):
        handforge.Dataset(native_copy)[2]


def test_a_missing_line_is_found_when_opening(native_copy):
    path = native_copy / "frames.jsonl"
    path.write_text("".join(path.read_text().splitlines(keepends=True)[:-1]))
    with pytest.raises(handforge.FormatError, match=r"frames\.jsonl: 5 lines, expected 6 \(dataset\.json frames \[0, 6\)\)"):
        handforge.Dataset(native_copy)


def test_a_folder_without_dataset_json_is_not_a_dataset(tmp_path):
    with pytest.raises(handforge.FormatError, match=r"dataset\.json: no such file \(not a finished handforge dataset\)"):
        handforge.Dataset(tmp_path)


def test_a_truncated_png_names_the_file(native_copy):
    png = native_copy / "depth" / "00000002.noisy.png"
    png.write_bytes(png.read_bytes()[:200])
    with pytest.raises(handforge.FormatError, match=r"depth/00000002\.noisy\.png: cannot decode the PNG"):
        handforge.Dataset(native_copy)[2]


def test_an_8_bit_png_is_not_read_as_depth(native_copy):
    png = native_copy / "depth" / "00000000.png"
    Image.fromarray(np.full((240, 320), 7, np.uint8)).save(png)
    with pytest.raises(handforge.FormatError,
                       match=r"depth/00000000\.png: PNG of bit depth 8, colour type 0, expected 16-bit greyscale"):
        handforge.Dataset(native_copy)[0]


def test_an_image_of_another_size_names_the_file(native_copy):
    png = native_copy / "label" / "00000000.png"
    Image.fromarray(np.zeros((24, 32), np.uint8)).save(png)
    with pytest.raises(handforge.FormatError, match=r"label/00000000\.png: 32 x 24 pixels, expected the dataset camera's 320 x 240"):
        handforge.Dataset(native_copy)[0]


def test_a_label_out_of_range_names_the_file(native_copy):
    png = native_copy / "label" / "00000001.png"
    Image.fromarray(np.full((240, 320), 19, np.uint8)).save(png)
    with pytest.raises(handforge.FormatError, match=r"label/00000001\.png: label value 19, expected 0\.\.18"):
        handforge.Dataset(native_copy)[1]
