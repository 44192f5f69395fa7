"""augscope.dask on a LocalCluster of 2 worker processes: the results equal the single-process
ones byte for byte, in input order, also when a worker is killed (SIGKILL) mid-run; the gallery
renders the CLI's PNG bytes. Kept small: the whole file runs in well under a minute."""

import os
import signal
import time

import distributed  # a declared dependency (python3-distributed): missing is a failure, not a skip
import numpy as np
import pytest

import augscope
import augscope.dask
from conftest import SCENE, example_path

EXAMPLES = [example_path(n) for n in ("hanging_free", "on_platform", "draped_engine",
                                      "snagged_tank", "under_engine_pull", "hanging_above_engine")]


def canonical(results):
    """Every result field but the timings, as bytes (arrays with dtype and shape)."""
    out = []
    for r in results:
        for key, value in sorted(r.results().items()):
            values = sorted(value.items()) if isinstance(value, dict) else [("", value)]
            for sub, v in values:
                if isinstance(v, np.ndarray):
                    out.append(f"{key}.{sub} {v.dtype} {v.shape}".encode() + v.tobytes())
                else:
                    out.append(f"{key}.{sub} {v!r}".encode())
    return b"\n".join(out)


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                                       dashboard_address=None, silence_logs=40)
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


@pytest.fixture(scope="module")
def reference():
    return canonical(augscope.dask.augment_dataset(None, EXAMPLES, SCENE, n=2, seed=3))


def test_results_equal_the_single_process_run(client, reference):
    results = augscope.dask.augment_dataset(client, EXAMPLES, SCENE, n=2, seed=3)
    assert [r.name for r in results] == [os.path.basename(e)[:-5] for e in EXAMPLES]
    assert canonical(results) == reference


def test_chunks_of_one_example_equal_the_single_process_run(client, reference):
    results = augscope.dask.augment_dataset(client, EXAMPLES, SCENE, n=2, seed=3, chunk=1)
    assert canonical(results) == reference


def test_a_killed_worker_loses_and_duplicates_nothing(client):
    # Tasks of ~0.1-0.3 s, so that the kill lands while work is left.
    reference = canonical(augscope.dask.augment_dataset(None, EXAMPLES, SCENE, n=80, seed=3))
    client.wait_for_workers(2)
    pids = client.run(os.getpid)  # worker address -> pid
    futures = augscope.dask.submit_augment(client, EXAMPLES, SCENE, n=80, seed=3)
    # Once a result is in, kill (SIGKILL) a worker that is running a task.
    victim = None
    deadline = time.time() + 40
    while victim is None and time.time() < deadline:
        busy = sorted(w for w, tasks in client.processing().items() if tasks and w in pids)
        if any(f.done() for f in futures) and busy:
            victim = busy[0]
            os.kill(pids[victim], signal.SIGKILL)
        time.sleep(0.005)
    assert victim is not None, "no busy worker to kill"
    assert not all(f.done() for f in futures), "killed after the work was done"
    results = client.gather(futures)
    assert [r.name for r in results] == [os.path.basename(e)[:-5] for e in EXAMPLES]
    assert canonical(results) == reference
    client.wait_for_workers(2)  # the nanny restarted it
    assert pids[victim] not in client.run(os.getpid).values()


def test_gallery_equals_single_process_and_files(client, scene, tmp_path):
    run = tmp_path / "run"
    scene.augment(example_path("hanging_free"), n=2, seed=1, trace=True, out=run)
    figures = [{"run": run, "layout": "step", "aug": a, "step": s, "size": "160x120",
                "samples": 1} for a in (0, 1) for s in ("first", "last")]
    pngs = augscope.dask.render_gallery(client, figures, out_dir=tmp_path / "gallery")
    assert pngs == augscope.dask.render_gallery(None, figures)
    names = sorted(os.listdir(tmp_path / "gallery"))
    assert names == [f"{i:04d}_run_aug{a}_step.png" for i, a in enumerate((0, 0, 1, 1))]
    assert (tmp_path / "gallery" / names[3]).read_bytes() == pngs[3]
    assert pngs[0] != pngs[1]  # first and last step differ
