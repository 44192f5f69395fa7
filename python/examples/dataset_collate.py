"""Augmenting a batch inside a PyTorch-style Dataset / collate loop.

Each item of the dataset is one recording augmented on the fly with augscope (a seed per epoch, so
epochs differ but every run is reproducible), cut into transitions (state t, action t, state t+1)
of its accepted augmentations, so recordings of different lengths mix; collate stacks the
transitions of a batch into arrays: rope [B, 25, 3], action [B, 2, 3], next_rope [B, 25, 3], ... It needs only numpy; when torch
is installed the batches become torch tensors through torch.utils.data.DataLoader.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/dataset_collate.py
"""

import argparse
import glob
import os

import numpy as np

import augscope

try:
    import torch
    from torch.utils.data import DataLoader, Dataset
except ImportError:  # plain numpy: the same protocol without torch
    torch = None
    Dataset = object


class AugmentedRecordings(Dataset):
    """Item i: the transitions of the accepted augmentations of recording i, as arrays."""

    def __init__(self, scene_file, recordings, n=4, seed=0, epoch=0):
        self.scene_file, self.recordings, self.n, self.seed, self.epoch = (
            scene_file, recordings, n, seed, epoch)
        self._scene = None  # loaded lazily, once per process (DataLoader workers fork)

    def __len__(self):
        return len(self.recordings)

    def __getitem__(self, i):
        if self._scene is None:
            self._scene = augscope.Scene.load(self.scene_file)
        aug = self._scene.augment(self.recordings[i], n=self.n,
                                  seed=self.seed + 1000003 * self.epoch)
        keep = aug.accepted
        rope, grippers, joints = aug.rope[keep], aug.grippers[keep], aug.joints[keep]
        flat = lambda a: a.reshape(-1, *a.shape[2:])  # [accepted, T-1, ...] -> [transitions, ...]
        return {"rope": flat(rope[:, :-1]), "grippers": flat(grippers[:, :-1]),
                "joints": flat(joints[:, :-1]), "action": flat(aug.actions[keep]),
                "next_rope": flat(rope[:, 1:])}


def collate(items):
    """Stacks the transitions of every item along the first axis."""
    batch = {k: np.concatenate([item[k] for item in items]) for k in items[0]}
    if torch is not None:
        batch = {k: torch.from_numpy(v) for k, v in batch.items()}
    return batch


def batches(dataset, batch_size):
    if torch is not None:
        yield from DataLoader(dataset, batch_size=batch_size, collate_fn=collate)
        return
    for start in range(0, len(dataset), batch_size):
        yield collate([dataset[i] for i in range(start, min(start + batch_size, len(dataset)))])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", default="scenes/engine_bay.json")
    parser.add_argument("--examples", default="assets/examples")
    parser.add_argument("--n", type=int, default=4, help="augmentations per recording")
    parser.add_argument("--batch", type=int, default=2, help="recordings per batch")
    parser.add_argument("--max-examples", type=int, default=0)
    args = parser.parse_args()
    recordings = sorted(glob.glob(os.path.join(args.examples, "*.json")))
    if args.max_examples:
        recordings = recordings[:args.max_examples]
    dataset = AugmentedRecordings(args.scene, recordings, n=args.n)
    for b, batch in enumerate(batches(dataset, args.batch)):
        # A training step would go here; we print the shapes.
        print(f"batch {b}: rope {tuple(batch['rope'].shape)}, "
              f"action {tuple(batch['action'].shape)}, next_rope {tuple(batch['next_rope'].shape)}"
              f", joints {tuple(batch['joints'].shape)} ({'torch' if torch is not None else 'numpy'})")


if __name__ == "__main__":
    main()
