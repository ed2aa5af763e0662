"""The files around a corpus: annotation and estimate records read as handforge wrote them; clicks
and u v d predictions written byte for byte as handforge writes them."""
import json
import random

import numpy as np
import pytest
from conftest import FRAMES, records

import handforge
from handforge.skeleton import ANGLE_NAMES, JOINT_NAMES


def json_lines(path):
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def test_annotations_are_read_as_annotate_fit_wrote_them(annotations):
    read = handforge.read_annotations(annotations)
    written = json_lines(annotations)
    assert len(read) == len(written) == FRAMES
    for r, j in zip(read, written):
        assert (r["frame"], r["index"], r["source"], r["track"]) == (j["frame"], j["index"], "joints", None)
        assert np.array_equal(r["xyz_m"], np.array(j["xyz_m"])) and np.array_equal(r["uvd"], np.array(j["uvd"]))
        assert r["pose"]["angles_rad"].tolist() == [j["pose"]["angles_rad"][a] for a in ANGLE_NAMES]
        assert r["energy"] == j["energy"] and r["clicks"] == j["clicks"] and r["nn"] == j["nn"]
        assert (r["flags"], r["warnings"], r["labels"]) == (j["flags"], j["warnings"], j["labels"])
        labels = handforge.read_label_png(annotations.parent / r["labels"])
        assert labels.shape == (240, 320) and labels.max() > 0


def test_annotations_are_fits_of_their_own_frames(annotations, native):
    # IK to the dataset's own joints (--from-joints dataset): each record's joints are nearest to
    # those of the frame it names, and its uvd is their projection through the dataset camera.
    frames = list(handforge.Dataset(native))
    camera = frames[0]["camera"]
    for r in handforge.read_annotations(annotations):
        distances = [np.linalg.norm(r["xyz_m"] - f["xyz_m"], axis=1).mean() for f in frames]
        assert frames[int(np.argmin(distances))]["id"] == r["frame"]
        x, y, z = r["xyz_m"].T
        np.testing.assert_allclose(r["uvd"][:, 0], camera["fx"] * x / z + camera["cx"], rtol=0, atol=1e-6)
        np.testing.assert_allclose(r["uvd"][:, 2], 1000.0 * z, rtol=1e-9)


def test_a_wrong_length_annotation_line_names_the_file_and_line(annotations, tmp_path):
    lines = annotations.read_text().splitlines()
    bad = json.loads(lines[2])
    bad["xyz_m"] = bad["xyz_m"][:20]
    lines[2] = json.dumps(bad)
    path = tmp_path / "ann.jsonl"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(handforge.FormatError, match=r"ann\.jsonl:3: xyz_m: expected 21 \[x, y, z\] triples"):
        handforge.read_annotations(path)


def test_estimates_are_read_as_handforge_run_wrote_them(estimates):
    read = handforge.read_estimates(estimates)
    written = json_lines(estimates)
    assert len(read) == len(written) > 0
    for r, j in zip(read, written):
        assert (r["index"], r["name"], r["found"], r["latency_ms"]) == (j["index"], j["name"], j["found"], j["latency_ms"])
        if j["found"]:
            assert np.array_equal(r["xyz_m"], np.array(j["xyz_m"]))
            assert np.array_equal(r["confidence"], np.array(j["confidence"], dtype=float), equal_nan=True)
        else:
            assert "xyz_m" not in r


def test_a_wrong_length_estimate_line_names_the_file_and_line(estimates, tmp_path):
    lines = estimates.read_text().splitlines()
    bad = json.loads(lines[0])
    bad.update(found=True, xyz_m=[[0.0, 0.0, 0.3]] * 22, confidence=[1.0] * 21)
    lines[0] = json.dumps(bad)
    path = tmp_path / "estimates.jsonl"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(handforge.FormatError, match=r"estimates\.jsonl:1: xyz_m: expected 21 \[x, y, z\] triples"):
        handforge.read_estimates(path)


def test_clicks_are_written_as_handforge_writes_them(simulated_clicks, tmp_path):
    # The simulated clicks handforge wrote, given back in another spelling: frames by index, joints
    # by index and in shuffled order, numpy numbers; the file must come out byte for byte the same.
    rng = random.Random(1)
    frames = []
    for line in json_lines(simulated_clicks):
        clicks = [{"joint": JOINT_NAMES.index(c["joint"]), "u": np.float64(c["u"]), "v": c["v"],
                   "visible": np.bool_(c["visible"])} for c in line["clicks"]]
        rng.shuffle(clicks)
        frames.append({"frame": int(line["frame"]), "clicks": clicks})
    out = tmp_path / "clicks.jsonl"
    handforge.write_clicks(out, frames)
    assert out.read_bytes() == simulated_clicks.read_bytes()


@pytest.mark.parametrize("click, message", [
    ({"joint": "indx_tip", "u": 1.0, "v": 2.0, "visible": True},
     r"frames\[1\]: clicks\[1\]\.joint 'indx_tip': expected a joint name"),
    ({"joint": 0, "u": 1.0, "v": 2.0, "visible": True}, r"frames\[1\]: clicks\[1\]\.joint wrist: clicked twice"),
    ({"joint": 3, "u": float("nan"), "v": 2.0, "visible": True},
     r"frames\[1\]: clicks\[1\]\.u nan: expected a finite number"),
    ({"joint": 3, "u": 1.0, "v": 2.0, "visible": 1}, r"frames\[1\]: clicks\[1\]\.visible 1: expected True or False"),
])
def test_bad_clicks_are_refused_and_nothing_is_written(tmp_path, click, message):
    out = tmp_path / "clicks.jsonl"
    frames = [{"frame": 0, "clicks": []},
              {"frame": "00000001", "clicks": [{"joint": "wrist", "u": 5.0, "v": 6.0, "visible": False}, click]}]
    with pytest.raises(handforge.FormatError, match=message):
        handforge.write_clicks(out, frames)
    assert not out.exists() and not list(tmp_path.iterdir())


def test_a_frame_clicked_twice_is_refused(tmp_path):
    with pytest.raises(handforge.FormatError, match=r"frames\[1\]: frame 00000004: given twice"):
        handforge.write_clicks(tmp_path / "c.jsonl", [{"frame": 4, "clicks": []}, {"frame": "00000004", "clicks": []}])


@pytest.mark.parametrize("name", ["icvl", "nyu", "msra"])
def test_predictions_are_written_as_handforge_eval_exports_them(native, exported_truth, tmp_path, name):
    # The dataset's joints as predictions: the file must equal `handforge eval --export-gt` byte for
    # byte (the joint set mapping, the format's intrinsics, three decimals, the depth file names).
    ds = handforge.Dataset(native)
    out = tmp_path / f"{name}.txt"
    handforge.write_predictions(out, [frame["xyz_m"] for frame in ds], name,
                                names=[r["files"]["depth"] for r in records(native)])
    assert out.read_bytes() == exported_truth[name].read_bytes()


def test_a_frame_without_an_estimate_is_written_as_zeros(native, tmp_path):
    ds = handforge.Dataset(native)
    out = tmp_path / "pred.txt"
    handforge.write_predictions(out, [ds[0]["xyz_m"], None], "nyu")
    lines = out.read_text().splitlines()
    assert len(lines[0].split()) == len(lines[1].split()) == 3 * 14
    assert set(lines[1].split()) == {"0.000"} and "0.000 0.000 0.000" not in lines[0]


def test_a_wrong_length_prediction_is_refused(native, tmp_path):
    xyz = handforge.Dataset(native)[0]["xyz_m"]
    with pytest.raises(handforge.FormatError, match=r"pred\.txt: frame 1: expected 21 \[x, y, z\] joints \(m\), got 16 rows"):
        handforge.write_predictions(tmp_path / "pred.txt", [xyz, xyz[:16]], "icvl")
    with pytest.raises(handforge.FormatError, match=r"pred\.txt: frame 0: name '12': expected one token that is not a number"):
        handforge.write_predictions(tmp_path / "pred.txt", [xyz], "icvl", names=["12"])
    assert not (tmp_path / "pred.txt").exists()
