"""Reads trace.bin, the compact trace of a run (format augscope.trace, version 1; augment/README.md).

Per step it holds the exact transform X (R, t), phase, indices and step size; per augmentation the
exact target. Costs and contributions are recomputed from X by `augscope render`, `inspect`,
`export-web`; trace.csv has the costs per step.

    from augscope import read_trace
    header, trace = read_trace("out/trace.bin")
    trace["R"].shape                       # (N, 3, 3), float64, every bit the solver had
    steps = trace_steps(trace, 0)          # rows of augmentation 0
"""

import json
import zlib

import numpy as np

PHASES = ("target", "descent", "ik", "check")


def read_trace(path):
    """The header (dict) and the columns (dict of numpy arrays) of a trace.bin."""
    with open(path, "rb") as f:
        raw = f.read()
    if raw[:8] != b"AUGTRACE":
        raise ValueError(f"{path}: is not an augscope trace (it does not start with AUGTRACE)")
    n = int.from_bytes(raw[8:12], "little")
    header = json.loads(raw[12:12 + n])
    if header.get("format") != "augscope.trace" or header.get("version") != 1:
        raise ValueError(f"{path}: is not an augscope.trace of version 1")
    body = zlib.decompress(raw[12 + n:])
    at, columns = 0, {}
    for c in header["columns"]:
        dtype, shape = np.dtype(c["dtype"]), tuple(c["shape"])
        size = int(np.prod(shape)) * dtype.itemsize
        planes = np.frombuffer(body, np.uint8, size, at).reshape(dtype.itemsize, -1)
        columns[c["name"]] = planes.T.copy().view(dtype).reshape(shape)  # undo the byte shuffle
        at += size
    if at != len(body):
        raise ValueError(f"{path}: has {len(body) - at} bytes beyond its columns")
    return header, columns


def trace_steps(columns, augmentation):
    """The slice of per-step rows that belong to one augmentation (its position in the run)."""
    first = np.concatenate([[0], np.cumsum(columns["steps"], dtype=np.int64)])
    return slice(int(first[augmentation]), int(first[augmentation + 1]))
