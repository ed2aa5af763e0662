"""Amodal part masks (`generate --amodal`, docs/formats.md): read as handforge wrote them, from the
native folder and from tar shards, consistent with the visible labels."""
import numpy as np
import pytest
from conftest import png_pixels, records

import handforge


def test_amodal_is_the_png_and_holds_every_visible_parts_bit(amodal_native):
    ds = handforge.Dataset(amodal_native)
    hidden = 0
    for frame, record in zip(ds, records(amodal_native)):
        amodal, labels = frame["amodal"], frame["labels"]
        assert amodal.dtype == np.uint16 and amodal.shape == labels.shape
        assert np.array_equal(amodal, png_pixels(amodal_native / record["files"]["amodal"]))
        parts = handforge.amodal_parts(amodal)
        assert parts.shape == labels.shape + (handforge.AMODAL_PART_COUNT,) and parts.dtype == bool
        for part in range(1, handforge.AMODAL_PART_COUNT + 1):
            visible = labels == part
            assert parts[..., part - 1][visible].all()  # bit part - 1 wherever the part is seen
            hidden += int((parts[..., part - 1] & ~visible).sum())
        assert not amodal[frame["depth"] == 0].any()  # no ray crossing a part missed the hand
    assert hidden > 0  # some part is hidden behind another somewhere in the corpus


def test_native_and_webdataset_amodal_masks_are_identical(amodal_native, amodal_webdataset):
    for a, b in zip(handforge.Dataset(amodal_native), handforge.Dataset(amodal_webdataset)):
        assert np.array_equal(a["amodal"], b["amodal"])


def test_the_other_images_are_those_of_a_run_without_amodal(amodal_native, native):
    for a, b in zip(handforge.Dataset(amodal_native), handforge.Dataset(native)):
        assert "amodal" not in b
        for key in ("depth", "depth_noisy", "labels", "xyz_m"):
            assert np.array_equal(a[key], b[key])


def test_a_missing_amodal_png_names_the_record_and_the_file(amodal_native, tmp_path):
    import shutil
    copy = shutil.copytree(amodal_native, tmp_path / "amodal")
    (copy / "amodal" / "00000001.png").unlink()
    with pytest.raises(handforge.FormatError, match=r"frames.jsonl:2: files.amodal 'amodal/00000001.png'"):
        handforge.Dataset(copy)[1]


def test_the_torch_adapter_passes_amodal_through(amodal_webdataset):
    torch = pytest.importorskip("torch")
    from handforge.torch import TorchDataset
    frames, tensors = handforge.Dataset(amodal_webdataset), TorchDataset(amodal_webdataset)
    batch = next(iter(torch.utils.data.DataLoader(tensors, batch_size=2)))
    assert batch["amodal"].dtype == torch.int32 and batch["amodal"].shape[1:] == (240, 320)
    for k in range(2):
        assert np.array_equal(batch["amodal"][k].numpy(), frames[k]["amodal"])
    assert np.array_equal(handforge.amodal_parts(batch["amodal"]).numpy(), handforge.amodal_parts(
        np.stack([frames[0]["amodal"], frames[1]["amodal"]])))
