"""Training batches from an ``augscope export`` file: every transition (state t, action t, state t+1)
of the originals and accepted augmentations of the train split, shuffled by a seed and stacked into arrays rope [B, P, 3],
grippers [B, 2, 3], action [B, 6], next_rope [B, P, 3]. It needs only numpy and h5py; with torch
installed, wrap the Dataset in torch.utils.data.DataLoader the same way.

    build/augscope batch assets/examples --no-trace --out out/batch
    build/augscope export out/batch --out out/dataset.hdf5
    PYTHONPATH=build/python /usr/bin/python3 python/examples/dataset_batches.py out/dataset.hdf5
"""

import argparse

import numpy as np

import augscope.dataset


def transitions(data):
    """(rope, grippers, action, next_rope) of every transition of every demo, stacked."""
    rope, grippers, action, next_rope = [], [], [], []
    for demo in data:
        if demo["record"]["status"] == "rejected":  # in the file only with --include-rejected
            continue
        rope.append(demo["rope"][:-1])
        grippers.append(demo["grippers"][:-1])
        action.append(demo["actions"])
        next_rope.append(demo["rope"][1:])
    return (np.concatenate(rope), np.concatenate(grippers), np.concatenate(action),
            np.concatenate(next_rope))


def batches(data, batch_size, seed):
    rope, grippers, action, next_rope = transitions(data)
    order = np.random.default_rng(seed).permutation(len(rope))
    for start in range(0, len(order), batch_size):
        pick = order[start:start + batch_size]
        yield {"rope": rope[pick], "grippers": grippers[pick], "action": action[pick],
               "next_rope": next_rope[pick]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dataset")
    parser.add_argument("--filter", default="train")
    parser.add_argument("--batch-size", type=int, default=64)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    data = augscope.dataset.open(args.dataset, filter=args.filter)
    count = 0
    for batch in batches(data, args.batch_size, args.seed):
        count += len(batch["rope"])
    print(f"{len(data)} demos, {count} transitions in batches of {args.batch_size}")


if __name__ == "__main__":
    main()
