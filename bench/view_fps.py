"""Frames per second of `augscope view` playing a run under Xvfb, against `augscope video` of the
same augmentation in the same run (its rendering time per frame: the floor the window's painting
adds to). Prints one line per repetition and the medians; run from the source folder:

    /usr/bin/python3 bench/view_fps.py --augscope build/augscope

Without --run it makes the paper solver's run of the bundled draped_engine (seed 0, one
augmentation, 157 steps), the run docs/benchmarks.md reports. The viewer plays at its fastest
speed (60 steps/s, above what it can draw, so it draws every step once); frames are the window
updates `--log-frames` reports, timed from the 10th played frame to the last.
"""

import argparse
import os
import re
import statistics
import subprocess
import tempfile
import threading
import time


def wait_for(condition, timeout, what):
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            raise TimeoutError(what)
        time.sleep(0.01)


def view_fps(augscope, run, cache, display):
    """(frames played, frames per second) of one playback."""
    env = dict(os.environ, DISPLAY=display)
    view = subprocess.Popen([augscope, "view", run, "--aug", "0", "--log-frames", "--cache", cache],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env, text=True)
    frames = []  # (time, keys handled before the frame)

    def read():
        for line in view.stdout:
            if line.startswith("frame"):
                frames.append((time.monotonic(), int(line.split()[3])))

    threading.Thread(target=read, daemon=True).start()
    try:
        wait_for(lambda: frames, 120, "the first frame")
        window = None

        def find_window():
            nonlocal window
            out = subprocess.run(["xdotool", "search", "--name", "augscope view"], env=env,
                                 capture_output=True, text=True).stdout.split()
            window = out[0] if out else None
            return window is not None

        wait_for(find_window, 30, "the window")

        def key(name, handled):
            subprocess.run(["xdotool", "key", "--window", window, name], env=env,
                           stderr=subprocess.DEVNULL, check=True)
            wait_for(lambda: frames and frames[-1][1] >= handled, 30, f"the frame after {name}")

        for handled in range(1, 5):  # speed 5 → 60 steps/s
            key("plus", handled)
        start = len(frames)
        key("space", 5)
        # Played to the end: no new frame for a second.
        wait_for(lambda: time.monotonic() - frames[-1][0] > 1.0, 120, "the end of the playback")
        played = frames[start:]
        first, last = played[10][0], played[-1][0]
        return len(played), (len(played) - 11) / (last - first)
    finally:
        if view.poll() is None:
            view.terminate()
        view.wait(timeout=30)


def video_ms_per_frame(augscope, run, cache):
    with tempfile.TemporaryDirectory() as out:
        result = subprocess.run([augscope, "video", run, "--aug", "0", "--cache", cache, "--out",
                                 os.path.join(out, "v.mp4")], capture_output=True, text=True,
                                check=True)
    return float(re.search(r"([0-9.]+) ms per rendered frame", result.stdout).group(1))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--augscope", default="build/augscope")
    parser.add_argument("--run", help="a run folder (default: the paper solver's draped_engine)")
    parser.add_argument("--cache", default=os.path.expanduser("~/.cache/augscope"))
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--display", default=":93")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        run = args.run
        if run is None:
            run = os.path.join(tmp, "run")
            subprocess.run([args.augscope, "augment", "assets/examples/draped_engine.json", "-n",
                            "1", "--seed", "0", "--solver", "paper", "--cache", args.cache,
                            "--out", run], capture_output=True, check=True)
        xvfb = subprocess.Popen(["Xvfb", args.display, "-screen", "0", "1600x1000x24"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            time.sleep(1)
            fps, video = [], []
            for i in range(args.repeats):  # interleaved, so load changes hit both alike
                played, rate = view_fps(args.augscope, run, args.cache, args.display)
                ms = video_ms_per_frame(args.augscope, run, args.cache)
                fps.append(rate)
                video.append(ms)
                print(f"repeat {i}: view {rate:.1f} fps over {played} frames ({1e3 / rate:.1f} ms "
                      f"per frame); video rendering {ms:.1f} ms per frame")
            view_ms = 1e3 / statistics.median(fps)
            floor = statistics.median(video)
            print(f"median: view {statistics.median(fps):.1f} fps ({view_ms:.1f} ms per frame), "
                  f"video rendering {floor:.1f} ms per frame, ratio {view_ms / floor:.2f}; load "
                  f"average {os.getloadavg()[0]:.1f}")
        finally:
            xvfb.kill()


if __name__ == "__main__":
    main()
