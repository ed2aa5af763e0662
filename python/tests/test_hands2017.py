"""The HANDS 2017 / BigHand2.2M reader: a corpus exported by handforge reads back as the pixels and
joints handforge wrote; bad input is one FormatError naming the annotation line."""
import shutil

import numpy as np
import pytest
from conftest import run_cli

import handforge


@pytest.fixture(scope="session")
def hands_corpus(work):
    out = work / "hands_native"
    run_cli("generate", "--camera", "hands2017", "--count", 3, "--seed", 4, "--out", out, "--quiet")
    return out


@pytest.fixture(scope="session")
def hands_export(work, hands_corpus):
    out = work / "hands2017"
    run_cli("dataset", "export", hands_corpus, "--format", "hands2017", "--out", out)
    return out


@pytest.fixture
def hands_copy(hands_export, tmp_path):
    return shutil.copytree(hands_export, tmp_path / "hands2017")


def test_frames_are_the_pixels_and_joints_handforge_exported(hands_corpus, hands_export):
    native = list(handforge.Dataset(hands_corpus))
    hands = handforge.Hands2017(hands_export)
    assert len(hands) == len(native) == 3
    for k, (h, n) in enumerate(zip(hands, native)):
        assert h["name"] == f"image_D{k + 1:08d}.png"
        assert np.array_equal(h["depth"], n["depth_noisy"])  # export writes the noisy depth
        np.testing.assert_allclose(h["xyz_m"], n["xyz_m"], rtol=0, atol=1e-6)  # float32 mm in the file
        assert h["camera"]["fx"] == n["camera"]["fx"] == 475.065948
        # The file's order: wrist, then the five MCPs (the thumb's first joint is its CMC).
        np.testing.assert_allclose(h["file_xyz_mm"][2] / 1000.0, n["xyz_m"][5], rtol=0, atol=1e-6)


def test_a_missing_image_names_the_annotation_line(hands_copy):
    (hands_copy / "images" / "image_D00000002.png").unlink()
    hands = handforge.Hands2017(hands_copy)
    assert hands[0]["name"] == "image_D00000001.png"  # the other frames still read
    with pytest.raises(handforge.FormatError, match=r"Training_Annotation\.txt:2: .*image_D00000002\.png: no such file"):
        hands[1]


def test_a_wrong_length_annotation_line_names_the_file_and_line(hands_copy):
    path = hands_copy / "Training_Annotation.txt"
    lines = path.read_text().split("\n")
    lines[2] = lines[2].rsplit("\t", 1)[0]
    path.write_text("\n".join(lines))
    with pytest.raises(handforge.FormatError,
                       match=r"Training_Annotation\.txt:3: 62 values after the file name, expected 63 \(21 joints x y z\)"):
        handforge.Hands2017(hands_copy)
