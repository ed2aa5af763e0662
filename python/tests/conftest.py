"""Session fixtures: tiny corpora and files written by the built handforge binary (HANDFORGE_CLI),
so every test reads what handforge itself wrote; nothing is downloaded."""
import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / "assets" / "configs" / "default.json"
FRAMES = 6  # two WebDataset shards of FRAMES_PER_SHARD
FRAMES_PER_SHARD = 4


def run_cli(*args):
    cli = os.environ.get("HANDFORGE_CLI")
    if not cli:
        pytest.fail("HANDFORGE_CLI is not set: point it at the built handforge binary (build/release/handforge)")
    done = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 0, f"handforge {' '.join(map(str, args))} failed:\n{done.stderr}"
    return done.stdout


@pytest.fixture(scope="session")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("handforge")


@pytest.fixture(scope="session")
def native(work):
    out = work / "native"
    run_cli("generate", "--config", CONFIG, "--count", FRAMES, "--out", out, "--quiet")
    return out


@pytest.fixture(scope="session")
def webdataset(work):
    out = work / "webdataset"
    run_cli("generate", "--config", CONFIG, "--count", FRAMES, "--format", "webdataset",
            "--frames-per-shard", FRAMES_PER_SHARD, "--out", out, "--quiet")
    return out


@pytest.fixture(scope="session")
def amodal_native(work):
    out = work / "amodal_native"
    run_cli("generate", "--config", CONFIG, "--count", FRAMES, "--amodal", "--out", out, "--quiet")
    return out


@pytest.fixture(scope="session")
def amodal_webdataset(work):
    out = work / "amodal_webdataset"
    run_cli("generate", "--config", CONFIG, "--count", FRAMES, "--amodal", "--format", "webdataset",
            "--frames-per-shard", FRAMES_PER_SHARD, "--out", out, "--quiet")
    return out


@pytest.fixture(scope="session")
def clean_only(work):
    out = work / "clean_only"
    run_cli("generate", "--config", CONFIG, "--count", 2, "--noise", "none", "--out", out, "--quiet")
    return out


@pytest.fixture(scope="session")
def mean_model(work, native):
    out = work / "mean.hfm"
    run_cli("train", "--kind", "mean-pose", "--data", native, "--out", out, "--quiet")
    return out


@pytest.fixture(scope="session")
def estimates(work, native, mean_model):
    out = work / "live"
    run_cli("run", "--model", mean_model, "--source", f"dir:{native}:30", "--out", out, "--quiet")
    return out / "estimates.jsonl"


@pytest.fixture(scope="session")
def annotations(work, native):
    out = work / "annotate" / "ann.jsonl"
    out.parent.mkdir()
    run_cli("annotate", "fit", "--data", native, "--from-joints", "dataset", "--out", out, "--quiet")
    return out


@pytest.fixture(scope="session")
def simulated_clicks(work, native):
    out = work / "clicks.jsonl"
    run_cli("annotate", "simulate-clicks", "--data", native, "--noise-px", 2, "--every", 1, "--out", out)
    return out


@pytest.fixture(scope="session")
def exported_truth(work, native, mean_model):
    """format -> the dataset's joints as `handforge eval --export-gt` writes them."""
    files = {}
    for name in ("icvl", "nyu", "msra"):
        files[name] = work / f"truth_{name}.txt"
        run_cli("eval", "--model", mean_model, "--data", native, "--export-gt", files[name], "--format", name,
                "--quiet")
    return files


@pytest.fixture
def native_copy(native, tmp_path):
    """A copy of the native corpus that a test may damage."""
    return Path(shutil.copytree(native, tmp_path / "native"))


@pytest.fixture
def webdataset_copy(webdataset, tmp_path):
    return Path(shutil.copytree(webdataset, tmp_path / "webdataset"))


def records(directory):
    """frames.jsonl as plain JSON, read without the package."""
    with open(Path(directory) / "frames.jsonl") as f:
        return [json.loads(line) for line in f]


def png_pixels(path):
    """A PNG's stored values, read without the package (16-bit greyscale arrives as int32)."""
    with Image.open(path) as image:
        return np.array(image).astype(np.int64)
