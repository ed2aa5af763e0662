"""handforge.torch: the same frames as tensors, batched by a DataLoader (skipped without torch)."""
import numpy as np
import pytest

torch = pytest.importorskip("torch")
import handforge  # noqa: E402
from handforge.torch import TorchDataset  # noqa: E402


def test_frames_are_the_dataset_frames_as_tensors(webdataset):
    frames, tensors = handforge.Dataset(webdataset), TorchDataset(webdataset)
    assert len(tensors) == len(frames)
    for i in range(len(frames)):
        a, b = frames[i], tensors[i]
        assert a.keys() == b.keys()
        for key in ("depth", "depth_noisy", "labels", "xyz_m", "uvd", "visible"):
            assert isinstance(b[key], torch.Tensor)
            assert np.array_equal(b[key].numpy(), a[key]) and b[key].numpy().dtype == a[key].dtype
        assert np.array_equal(b["pose"]["angles_rad"].numpy(), a["pose"]["angles_rad"])


def test_a_dataloader_with_workers_batches_every_frame_once(native):
    frames = handforge.Dataset(native)
    loader = torch.utils.data.DataLoader(TorchDataset(native), batch_size=4, shuffle=True, num_workers=2,
                                         generator=torch.Generator().manual_seed(0))
    seen = []
    for batch in loader:
        assert batch["depth"].dtype == torch.float32 and batch["depth"].shape[1:] == (240, 320)
        assert batch["xyz_m"].shape[1:] == (21, 3) and batch["camera"]["fx"].shape == batch["index"].shape
        for k, index in enumerate(batch["index"].tolist()):
            assert np.array_equal(batch["depth"][k].numpy(), frames[index]["depth"])
            assert batch["id"][k] == frames[index]["id"]
        seen += batch["index"].tolist()
    assert sorted(seen) == list(range(len(frames)))


def test_a_transform_sees_each_frame(native):
    ds = TorchDataset(native, transform=lambda f: f["depth"].max())
    assert ds[1] == torch.from_numpy(handforge.Dataset(native)[1]["depth"]).max()
