"""handforge datasets for PyTorch (docs/python.md "Training in PyTorch"). Importing this module
imports torch; the rest of the package does not need it."""
import numpy as np
import torch.utils.data

from handforge.dataset import Dataset


class TorchDataset(torch.utils.data.Dataset):
    """A handforge.Dataset whose frames hold torch tensors instead of numpy arrays (same keys,
    shapes and dtypes, except the uint16 ``amodal`` mask, which becomes int32 with the same values:
    torch before 2.3 has no uint16), for torch.utils.data.DataLoader: its default collate stacks them into
    batches (strings become lists). Frames are read from disk on each access, so DataLoader
    workers (num_workers > 0) each read their own frames.

    transform: optional callable applied to each frame dict (e.g. cropping, augmentation)."""

    def __init__(self, path, transform=None):
        self.frames = Dataset(path)
        self.transform = transform

    def __len__(self):
        return len(self.frames)

    def __getitem__(self, i):
        frame = _tensors(self.frames[i])
        return frame if self.transform is None else self.transform(frame)


def _tensors(value):
    if isinstance(value, np.ndarray):
        return torch.from_numpy(value.astype(np.int32) if value.dtype == np.uint16 else value)
    if isinstance(value, dict):
        return {k: _tensors(v) for k, v in value.items()}
    return value
