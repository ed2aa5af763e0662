"""handforge.Dataset reads exactly what `handforge generate` wrote, in both layouts."""
import json

import numpy as np
import pytest
from conftest import FRAMES, png_pixels, records

import handforge
from handforge.skeleton import ANGLE_NAMES, FINGER_NAMES


def test_depth_is_the_png_millimetres_over_1000(native):
    ds = handforge.Dataset(native)
    for frame, record in zip(ds, records(native)):
        for key, file in (("depth", record["files"]["depth"]), ("depth_noisy", record["files"]["depth_noisy"])):
            mm = png_pixels(native / file)
            assert frame[key].dtype == np.float32
            # Bit for bit what handforge's C++ reader computes: float32(mm) * 0.001f.
            assert np.array_equal(frame[key], mm.astype(np.float32) * np.float32(0.001))
            assert np.array_equal(np.rint(frame[key].astype(np.float64) * 1000.0), mm)
        assert np.unique(frame["depth"]).size > 10  # a hand in front of the background, not a constant image


def test_labels_are_the_label_png(native):
    ds = handforge.Dataset(native)
    for frame, record in zip(ds, records(native)):
        assert frame["labels"].dtype == np.uint8
        assert np.array_equal(frame["labels"], png_pixels(native / record["files"]["label"]))
        assert set(np.unique(frame["labels"])) - {0} <= set(range(1, 19))
        assert (frame["labels"] > 0).sum() == (frame["depth"][frame["labels"] > 0] > 0).sum()  # labels lie on depth


def test_joints_and_parameters_are_those_of_frames_jsonl(native):
    ds = handforge.Dataset(native)
    for frame, record in zip(ds, records(native)):
        assert frame["id"] == record["id"] and frame["index"] == record["index"]
        assert np.array_equal(frame["xyz_m"], np.array(record["joints"]["xyz_m"]))
        assert np.array_equal(frame["uvd"], np.array(record["joints"]["uvd"]))
        assert frame["visible"].tolist() == record["joints"]["visible"]
        pose, shape = record["pose"], record["shape"]
        assert frame["pose"]["angles_rad"].tolist() == [pose["angles_rad"][a] for a in ANGLE_NAMES]
        assert frame["pose"]["rotation_wxyz"].tolist() == pose["rotation_wxyz"]
        assert frame["pose"]["translation_m"].tolist() == pose["translation_m"]
        assert frame["shape"]["finger_length_delta_m"].tolist() == [shape["finger_length_delta_m"][f]
                                                                    for f in FINGER_NAMES]
        assert frame["shape"]["hand_length_m"] == shape["hand_length_m"]
        assert frame["shape"]["side"] == shape["side"]
        assert frame["view"] == record["view"]
        assert ds.record(frame["index"]) == record


def test_uvd_is_the_projection_of_xyz_through_the_camera(native):
    ds = handforge.Dataset(native)
    info = json.loads((native / "dataset.json").read_text())
    camera = {k: info["camera"][k] for k in ("fx", "fy", "cx", "cy", "width", "height")}
    for frame in ds:
        assert frame["camera"] == camera
        x, y, z = frame["xyz_m"].T
        u, v, d = frame["uvd"].T
        np.testing.assert_allclose(u, camera["fx"] * x / z + camera["cx"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(v, camera["fy"] * y / z + camera["cy"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(d, 1000.0 * z, rtol=1e-12)
        # The wrist is where the pose puts it.
        assert np.array_equal(frame["xyz_m"][0], frame["pose"]["translation_m"])


def test_native_and_webdataset_readings_of_one_run_are_identical(native, webdataset):
    a, b = handforge.Dataset(native), handforge.Dataset(webdataset)
    assert (a.layout, b.layout) == ("native", "webdataset")
    assert len(a) == len(b) == FRAMES
    assert len(list(webdataset.glob("shard-*.tar"))) == 2  # frames of both shards are read
    for fa, fb in zip(a, b):
        assert fa.keys() == fb.keys()
        for key in fa:
            if isinstance(fa[key], np.ndarray):
                assert fa[key].dtype == fb[key].dtype and np.array_equal(fa[key], fb[key]), key
        assert fa["pose"]["angles_rad"].tolist() == fb["pose"]["angles_rad"].tolist()
        assert (fa["view"], fa["camera"], fa["id"]) == (fb["view"], fb["camera"], fb["id"])
    # The records differ only in naming files (paths in the folder, members in the tar).
    for i in range(FRAMES):
        ra, rb = a.record(i), b.record(i)
        assert ra.pop("files")["depth"] == f"depth/{ra['id']}.png"
        assert rb.pop("files")["depth"] == f"{rb['id']}.depth.png"
        assert ra == rb


def test_indexing_and_iteration(native):
    ds = handforge.Dataset(native)
    assert len(ds) == FRAMES
    assert [f["index"] for f in ds] == list(range(FRAMES))
    assert ds[-1]["id"] == ds[FRAMES - 1]["id"] == handforge.frame_id(FRAMES - 1)
    assert ds[np.int64(2)]["index"] == 2
    for bad in (FRAMES, -FRAMES - 1):
        with pytest.raises(IndexError):
            ds[bad]
    with pytest.raises(TypeError):
        ds[1.5]


def test_a_dataset_without_noise_has_no_noisy_depth(clean_only):
    ds = handforge.Dataset(clean_only)
    assert len(ds) == 2
    for frame in ds:
        assert "depth_noisy" not in frame
        assert {"depth", "labels", "xyz_m", "pose"} <= frame.keys()


def test_frames_of_a_corpus_have_the_same_keys(native):
    # DataLoader's default collate needs that.
    keys = [frame.keys() for frame in handforge.Dataset(native)]
    assert all(k == keys[0] for k in keys)
