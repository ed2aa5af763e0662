"""The Python blocks of docs/python.md run as written, on files handforge wrote, and read what
handforge wrote."""
import json
import os
import re
import shutil

import numpy as np
import pytest
from conftest import REPO, png_pixels, records

DOC = REPO / "docs" / "python.md"


def python_blocks():
    return re.findall(r"^```python\n(.*?)^```", DOC.read_text(), flags=re.DOTALL | re.MULTILINE)


@pytest.fixture
def doc_folder(tmp_path, monkeypatch, native, annotations, estimates):
    """The working folder the blocks expect: corpus/, ann.jsonl with ann.labels/, live/estimates.jsonl."""
    os.symlink(native, tmp_path / "corpus")
    shutil.copy(annotations, tmp_path / "ann.jsonl")
    shutil.copytree(annotations.parent / "ann.labels", tmp_path / "ann.labels")
    (tmp_path / "live").mkdir()
    shutil.copy(estimates, tmp_path / "live" / "estimates.jsonl")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def run_block(number):
    blocks = python_blocks()
    assert len(blocks) == 2, "each Python block of docs/python.md needs a test here"
    namespace = {"__name__": "__docs__"}
    exec(compile(blocks[number], f"{DOC}:block {number + 1}", "exec"), namespace)
    return namespace


def test_the_training_loop_reads_the_pixels_and_joints_handforge_wrote(doc_folder, native):
    pytest.importorskip("torch")
    batch = run_block(0)["batch"]
    written = records(native)
    for k, index in enumerate(batch["index"].tolist()):
        record = written[index]
        assert batch["id"][k] == record["id"]
        for key in ("depth", "depth_noisy"):
            mm = png_pixels(native / record["files"][key])
            assert np.array_equal(batch[key][k].numpy(), mm.astype(np.float32) * np.float32(0.001))
        assert np.array_equal(batch["labels"][k].numpy(), png_pixels(native / record["files"]["label"]))
        assert np.array_equal(batch["xyz_m"][k].numpy(), np.array(record["joints"]["xyz_m"]))


def test_the_files_example_writes_what_handforge_reads(doc_folder, native, exported_truth, capsys):
    run_block(1)
    printed = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in printed[:-1]] == [r["id"] for r in records(native)]
    assert all(line.endswith(" (240, 320)") for line in printed[:-1])
    assert re.fullmatch(r"\d+ of \d+ frames with a hand", printed[-1])
    assert (doc_folder / "pred_icvl.txt").read_bytes() == exported_truth["icvl"].read_bytes()
    assert json.loads((doc_folder / "clicks.jsonl").read_text()) == {
        "clicks": [{"joint": "wrist", "u": 151.0, "v": 180.5, "visible": True},
                   {"joint": "index_tip", "u": 140.2, "v": 61.0, "visible": False}],
        "frame": "00000000"}
