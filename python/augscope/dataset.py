"""augscope.dataset: reads the HDF5 files of ``augscope export`` (robomimic layout) with h5py.

    import augscope.dataset
    data = augscope.dataset.open("out/dataset.hdf5", filter="accepted")
    len(data)                      # demos that pass the filter
    demo = data[0]
    demo["rope"].shape             # (T, P, 3) float64, every recorded state
    demo["actions"].shape          # (T-1, 6): commanded left xyz, right xyz
    demo["record"]["reasons"]      # why it was rejected (empty when accepted)

filter is a key of the file's mask/ group (original, accepted, rejected, train, valid) or "all".
The whole file is read once through its flat/ arrays, so indexing costs no file access; each item
holds numpy views into those arrays. ``Dataset`` has ``__len__`` and ``__getitem__`` the way a
PyTorch Dataset does, without needing torch (python/examples/dataset_batches.py batches it).
"""

import json

import h5py
import numpy as np

FILTERS = ("all", "original", "accepted", "rejected", "train", "valid")

__all__ = ["Dataset", "open", "FILTERS"]


class Dataset:
    """The demos of one export that pass a filter, as numpy arrays plus each demo's record.

    Item i is a dict: name (demo_<k>), rope [T, P, 3], grippers [T, 2, 3], joints [T, J] (order:
    joint_names), actions [T-1, 6], record (the demo's attributes: kind, source, example,
    augmentation_index, attempt, seed, method, solver, status, reasons, transform [4x4], tangent,
    weighted_costs, resim_error, label). env_args is the file's data/ env_args (scene, its
    fingerprint, the augscope version, the runs' settings)."""

    def __init__(self, path, filter="accepted"):
        if filter not in FILTERS:
            raise ValueError(f"{path}: filter {filter!r}, expected one of {', '.join(FILTERS)}")
        with h5py.File(path, "r") as f:
            flat = f["flat"]
            self._rope = flat["rope"][()]
            self._grippers = flat["grippers"][()]
            self._joints = flat["joints"][()]
            self._actions = flat["actions"][()]
            self._state_offsets = flat["state_offsets"][()]
            self._action_offsets = flat["action_offsets"][()]
            self._records = json.loads(flat["demos_json"][0].decode("utf-8"))
            data = f["data"]
            self.env_args = json.loads(data.attrs["env_args"])
            self.joint_names = [str(n) for n in data.attrs["joint_names"]]
            self.masks = {key: [int(n.decode("utf-8").split("_")[1]) for n in f["mask"][key][()]]
                          for key in f["mask"]}
        self.path = path
        self.filter = filter
        if filter == "all":
            self.indices = np.arange(len(self._records))
        else:
            self.indices = np.asarray(self.masks.get(filter, []), dtype=np.int64)

    def __len__(self):
        return len(self.indices)

    def __getitem__(self, i):
        k = int(self.indices[i])
        s0, s1 = self._state_offsets[k], self._state_offsets[k + 1]
        a0, a1 = self._action_offsets[k], self._action_offsets[k + 1]
        return {"name": f"demo_{k}",
                "rope": self._rope[s0:s1],
                "grippers": self._grippers[s0:s1],
                "joints": self._joints[s0:s1],
                "actions": self._actions[a0:a1],
                "record": self._records[k]}

    def __iter__(self):
        return (self[i] for i in range(len(self)))

    def __repr__(self):
        return f"<augscope.dataset.Dataset {self.path!r} filter={self.filter!r}: {len(self)} demos>"


def open(path, filter="accepted"):  # noqa: A001 (the name the issue and h5py users expect)
    """The demos of an ``augscope export`` file that pass `filter` (see Dataset)."""
    if not isinstance(path, (str, bytes)) and not hasattr(path, "__fspath__"):
        raise TypeError(f"path must be a file name, got {type(path).__name__}")
    return Dataset(path, filter)

