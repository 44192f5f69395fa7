"""Shared fixtures: the source tree, the built CLI and an SDF cache (set by ctest, see
python/CMakeLists.txt), and one loaded scene per session. Tests run from the source folder so that
relative paths read the same to the CLI and to the module."""

import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("AUGSCOPE_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
AUGSCOPE = os.environ.get("AUGSCOPE_BINARY", "augscope")
SCENE = "scenes/engine_bay.json"


def example_path(name):
    return f"assets/examples/{name}.json"


def run_cli(*args, check=True):
    """Runs the augscope CLI from the source folder; returns the CompletedProcess."""
    result = subprocess.run([AUGSCOPE, *map(str, args)], cwd=SOURCE_DIR, capture_output=True,
                            text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"augscope {' '.join(map(str, args))} failed: {result.stderr}")
    return result


def cli_error(*args):
    """The CLI's one-line error message (without the "augscope: error: " prefix)."""
    result = run_cli(*args, check=False)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    prefix = "augscope: error: "
    assert lines[0].startswith(prefix), lines[0]
    return lines[0][len(prefix):]


@pytest.fixture(autouse=True)
def in_source_dir(monkeypatch):
    monkeypatch.chdir(SOURCE_DIR)


@pytest.fixture(scope="session")
def scene():
    import augscope
    os.chdir(SOURCE_DIR)
    return augscope.Scene.load(SCENE)
