"""Read handforge's corpora in Python (docs/python.md).

    import handforge
    ds = handforge.Dataset("out/corpus")      # native folder or WebDataset shards
    frame = ds[0]                             # dict: depth (m, float32), labels, xyz_m, uvd, ...

handforge.Hands2017(path) reads a HANDS 2017 / BigHand2.2M training folder.
handforge.torch wraps a Dataset for torch.utils.data.DataLoader (imports torch).
"""
from handforge.annotations import read_annotations
from handforge.clicks import write_clicks
from handforge.dataset import AMODAL_PART_COUNT, Dataset, amodal_parts
from handforge.errors import FormatError
from handforge.estimates import read_estimates
from handforge.hands2017 import Hands2017
from handforge.png import read_depth_png, read_label_png
from handforge.predictions import PUBLIC_FORMATS, write_predictions
from handforge.skeleton import ANGLE_NAMES, FINGER_NAMES, JOINT_NAMES, frame_id

__all__ = [
    "AMODAL_PART_COUNT", "ANGLE_NAMES", "FINGER_NAMES", "JOINT_NAMES", "PUBLIC_FORMATS", "Dataset", "FormatError", "Hands2017",
    "amodal_parts", "frame_id", "read_annotations", "read_depth_png", "read_estimates", "read_label_png",
    "write_clicks", "write_predictions",
]
