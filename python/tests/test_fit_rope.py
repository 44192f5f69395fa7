"""Scene.fit_rope and Scene.fit_cloud: the same fit as `augscope fit-rope`, byte for byte, on the
synthetic depth-camera clouds of tools/synthetic_clouds; against the true ropes they were drawn
from; on a cloud made here in numpy (an oracle independent of the C++ cloud generator); bad
input."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import augscope
from conftest import example_path, run_cli

SYNTHETIC_CLOUDS = os.environ.get("AUGSCOPE_SYNTHETIC_CLOUDS", "build/tools/synthetic_clouds")


def true_ropes(name):
    with open(example_path(name)) as f:
        return np.array([s["rope"] for s in json.load(f)["states"]])


@pytest.fixture(scope="module")
def raw(tmp_path_factory):
    """The raw recording of draped_engine (2,000 points per state, 5% outliers, seed 5)."""
    folder = tmp_path_factory.mktemp("raw")
    subprocess.run([SYNTHETIC_CLOUDS, example_path("draped_engine"), "--out", str(folder),
                    "--seed", "5"], check=True, capture_output=True)
    return folder / "draped_engine.json"


def test_fit_rope_writes_the_commands_bytes_and_recovers_the_true_rope(scene, raw, tmp_path):
    run_cli("fit-rope", raw, "--out", tmp_path / "cli/draped_engine.json")
    fits = scene.fit_rope(raw, out=tmp_path / "py/draped_engine.json")
    assert (tmp_path / "py/draped_engine.json").read_bytes() == \
        (tmp_path / "cli/draped_engine.json").read_bytes()
    assert len(fits) == 4 and fits.rope.shape == (4, 25, 3) and fits.rejected == []
    assert fits.rope.tolist() == [s["rope"] for s in fits.recording["states"]]
    error = np.linalg.norm(fits.rope - true_ropes("draped_engine"), axis=2)
    assert error.mean(axis=1).max() <= 0.005 and error.max() <= 0.015, error
    assert np.all(fits.coverage > 0.8) and np.all(np.abs(fits.stretch - 1) < 0.05)
    assert not fits.from_prior[0]  # the first state has no previous fit
    # The walks from the two grippers agree within the scene's threshold, as the recording says.
    assert fits.walk_disagreement.shape == (4,) and np.all(fits.walk_disagreement < 0.02)
    assert fits.walk_disagreement.tolist() == \
        [s["walk_disagreement"] for s in fits.recording["fit"]["states"]]
    assert all(o.ndim == 2 and o.shape[1] == 2 for o in fits.occluded)
    assert sum(len(o) for o in fits.occluded) >= 1  # the clouds have gaps of 4 to 8 cm
    assert all(len(k) == n for k, n in zip(fits.kept, fits.cloud_points))


def test_fit_rope_is_the_same_for_every_thread_count(scene, raw):
    assert scene.fit_rope(raw, threads=1).recording_json == \
        scene.fit_rope(raw, threads=2).recording_json


def test_fitted_recording_augments(scene, raw):
    aug = scene.augment(scene.fit_rope(raw).recording, n=2, seed=0)
    assert aug.rope.shape == (2, 4, 25, 3) and len(aug.status) == 2


def read_pcd(path):
    """An ASCII PCD's points (the files synthetic_clouds writes: an 11-line header, x y z)."""
    lines = pathlib.Path(path).read_text().splitlines()
    assert lines[10] == "DATA ascii", lines[10]
    return np.loadtxt(lines[11:], dtype=np.float32).astype(np.float64)


def test_fit_cloud_is_fit_ropes_first_state(scene, raw):
    with open(raw) as f:
        state = json.load(f)["states"][0]
    cloud = read_pcd(raw.parent / state["rope"]["cloud"])
    joints = [state["joints"][name] for name in scene.joint_names]
    one = scene.fit_cloud(cloud, state["grippers"], joints=joints)
    fits = scene.fit_rope(raw)
    assert np.array_equal(one["rope"], fits.rope[0])
    assert one["residual_mean"] == fits.residual_mean[0] and one["coverage"] == fits.coverage[0]
    # With the first state's fit as prior, the second state's cloud gives fit_rope's second state.
    second = json.load(open(raw))["states"][1]
    two = scene.fit_cloud(read_pcd(raw.parent / second["rope"]["cloud"]), second["grippers"],
                          joints=[second["joints"][n] for n in scene.joint_names],
                          prior=one["rope"])
    assert np.array_equal(two["rope"], fits.rope[1])


def tube_cloud(rope, rng, radius=0.01, per_segment=80, sigma=0.002):
    """Points on the surface of the rope's tube with Gaussian noise, in a random order."""
    points = []
    for a, b in zip(rope[:-1], rope[1:]):
        axis = (b - a) / np.linalg.norm(b - a)
        u = np.cross(axis, [0.0, 0.0, 1.0] if abs(axis[2]) < 0.9 else [1.0, 0.0, 0.0])
        u /= np.linalg.norm(u)
        v = np.cross(axis, u)
        t = rng.uniform(0, 1, per_segment)[:, None]
        phi = rng.uniform(0, 2 * np.pi, per_segment)[:, None]
        points.append(a + t * (b - a) + radius * (np.cos(phi) * u + np.sin(phi) * v))
    cloud = np.concatenate(points) + rng.normal(0, sigma, (len(rope) - 1) * per_segment * 3).reshape(-1, 3)
    return cloud[rng.permutation(len(cloud))]


@pytest.mark.parametrize("name", ["draped_engine", "draped_engine_seed7", "hanging_above_engine",
                                  "hanging_free", "on_platform", "on_platform_push",
                                  "snagged_pulley", "snagged_tank", "under_engine_pull"])
def test_fit_cloud_recovers_a_numpy_tube(scene, name):
    with open(example_path(name)) as f:
        recording = json.load(f)
    rng = np.random.default_rng(3)
    prior, fitted = None, 0
    for state in recording["states"]:
        truth = np.array(state["rope"])
        joints = [state["joints"][n] for n in scene.joint_names] if "joints" in state else None
        fit = scene.fit_cloud(tube_cloud(truth, rng), state["grippers"], joints=joints, prior=prior)
        error = np.linalg.norm(fit["rope"] - truth, axis=1)
        assert error.mean() <= 0.005 and error.max() <= 0.015, (name, error)
        prior, fitted = fit["rope"], fitted + 1
    assert fitted == len(recording["states"]) >= 3


def test_fit_cloud_bad_input(scene):
    rope = true_ropes("draped_engine")[0]
    grippers = [rope[0], rope[-1]]
    cloud = tube_cloud(rope, np.random.default_rng(0))
    nan = cloud.copy()
    nan[7, 1] = np.nan
    with pytest.raises(augscope.InputError, match=r"^frame 12: point 7 is not finite$"):
        scene.fit_cloud(nan, grippers, label="frame 12")
    with pytest.raises(augscope.InputError, match=r"cloud has shape \(10, 2\), expected \(N, 3\)"):
        scene.fit_cloud(np.zeros((10, 2)), grippers)
    with pytest.raises(augscope.InputError, match=r"expected 2 \(left, right\)"):
        scene.fit_cloud(cloud, [rope[0]])
    with pytest.raises(augscope.InputError, match=r"prior has 3 points"):
        scene.fit_cloud(cloud, grippers, prior=rope[:3])
    with pytest.raises(augscope.InputError, match=r"^cloud: "):
        scene.fit_cloud(np.zeros((0, 3)), grippers)
    with pytest.raises(augscope.InputError, match=r"^cloud: "):
        scene.fit_cloud(cloud + [5.0, 0.0, 0.0], grippers)  # far from both grippers
    with pytest.raises(augscope.InputError, match=r"joints, the robot has"):
        scene.fit_cloud(cloud, grippers, joints=[0.0, 1.0])
