"""augscope: optimization-based data augmentation of rope-manipulation recordings, in-process.

The compiled core (augscope._augscope) runs the same code as the ``augscope`` command line, so
``Scene.load(s).augment(e, n=25, seed=0)`` gives exactly what ``augscope augment e --scene s -n 25
--seed 0`` writes. Heavy calls release the GIL; bad input raises ``augscope.InputError`` (a
``ValueError``) with the command line's one-line message.

    import augscope
    scene = augscope.Scene.load("scenes/engine_bay.json")
    aug = scene.augment("assets/examples/draped_engine.json", n=25, seed=0)
    aug.rope.shape            # (25, T, 25, 3); aug.accepted, aug.reasons, aug.transform, aug.costs
    values, gradients = scene.sdf(aug.rope[0, 0])
    image = augscope.render(run="out/run", layout="objectives", aug="accepted")  # HxWx3 uint8
    fits = scene.fit_rope("out/raw/draped_engine.json")  # depth-camera clouds -> ordered ropes
    aug = scene.augment(fits.recording, n=25, seed=0)     # as `augscope fit-rope`, then augment
"""

import json
import os

import numpy as np

from . import _augscope
from ._augscope import InputError, __version__, read_image
from .trace_file import read_trace, trace_steps


def __getattr__(name):
    # augscope.dataset (h5py) loads on first use, so `import augscope` does not need h5py.
    if name == "dataset":
        import importlib
        return importlib.import_module(".dataset", __name__)
    raise AttributeError(f"module 'augscope' has no attribute {name!r}")


__all__ = ["Scene", "Augmentations", "RopeFits", "InputError", "recording", "render", "render_png",
           "evaluate", "read_image", "read_trace", "trace_steps", "__version__"]


class Augmentations:
    """The augmentations of one example, as numpy arrays (n = number of augmentations).

    name: the example's name;
    rope [n, T, P, 3], grippers [n, T, 2, 3], joints [n, T, J] (order: joint_names),
    actions [n, T-1, 2, 3]; status (list of "accepted"/"rejected"), accepted [n] bool, reasons
    (list of lists of str); transform and target [n, 4, 4] world-frame matrices (p' = M p),
    tangent and target_tangent [n, 6] ([t; omega] about the centroid); costs and weighted_costs:
    {objective: [n]} for target, bbox, valid, occupancy, delta_min_distance, robot; index,
    attempt, seed [n]; seconds [n] and total_seconds (timings, the only fields that vary between
    identical runs)."""

    def __init__(self, fields):
        fields = dict(fields)
        self.name = fields.pop("example")  # the example's name (seeds derive from it)
        self.__dict__.update(fields)

    def __len__(self):
        return len(self.status)

    def __repr__(self):
        return (f"<Augmentations of {self.name!r}: {len(self)} augmentations, "
                f"{int(self.accepted.sum())} accepted>")

    def example(self, i):
        """Augmentation i as a dict of arrays (rope, grippers, joints, actions, joint_names)."""
        return {"name": f"{self.name}_aug_{int(self.index[i]):03d}", "rope": self.rope[i],
                "grippers": self.grippers[i], "joints": self.joints[i],
                "actions": self.actions[i], "joint_names": list(self.joint_names)}

    @staticmethod
    def concatenate(parts):
        """One Augmentations from slices of one run (Scene.augment(..., start=)) in order."""
        first = parts[0]
        fields = {"example": first.name, "joint_names": first.joint_names,
                  "total_seconds": sum(p.total_seconds for p in parts)}
        for key, value in first.__dict__.items():
            if key in fields or key == "name":
                continue
            if isinstance(value, np.ndarray):
                fields[key] = np.concatenate([p.__dict__[key] for p in parts])
            elif isinstance(value, dict):
                fields[key] = {k: np.concatenate([p.__dict__[key][k] for p in parts])
                               for k in value}
            else:
                fields[key] = [x for p in parts for x in p.__dict__[key]]
        return Augmentations(fields)

    def results(self):
        """Everything but the timings, for comparing runs."""
        return {k: v for k, v in self.__dict__.items() if k not in ("seconds", "total_seconds")}


class RopeFits:
    """A raw recording fitted as `augscope fit-rope` fits it (T states, P rope points).

    rope [T, P, 3]: the ordered rope points, gripper 0 to gripper 1; residual_mean, residual_max
    [T] (metres, cloud to fitted curve), coverage [T] (share of the curve with cloud points within
    1 cm), stretch [T] (curve length / rope length), walk_disagreement [T] (metres along the curve
    between where the walks from the two grippers put the same point), cloud_points and
    raw_points [T] (points the fit saw, of the cloud's), from_prior [T] (the previous state's fit
    won); occluded: per state an [K, 2] array of arc-length spans (metres from point 0) with no
    cloud point near, bridged by the fit; kept: per state the rope's points the filter kept
    [M, 3]; rejections: per state the scene's fit thresholds it passes (empty: within them);
    cloud_names: as the raw recording names them; recording: the fitted recording (a dict,
    scenes/README.md format, diagnostics under "fit"), which Scene.augment takes;
    recording_json: its text, byte for byte the file `augscope fit-rope --out` writes."""

    def __init__(self, fields):
        states = fields["states"]
        self.rope = np.stack([s["rope"] for s in states])
        for key in ("residual_mean", "residual_max", "coverage", "stretch", "walk_disagreement"):
            setattr(self, key, np.array([s[key] for s in states], dtype=np.float64))
        for key in ("cloud_points", "raw_points"):
            setattr(self, key, np.array([s[key] for s in states], dtype=np.int64))
        self.from_prior = np.array([s["from_prior"] for s in states], dtype=bool)
        self.occluded = [s["occluded"] for s in states]
        self.kept = [s["kept"] for s in states]
        self.rejections = [list(s["rejections"]) for s in states]
        self.cloud_names = list(fields["cloud_names"])
        self.recording_json = fields["recording_json"]
        self.recording = json.loads(self.recording_json)

    def __len__(self):
        return len(self.rejections)

    @property
    def rejected(self):
        """The indices of the states beyond the scene's fit thresholds."""
        return [k for k, r in enumerate(self.rejections) if r]

    def __repr__(self):
        return (f"<RopeFits of {self.recording.get('name')!r}: {len(self)} states, "
                f"{len(self.rejected)} rejected>")


def _array(example, key, shape, where):
    value = np.asarray(example[key], dtype=np.float64)
    if value.ndim != len(shape) or any(s is not None and s != d for s, d in zip(shape, value.shape)):
        want = "(" + ", ".join("?" if s is None else str(s) for s in shape) + ")"
        raise InputError(f"{where}: {key} has shape {value.shape}, expected {want}")
    if not np.all(np.isfinite(value)):
        raise InputError(f"{where}: {key} has non-finite values")
    return value


def recording(example, scene_file="", rope_points=25):
    """A recording (scenes/README.md format) from a dict of numpy arrays:
    name, rope [T, P, 3], grippers [T, 2, 3], actions [T-1, 2, 3], optionally joints [T, J] with
    joint_names, and label. A dict that already has "states" is returned as it is."""
    if "states" in example:
        return dict(example)
    name = str(example.get("name", "example"))
    where = f"example '{name}'"
    for key in ("rope", "grippers", "actions"):
        if key not in example:
            raise InputError(f"{where}: has no '{key}' array")
    rope = _array(example, "rope", (None, rope_points, 3), where)
    states = rope.shape[0]
    grippers = _array(example, "grippers", (states, 2, 3), where)
    actions = _array(example, "actions", (states - 1, 2, 3), where)
    joint_names = list(example.get("joint_names") or [])
    joints = None
    if example.get("joints") is not None and (joint_names or np.size(example["joints"])):
        joints = _array(example, "joints", (states, len(joint_names)), where)
    doc = {"format": "augscope.recording", "version": 1, "name": name, "scene": str(scene_file),
           "states": [], "actions": [{"grippers": a.tolist()} for a in actions]}
    for t in range(states):
        state = {"rope": rope[t].tolist(), "grippers": grippers[t].tolist()}
        if joints is not None:
            state["joints"] = dict(zip(joint_names, joints[t].tolist()))
        doc["states"].append(state)
    if example.get("label") is not None:
        doc["label"] = example["label"]
    return doc


class Scene:
    """A loaded scene (meshes, signed distance field, robot), shared by all calls on it."""

    def __init__(self, native, cache=None):
        self._native = native
        self._cache = cache

    @classmethod
    def load(cls, path, cache=None):
        """Loads a scene file; the SDF comes from the cache (cache, $AUGSCOPE_CACHE or
        ~/.cache/augscope) or is built once."""
        cache = None if cache is None else os.fspath(cache)
        return cls(_augscope.NativeScene.load(os.fspath(path), cache or ""), cache)

    def __reduce__(self):
        # Pickled as its file: a process that unpickles it (a Dask worker) loads the scene itself.
        return (Scene.load, (self.file, self._cache))

    @property
    def file(self):
        return self._native.file

    @property
    def rope_points(self):
        return self._native.rope_points

    @property
    def rope_radius(self):
        return self._native.rope_radius

    @property
    def joint_names(self):
        return self._native.joint_names

    def augment(self, example, n=25, seed=0, method="optimize", attempts=1, trace=False,
                out=None, start=0):
        """Augments one example: a recording file (path) or a dict of numpy arrays (see
        recording()). Seeds derive from (seed, example name, index, attempt), as in the CLI.
        out: also write augmentations.json, aug_NNN.json, trace.bin and trace.csv there, as `augscope
        augment --out` does (trace=True records the step-by-step trace for render()).
        start: compute augmentations start..start+n-1 only, equal to that slice of a whole run
        (for splitting one example's work; needs out=None)."""
        out = "" if out is None else os.fspath(out)
        if isinstance(example, (str, os.PathLike)):
            fields = self._native.augment_file(os.fspath(example), n, seed, method, attempts,
                                               trace, out, start)
        else:
            doc = recording(example, self.file, self.rope_points)
            fields = self._native.augment_recording(json.dumps(doc, allow_nan=False),
                                                    str(doc.get("name", "example")), n, seed,
                                                    method, attempts, trace, out, start)
        return Augmentations(fields)

    def fit_rope(self, raw, threads=0, out=None, allow_rejected=False):
        """Fits a raw recording (states with "rope": {"cloud": "FILE.pcd"}) as `augscope fit-rope`
        does: the same filter, exclusion, fit and diagnostics, the same output for every thread
        count. Returns RopeFits. out: also write the fitted recording there (through a temporary
        file), refused with InputError when a state is beyond the scene's fit thresholds unless
        allow_rejected. A cloud without a rope raises InputError naming the file and state."""
        out = None if out is None else os.fspath(out)
        fits = RopeFits(_augscope.fit_rope(self._native, os.fspath(raw), threads, out or ""))
        if out is not None:
            if fits.rejected and not allow_rejected:
                raise InputError(f"{os.fspath(raw)}: {len(fits.rejected)} of {len(fits)} states "
                                 "rejected, nothing written (allow_rejected=True writes them)")
            parent = os.path.dirname(os.path.abspath(out))
            os.makedirs(parent, exist_ok=True)
            _write_atomically(out, fits.recording_json.encode())
        return fits

    def fit_cloud(self, cloud, grippers, joints=None, prior=None, label="cloud"):
        """Fits one depth-camera cloud [N, 3] (world frame, metres) held by grippers [2, 3] (left,
        right): the method of fit_rope for one state. joints: the robot's joints in joint_names
        order (default: its home posture), for dropping points on the gripper links; prior: the
        previous frame's fitted points [P, 3]. Returns a dict: rope [P, 3], kept [M, 3],
        residual_mean, residual_max, coverage, stretch, walk_disagreement, cloud_points, raw_points,
        from_prior,
        occluded [K, 2], rejections."""
        joints = [] if joints is None else [float(q) for q in np.asarray(joints).ravel()]
        prior = None if prior is None else np.asarray(prior, dtype=np.float64)
        return _augscope.fit_cloud(self._native, np.asarray(cloud, dtype=np.float64),
                                   np.asarray(grippers, dtype=np.float64), joints, prior,
                                   str(label))

    def sdf(self, points):
        """Signed distances [N] (metres, negative inside) and their gradients [N, 3] at points
        [N, 3] (or one point [3])."""
        p = np.asarray(points, dtype=np.float64)
        if p.ndim == 1:
            values, gradients = self._native.sdf(p.reshape(1, -1))
            return values[0], gradients[0]
        return self._native.sdf(p)


def _render_kwargs(run, kwargs):
    kwargs["run"] = os.fspath(run)
    for key in ("scene", "example", "cache"):
        if kwargs.get(key) is not None:
            kwargs[key] = os.fspath(kwargs[key])
    return kwargs


def render(run, **options):
    """A figure of an augmentation run (augmentations.json or its folder) as an HxWx3 RGB uint8
    array. Options are those of `augscope render` with underscores: layout ("step",
    "objectives", "progress", "sheet"), aug (index, "accepted", "rejected"), step, steps, max,
    camera, azimuth, elevation, distance, size ("WxH"), scale, samples (1: FXAA-smoothed, the
    default; 4: multisampled), fxaa (False: raw edges at 1 sample), transparent (then HxWx4 RGBA),
    objectives, sdf_slice, sdf_range, rope/robot/original/target/workspace (False hides), xray
    (False hides the rope's occluded parts), contacts (True marks contact points and support
    normals), cloud (True: a fitted recording's depth clouds and the spans the fit bridged),
    arrows_depth_tested, robot_state, arrow_length, arrow_scale ("auto" or
    "absolute:M"), inset ("off", "auto", "top", "side", "front"), scene, example, cache."""
    return _augscope.render(**_render_kwargs(run, options))


def render_png(run, out=None, **options):
    """The PNG bytes `augscope render RUN ... --out F.png` writes (provenance included); with
    out=PATH also written there (through a temporary file and a rename)."""
    png = _augscope.render_png(**_render_kwargs(run, options))
    if out is not None:
        _write_atomically(out, png)
    return png


def evaluate(runs, out, seed=0, bootstrap=1000, worst=10, threads=0, cache="",
             include_rejected=False, verbose=False):
    """`augscope evaluate RUNS --out OUT`: scores runs (augmentations.json files, run folders or
    batch folders, all of one scene) for validity, relevance and diversity per method and writes
    the same files (evaluation.json/.csv, examples.csv, resim_histogram.png, map.png, worst.txt).
    Returns evaluation.json as a dict: {"methods": [{"method", "total", "accepted", "used",
    "metrics": {key: {"value", "lo", "hi", "n", "unit"}}}], ...}. verbose prints the tables."""
    if isinstance(runs, (str, os.PathLike)):
        runs = [runs]
    text = _augscope.evaluate([os.fspath(r) for r in runs], os.fspath(out), seed, bootstrap, worst,
                              threads, os.fspath(cache), include_rejected)
    if verbose:
        print(text, end="")
    with open(os.path.join(os.fspath(out), "evaluation.json")) as f:
        return json.load(f)


def _write_atomically(path, data):
    path = os.fspath(path)
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)
