"""Scene.augment equals `augscope augment` for the same seed (every status, reason, seed,
transform, cost and point, and the written files byte for byte apart from timings), for a path
and for numpy arrays; bad input raises InputError with the CLI's message."""

import json

import numpy as np
import pytest

import augscope
from conftest import SCENE, cli_error, example_path, run_cli

OBJECTIVES = ["target", "bbox", "valid", "occupancy", "delta_min_distance", "robot"]


def without_timing(path):
    doc = json.loads(path.read_text())
    doc.pop("timing")
    return doc


@pytest.mark.parametrize("name,n,seed,method,attempts", [
    ("hanging_free", 4, 7, "optimize", 1),
    ("draped_engine", 3, 2, "gaussian", 2),
])
def test_results_equal_the_cli(scene, tmp_path, name, n, seed, method, attempts):
    cli_out, py_out = tmp_path / "cli", tmp_path / "py"
    run_cli("augment", example_path(name), "--scene", SCENE, "-n", n, "--seed", seed, "--method",
            method, "--attempts", attempts, "--no-trace", "--out", cli_out)
    aug = scene.augment(example_path(name), n=n, seed=seed, method=method, attempts=attempts,
                        out=py_out)

    cli = json.loads((cli_out / "augmentations.json").read_text())
    assert aug.name == cli["example"] and len(aug) == n
    for i, a in enumerate(cli["augmentations"]):
        assert aug.status[i] == a["status"]
        assert aug.reasons[i] == a["reasons"]
        assert aug.accepted[i] == (a["status"] == "accepted")
        assert (aug.index[i], aug.attempt[i], aug.seed[i]) == (a["index"], a["attempt"], a["seed"])
        assert np.array_equal(aug.transform[i], np.array(a["final"]))
        assert np.array_equal(aug.target[i], np.array(a["target"]))
        assert np.array_equal(aug.tangent[i], np.array(a["tangent"]))
        for k in OBJECTIVES:
            assert aug.costs[k][i] == a["costs"][k], k
            assert aug.weighted_costs[k][i] == a["weighted_costs"][k], k
        states = a["example"]["states"]
        assert np.array_equal(aug.rope[i], np.array([s["rope"] for s in states]))
        assert np.array_equal(aug.grippers[i], np.array([s["grippers"] for s in states]))
        names = aug.joint_names
        assert np.array_equal(aug.joints[i], np.array([[s["joints"][j] for j in names]
                                                       for s in states]))
        assert np.array_equal(aug.actions[i],
                              np.array([x["grippers"] for x in a["example"]["actions"]]))
    # The files out= writes are the CLI's.
    assert sorted(p.name for p in py_out.iterdir()) == sorted(p.name for p in cli_out.iterdir())
    assert without_timing(py_out / "augmentations.json") == without_timing(
        cli_out / "augmentations.json")
    for f in cli_out.iterdir():
        if f.name != "augmentations.json":
            assert (py_out / f.name).read_bytes() == f.read_bytes(), f.name


def test_arrays_give_the_results_of_the_file(scene):
    doc = json.loads(open(example_path("on_platform")).read())
    names = sorted(doc["states"][0]["joints"])
    arrays = {
        "name": doc["name"],
        "rope": np.array([s["rope"] for s in doc["states"]]),
        "grippers": np.array([s["grippers"] for s in doc["states"]]),
        "joints": np.array([[s["joints"][j] for j in names] for s in doc["states"]]),
        "joint_names": names,
        "actions": np.array([a["grippers"] for a in doc["actions"]]),
    }
    from_arrays = scene.augment(arrays, n=3, seed=11).results()
    from_file = scene.augment(example_path("on_platform"), n=3, seed=11).results()
    assert from_arrays.keys() == from_file.keys()
    for key, value in from_file.items():
        if isinstance(value, np.ndarray):
            assert np.array_equal(from_arrays[key], value), key
        elif isinstance(value, dict):
            for k in value:
                assert np.array_equal(from_arrays[key][k], value[k]), (key, k)
        else:
            assert from_arrays[key] == value, key
    assert from_file["rope"].shape == (3, arrays["rope"].shape[0], 25, 3)
    assert from_file["rope"].flags["C_CONTIGUOUS"] and from_file["rope"].flags["OWNDATA"]


def test_errors_carry_the_cli_messages(scene, tmp_path):
    with pytest.raises(augscope.InputError) as e:
        scene.augment("assets/examples/missing.json", n=1)
    assert str(e.value) == cli_error("augment", "assets/examples/missing.json", "--scene", SCENE,
                                     "--out", tmp_path / "x")
    with pytest.raises(augscope.InputError) as e:
        scene.augment(example_path("hanging_free"), n=0)
    assert str(e.value) == cli_error("augment", example_path("hanging_free"), "-n", "0", "--out",
                                     tmp_path / "x")
    with pytest.raises(augscope.InputError) as e:
        scene.augment(example_path("hanging_free"), method="noise")
    assert str(e.value) == cli_error("augment", example_path("hanging_free"), "--method",
                                     "noise", "--out", tmp_path / "x")
    with pytest.raises(augscope.InputError) as e:
        augscope.Scene.load("scenes/none.json")
    assert str(e.value) == cli_error("augment", example_path("hanging_free"), "--scene",
                                     "scenes/none.json", "--out", tmp_path / "x")
    assert isinstance(e.value, ValueError)
    assert not (tmp_path / "x").exists()


def test_bad_arrays_name_the_array(scene):
    rope = np.zeros((3, 24, 3))
    with pytest.raises(augscope.InputError, match=r"rope has shape \(3, 24, 3\), expected"):
        scene.augment({"name": "bad", "rope": rope, "grippers": np.zeros((3, 2, 3)),
                       "actions": np.zeros((2, 2, 3))})
    rope = np.zeros((3, 25, 3))
    rope[1, 4, 2] = np.nan
    with pytest.raises(augscope.InputError, match="rope has non-finite values"):
        scene.augment({"name": "bad", "rope": rope, "grippers": np.zeros((3, 2, 3)),
                       "actions": np.zeros((2, 2, 3))})


def test_sdf_values_and_gradients(scene):
    doc = json.loads(open(example_path("hanging_free")).read())
    rope = np.array(doc["states"][0]["rope"])
    values, gradients = scene.sdf(rope)
    assert values.shape == (25,) and gradients.shape == (25, 3)
    # The simulator recorded the rope's smallest SDF before adding its jitter (label.jitter m).
    recorded = doc["label"]["states"][0]["min_sdf"]
    assert abs(values.min() - recorded) <= 2 * doc["label"]["jitter"]
    # Gradients match central differences of the values (trilinear: exact inside one cell, so
    # keep h far below the 1 cm voxel; 1e-6 leaves ~1e-7 rounding of the float grid values).
    h = 1e-6
    for axis in range(3):
        step = np.zeros(3)
        step[axis] = h
        numeric = (scene.sdf(rope + step)[0] - scene.sdf(rope - step)[0]) / (2 * h)
        assert np.allclose(numeric, gradients[:, axis], atol=1e-3), axis
    # Far above the bay the distance is large and points up.
    value, gradient = scene.sdf([0.0, 0.0, 5.0])
    assert value > 3.0 and gradient[2] > 0.9
    with pytest.raises(augscope.InputError, match=r"expected \(N, 3\)"):
        scene.sdf(np.zeros((4, 2)))


def test_a_scene_pickles_as_its_file(scene):
    import pickle
    copy = pickle.loads(pickle.dumps(scene))
    assert copy.file == scene.file and copy is not scene
    a = copy.augment(example_path("hanging_free"), n=2, seed=5).results()
    b = scene.augment(example_path("hanging_free"), n=2, seed=5).results()
    assert np.array_equal(a["transform"], b["transform"]) and a["status"] == b["status"]


def test_slices_equal_the_whole_run(scene):
    whole = scene.augment(example_path("snagged_tank"), n=5, seed=8).results()
    parts = [scene.augment(example_path("snagged_tank"), n=k, seed=8, start=s)
             for s, k in ((0, 2), (2, 1), (3, 2))]
    joined = augscope.Augmentations.concatenate(parts).results()
    for key, value in whole.items():
        if isinstance(value, np.ndarray):
            assert np.array_equal(joined[key], value) and joined[key].dtype == value.dtype, key
        elif isinstance(value, dict):
            assert all(np.array_equal(joined[key][k], value[k]) for k in value), key
        else:
            assert joined[key] == value, key
    with pytest.raises(augscope.InputError, match="needs start=0"):
        scene.augment(example_path("snagged_tank"), n=1, start=1, out="unused")


def test_read_trace_gives_the_runs_transforms(tmp_path):
    out = tmp_path / "run"
    run_cli("augment", example_path("draped_engine"), "--scene", SCENE, "-n", 3, "--seed", 4,
            "--out", out)
    doc = json.loads((out / "augmentations.json").read_text())
    header, trace = augscope.read_trace(out / "trace.bin")
    assert header["augmentations"] == 3
    assert trace["R"].shape == (header["steps"], 3, 3) and trace["R"].dtype == np.float64
    c = np.array(doc["moved_points"]["centroid"])
    for a, entry in enumerate(doc["augmentations"]):
        rows = augscope.trace_steps(trace, a)
        assert rows.stop - rows.start == entry["trace_steps"] >= 4
        phases = [augscope.trace_file.PHASES[p] for p in trace["phase"][rows]]
        assert phases[0] == "target" and phases[-2:] == ["ik", "check"]
        R, t = trace["R"][rows.stop - 1], trace["t"][rows.stop - 1]
        assert np.allclose(R @ R.T, np.eye(3), atol=1e-12)
        # The last step is the solved X: the JSON's world matrix [R, c + t − R c].
        final = np.array(entry["final"])
        assert np.allclose(final[:3, :3], R, atol=1e-14)
        assert np.allclose(final[:3, 3], c + t - R @ c, atol=1e-14)
        target = np.array(entry["target"])
        assert np.allclose(target[:3, :3], trace["target_R"][a], atol=1e-14)
    rows = (out / "trace.csv").read_text().splitlines()[1:]
    assert len(rows) == header["steps"]
    sizes = np.array([float(r.split(",")[-1]) for r in rows])
    assert np.allclose(sizes, trace["step_size"], rtol=1e-9)
