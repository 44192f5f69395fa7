"""Dask drivers: augment a dataset, or render a gallery, on a Dask cluster.

Every example (or figure) is one task with a deterministic key built from its inputs, so a task
that is resubmitted or rerun after its worker died replaces, never duplicates, its result, and
results come back in the order of the input list. Tasks that raise are retried (retries=); tasks
lost with a worker are rerun by the scheduler. Each worker process loads a scene once and keeps
it. With client=None the same tasks run here, one after another (the single-process reference).

    from distributed import Client
    client = Client("tcp://scheduler:8786")          # or LocalCluster(), or dask-jobqueue
    results = augscope.dask.augment_dataset(client, paths, "scenes/engine_bay.json", n=25)
"""

import hashlib
import json
import os

from . import Augmentations, Scene, _write_atomically, render_png

__all__ = ["augment_dataset", "submit_augment", "render_gallery", "warm_up"]

_scenes = {}  # (scene file, cache) -> Scene, per worker process


def _scene(scene_file, cache):
    key = (scene_file, cache)
    if key not in _scenes:
        _scenes[key] = Scene.load(scene_file, cache)
    return _scenes[key]


def warm_up(client, scene, cache=None):
    """Loads the scene in every worker now (else each worker loads it with its first task)."""
    scene_file, cache = os.fspath(scene), None if cache is None else os.fspath(cache)
    client.run(_load_scene, scene_file, cache)


def _load_scene(scene_file, cache):
    _scene(scene_file, cache)


def _augment_task(scene_file, cache, example, n, seed, method, attempts, start):
    return _scene(scene_file, cache).augment(example, n=n, seed=seed, method=method,
                                             attempts=attempts, start=start)


def _render_task(figure):
    return render_png(**figure)


def _key(prefix, payload):
    digest = hashlib.sha1(json.dumps(payload, sort_keys=True, default=str).encode()).hexdigest()
    return f"augscope-{prefix}-{digest}"


def _augment_tasks(examples, scene, n, seed, method, attempts, cache, chunk):
    """Per example, the (arguments, key) of its tasks: slices of `chunk` augmentations."""
    scene_file = os.fspath(scene)
    cache = None if cache is None else os.fspath(cache)
    tasks = []
    for example in examples:
        if isinstance(example, (str, os.PathLike)):
            example = os.fspath(example)
            identity = example
        else:
            identity = {k: (v.tolist() if hasattr(v, "tolist") else v) for k, v in example.items()}
        size = n if not chunk else chunk
        slices = []
        for start in range(0, n, size):
            count = min(size, n - start)
            args = (scene_file, cache, example, count, seed, method, attempts, start)
            slices.append((args, _key("augment", [scene_file, cache, identity, count, seed,
                                                  method, attempts, start])))
        tasks.append(slices)
    return tasks


def submit_augment(client, examples, scene, n=25, seed=0, method="optimize", attempts=1,
                   cache=None, retries=3, chunk=None):
    """The futures of augment_dataset, one per example in the order given (for streaming with
    distributed.as_completed); each resolves to an augscope.Augmentations."""
    futures = []
    for slices in _augment_tasks(examples, scene, n, seed, method, attempts, cache, chunk):
        parts = [client.submit(_augment_task, *args, key=key, pure=True, retries=retries)
                 for args, key in slices]
        futures.append(parts[0] if len(parts) == 1 else client.submit(
            Augmentations.concatenate, parts, key=_key("concatenate", [k for _, k in slices]),
            pure=True, retries=retries))
    return futures


def augment_dataset(client, examples, scene, n=25, seed=0, method="optimize", attempts=1,
                    cache=None, retries=3, chunk=None):
    """Augments every example (recording paths, or dicts of arrays as Scene.augment takes) with
    the scene file `scene`; returns one augscope.Augmentations per example, in the order given.
    Seeds derive from (seed, example name, index, attempt), so the results equal a single-process
    run byte for byte, whichever worker ran what. chunk=k splits each example into tasks of k
    augmentations (for more workers than examples). client=None runs here, one after another."""
    if client is None:
        return [Augmentations.concatenate([_augment_task(*args) for args, _ in slices])
                for slices in _augment_tasks(examples, scene, n, seed, method, attempts, cache,
                                             chunk)]
    return client.gather(submit_augment(client, examples, scene, n, seed, method, attempts,
                                        cache, retries, chunk))


def render_gallery(client, figures, out_dir=None, retries=3):
    """Renders figures: each a dict of augscope.render_png's arguments (run=..., layout=,
    aug=, step=, camera=, size=, ...). Returns the PNG bytes in the order given (each exactly
    what `augscope render` writes); with out_dir also writes them there as
    NNNN_<run folder>_aug<aug>_<layout>.png. client=None renders here."""
    figures = [dict(f, run=os.fspath(f["run"])) for f in figures]
    if client is None:
        pngs = [_render_task(f) for f in figures]
    else:
        pngs = client.gather([client.submit(_render_task, f, key=_key("render", f), pure=True,
                                            retries=retries) for f in figures])
    if out_dir is not None:
        os.makedirs(out_dir, exist_ok=True)
        for i, (figure, png) in enumerate(zip(figures, pngs)):
            run = os.path.basename(os.path.normpath(figure["run"]))
            if run == "augmentations.json":
                run = os.path.basename(os.path.dirname(os.path.normpath(figure["run"])))
            name = f"{i:04d}_{run}_aug{figure.get('aug', 0)}_{figure.get('layout', 'step')}.png"
            _write_atomically(os.path.join(out_dir, name), png)
    return pngs
