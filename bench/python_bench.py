"""Throughput of the Python API against the CLI on the same examples, and Dask on 2 local worker
processes against 1. Prints one line per measurement; run from the source folder:

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py --augscope build/augscope

CLI: `augscope augment EXAMPLE --no-trace` per recording (the compute time it records in
timing.seconds, and the processes' wall time), and `augscope batch FOLDER -j 1` (its summary's time). Python: Scene.augment over the same recordings in one process (scene loaded
once, like the batch), wall time including the conversion to numpy. Dask: augment_dataset on a
LocalCluster (processes, 1 thread each) after a warm-up that loads the scene in every worker.
fit_cloud: one camera frame per call (tube-surface clouds of every bundled state made in numpy,
the previous frame's fit as prior), the median per frame against a floor of Scene.sdf over the
same points (one pass of the binding over the cloud).
"""

import argparse
import glob
import json
import os
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

import augscope
import augscope.dask

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python", "tests"))
from test_fit_rope import tube_cloud  # noqa: E402  (the tests' numpy clouds)


def cli_batch(augscope_bin, folder, scene, n, seed):
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        result = subprocess.run([augscope_bin, "batch", folder, "--scene", scene, "-n", str(n),
                                 "--seed", str(seed), "--no-trace", "-j", "1", "--out", out],
                                capture_output=True, text=True, check=True)
        wall = time.perf_counter() - start
    compute = float(re.search(r"threads, ([0-9.]+) s", result.stdout).group(1))
    return compute, wall


def cli_augment(augscope_bin, examples, scene, n, seed):
    """(Σ compute time `augscope augment` reports in timing.seconds, Σ process wall time)."""
    compute = wall = 0.0
    with tempfile.TemporaryDirectory() as out:
        for example in examples:
            start = time.perf_counter()
            subprocess.run([augscope_bin, "augment", example, "--scene", scene, "-n", str(n),
                            "--seed", str(seed), "--no-trace", "--out", out],
                           capture_output=True, text=True, check=True)
            wall += time.perf_counter() - start
            with open(os.path.join(out, "augmentations.json")) as f:
                compute += json.load(f)["timing"]["seconds"]
    return compute, wall


def python_loop(scene, examples, n, seed):
    """(wall time of the loop, the C++ compute time inside it)."""
    start = time.perf_counter()
    inside = sum(scene.augment(e, n=n, seed=seed).total_seconds for e in examples)
    return time.perf_counter() - start, inside


def fit_cloud_frames(scene, examples, repeats):
    """(median ms per fit_cloud frame, median ms of the floor, frames)."""
    rng = np.random.default_rng(0)
    frames = []
    for example in examples:
        with open(example) as f:
            states = json.load(f)["states"]
        frames.append([(tube_cloud(np.array(s["rope"]), rng), np.array(s["rope"])[[0, -1]])
                       for s in states])
    fit, floor = [], []
    for _ in range(repeats):
        for recording in frames:
            prior = None
            for cloud, grippers in recording:
                start = time.perf_counter()
                prior = scene.fit_cloud(cloud, grippers, prior=prior)["rope"]
                fit.append(time.perf_counter() - start)
                start = time.perf_counter()
                scene.sdf(cloud)
                floor.append(time.perf_counter() - start)
    return 1e3 * float(np.median(fit)), 1e3 * float(np.median(floor)), len(fit)


def dask_run(workers, examples, scene_file, n, seed):
    import distributed
    with distributed.LocalCluster(n_workers=workers, processes=True, threads_per_worker=1,
                                  dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:
        client.wait_for_workers(workers)
        augscope.dask.warm_up(client, scene_file)
        start = time.perf_counter()
        results = augscope.dask.augment_dataset(client, examples, scene_file, n=n, seed=seed)
        wall = time.perf_counter() - start
        # Σ of the tasks' own compute times: on a machine with free cores it stays put as workers
        # are added; when other work holds the cores it grows instead of the wall time shrinking.
        return wall, sum(r.total_seconds for r in results)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--augscope", default="build/augscope")
    parser.add_argument("--scene", default="scenes/engine_bay.json")
    parser.add_argument("--examples", default="assets/examples")
    parser.add_argument("-n", type=int, default=4)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-dask", action="store_true")
    args = parser.parse_args()
    examples = sorted(glob.glob(os.path.join(args.examples, "*.json")))
    total = len(examples) * args.n
    scene = augscope.Scene.load(args.scene)
    python_loop(scene, examples[:1], 1, args.seed)  # warm caches

    cli, batch, py = [], [], []
    for _ in range(args.repeats):  # interleaved, so load changes hit all alike
        cli.append(cli_augment(args.augscope, examples, args.scene, args.n, args.seed))
        batch.append(cli_batch(args.augscope, args.examples, args.scene, args.n, args.seed))
        py.append(python_loop(scene, examples, args.n, args.seed))
    best_cli, best_cli_wall = min(c for c, _ in cli), min(w for _, w in cli)
    best_batch = min(c for c, _ in batch)
    best_py = min(w for w, _ in py)
    binding = min(w / inside - 1 for w, inside in py)
    print(f"{len(examples)} examples x {args.n} augmentations = {total}, best of {args.repeats}")
    print(f"cli augment per example: compute {best_cli:.3f} s ({total / best_cli:.1f} aug/s), "
          f"process wall {best_cli_wall:.3f} s; cli batch -j 1: compute {best_batch:.3f} s "
          f"({total / best_batch:.1f} aug/s)")
    print(f"python Scene.augment loop: {best_py:.3f} s ({total / best_py:.1f} aug/s), "
          f"{100 * (best_py / best_cli - 1):+.1f}% vs cli augment compute; binding overhead (wall "
          f"vs C++ compute of the same calls) {100 * binding:+.2f}%")
    fit_ms, floor_ms, frames = fit_cloud_frames(scene, examples, args.repeats)
    print(f"python Scene.fit_cloud: {fit_ms:.2f} ms per frame (median of {frames}), floor "
          f"Scene.sdf over the same points {floor_ms:.3f} ms, ratio {fit_ms / floor_ms:.1f}")
    if not args.no_dask:
        one = min(dask_run(1, examples, args.scene, args.n, args.seed)
                  for _ in range(args.repeats))
        two = min(dask_run(2, examples, args.scene, args.n, args.seed)
                  for _ in range(args.repeats))
        print(f"dask 1 worker: {one[0]:.3f} s ({total / one[0]:.1f} aug/s, tasks' compute "
              f"{one[1]:.3f} s); 2 workers: {two[0]:.3f} s ({total / two[0]:.1f} aug/s, tasks' "
              f"compute {two[1]:.3f} s); speedup {one[0] / two[0]:.2f}x on {os.cpu_count()} cores, "
              f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
