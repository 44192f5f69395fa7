"""`augscope export` read with h5py: the robomimic layout's shapes, dtypes and attributes, the
counts of the run's summary, rope arrays equal to the run's JSON to the last bit, the split by
source example, and augscope.dataset (its flat fast path) equal to the per-demo datasets."""

import json
import time

import h5py
import numpy as np
import pytest

import augscope.dataset
from conftest import example_path, run_cli

RECORDINGS = ("draped_engine", "hanging_free", "on_platform")


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    root = tmp_path_factory.mktemp("export")
    for name in RECORDINGS:
        # The paper solver rejects most draws in contact: the file then has both kinds.
        run_cli("augment", example_path(name), "-n", "5", "--no-trace", "--solver", "paper",
                "--out", root / "runs" / name)
    run_cli("export", root / "runs", "--include-rejected", "--valid-fraction", "0.34",
            "--out", root / "data.hdf5")
    runs = {name: json.loads((root / "runs" / name / "augmentations.json").read_text())
            for name in RECORDINGS}
    return root / "data.hdf5", runs


def test_layout_shapes_dtypes_and_attributes(exported):
    path, runs = exported
    with h5py.File(path, "r") as f:
        data = f["data"]
        demos = sorted(data.keys(), key=lambda n: int(n.split("_")[1]))
        assert len(demos) == len(RECORDINGS) * 6
        env = json.loads(data.attrs["env_args"])
        assert env["scene"].endswith("scenes/engine_bay.json")
        assert len(env["scene_fingerprint"]) == 16 and len(env["runs"]) == len(RECORDINGS)
        total = 0
        for name in demos:
            g = data[name]
            n = int(g.attrs["num_samples"])
            total += n
            assert g["obs/rope"].shape == (n, 25, 3) and g["obs/rope"].dtype == np.float64
            assert g["next_obs/rope"].shape == (n, 25, 3)
            assert g["obs/grippers"].shape == (n, 2, 3)
            assert g["obs/joints"].shape == (n, 14)
            names = [n.decode() for n in g["obs/joints"].attrs["joint_names"]]  # bytes (dtype S)
            assert names == list(data.attrs["joint_names"])
            assert g["actions"].shape == (n, 6) and g["actions"].dtype == np.float64
            assert g["dones"][-1] == 1 and g["dones"][:-1].sum() == 0
            # next_obs is obs one state later.
            np.testing.assert_array_equal(g["next_obs/rope"][:-1], g["obs/rope"][1:])
            assert g.attrs["kind"] in ("original", "augmentation")
            if g.attrs["kind"] == "augmentation":
                assert g.attrs["transform"].shape == (4, 4)
                assert g.attrs["tangent"].shape == (6,)
                assert g.attrs["method"] == "optimize" and g.attrs["solver"] == "paper"
                assert g.attrs["status"] in ("accepted", "rejected")
                assert (len(g.attrs["reasons"]) == 0) == (g.attrs["status"] == "accepted")
                for objective in ("target", "bbox", "valid", "occupancy", "delta_min_distance",
                                  "robot"):
                    assert np.isfinite(g.attrs["cost_" + objective])
        assert data.attrs["total"] == total


def test_counts_equal_the_runs_and_ropes_equal_their_json(exported):
    path, runs = exported
    accepted = sum(a["status"] == "accepted" for r in runs.values() for a in r["augmentations"])
    rejected = sum(a["status"] == "rejected" for r in runs.values() for a in r["augmentations"])
    assert rejected > 0, "the paper solver should reject some draws in contact"
    with h5py.File(path, "r") as f:
        masks = {k: [n.decode() for n in f["mask"][k][()]] for k in f["mask"]}
        assert len(masks["accepted"]) == accepted and len(masks["rejected"]) == rejected
        assert len(masks["original"]) == len(RECORDINGS)
        compared = 0
        for name in masks["accepted"] + masks["rejected"]:
            g = f["data"][name]
            run = runs[g.attrs["example"]]
            aug = run["augmentations"][int(g.attrs["augmentation_index"])]
            assert aug["status"] == g.attrs["status"]
            assert aug["seed"] == int(g.attrs["seed"])
            # Row-major 4x4; the run's reader re-orthonormalizes R, hence not bit-equal.
            np.testing.assert_allclose(g.attrs["transform"], np.array(aug["final"]), rtol=0,
                                       atol=1e-12)
            rope = np.array([s["rope"] for s in aug["example"]["states"]])
            stored = np.concatenate([g["obs/rope"][()], g["next_obs/rope"][-1:]])
            assert np.array_equal(rope, stored)  # to the last bit
            compared += 1
        assert compared == accepted + rejected


def test_split_keeps_each_example_on_one_side(exported):
    path, _ = exported
    with h5py.File(path, "r") as f:
        side = {}
        for key in ("train", "valid"):
            names = [n.decode() for n in f["mask"][key][()]]
            assert names, key
            for n in names:
                side.setdefault(f["data"][n].attrs["example"], set()).add(key)
    assert len(side) == len(RECORDINGS)
    assert all(len(keys) == 1 for keys in side.values())


def test_reader_equals_the_per_demo_datasets_and_is_fast(exported):
    path, _ = exported
    data = augscope.dataset.open(path, filter="all")
    assert len(data) == len(RECORDINGS) * 6
    with h5py.File(path, "r") as f:
        for demo in data:
            g = f["data"][demo["name"]]
            np.testing.assert_array_equal(demo["rope"][:-1], g["obs/rope"][()])
            np.testing.assert_array_equal(demo["joints"][1:], g["next_obs/joints"][()])
            np.testing.assert_array_equal(demo["actions"], g["actions"][()])
            assert demo["record"]["status"] == g.attrs["status"]
    accepted = augscope.dataset.open(path)
    assert len(accepted) == sum(d["record"]["status"] == "accepted" for d in data)
    with pytest.raises(ValueError, match="filter 'nope'"):
        augscope.dataset.open(path, filter="nope")
    # Read speed, reported (machines are too noisy for a timed assertion).
    start = time.perf_counter()
    items = sum(len(d["rope"]) > 0 for _ in range(200) for d in data)
    rate = items / (time.perf_counter() - start)
    print(f"augscope.dataset: {rate:,.0f} demos/s")
    assert items == 200 * len(data)
