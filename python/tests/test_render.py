"""augscope.render draws what `augscope render` draws: a non-trivial image equal to the CLI's PNG
(render_png: the same bytes, provenance included); bad options raise the CLI's message, its option names as keywords."""

import re

import numpy as np
import pytest

import augscope
from conftest import cli_error, example_path, run_cli


@pytest.fixture(scope="module")
def run_dir(scene, tmp_path_factory):
    out = tmp_path_factory.mktemp("render") / "run"
    scene.augment(example_path("draped_engine"), n=2, seed=4, trace=True, out=out)
    return out


@pytest.mark.parametrize("layout,options", [
    ("step", ["--aug", "1", "--step", "middle", "--size", "320x240"]),
    ("objectives", ["--size", "240x180", "--camera", "front"]),
    ("step", ["--aug", "0", "--size", "320x240", "--inset", "auto", "--arrow-scale",
              "absolute:0.3", "--samples", "4"]),
])
def test_render_equals_the_cli(run_dir, tmp_path, layout, options):
    png = tmp_path / "cli.png"
    run_cli("render", run_dir, "--layout", layout, *options, "--out", png)
    kwargs = {options[i].lstrip("-").replace("-", "_"): options[i + 1]
              for i in range(0, len(options), 2)}
    if "samples" in kwargs:
        kwargs["samples"] = int(kwargs["samples"])
    image = augscope.render(run_dir, layout=layout, **kwargs)
    cli = augscope.read_image(str(png))
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3
    assert image.shape == cli.shape
    # Non-trivial: many colours, not one flat background.
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 200
    assert image.std() > 20
    diff = np.abs(image.astype(int) - cli.astype(int))
    assert (diff > 8).mean() < 0.003, diff.max()
    assert augscope.render_png(run_dir, layout=layout, **kwargs) == png.read_bytes()


def keyword_message(cli_message):
    """The CLI's message with its option names as render()'s keywords (--sdf-range: sdf_range)."""
    return re.sub(r"(^|(?<=[\s('\"]))--([a-z][a-z0-9-]*)",
                  lambda m: m.group(2).replace("-", "_"), cli_message)


def test_bad_options_carry_the_cli_messages_with_keyword_names(run_dir, tmp_path):
    cli = cli_error("render", run_dir, "--layout", "poster", "--out", tmp_path / "x.png")
    assert cli.startswith("--layout is 'poster'")
    with pytest.raises(augscope.InputError) as e:
        augscope.render(run_dir, layout="poster")
    assert str(e.value) == keyword_message(cli) == cli[2:]
    with pytest.raises(augscope.InputError) as e:
        augscope.render(run_dir, aug=7)
    assert str(e.value) == cli_error("render", run_dir, "--aug", "7", "--out", tmp_path / "x.png")
    cli = cli_error("render", run_dir, "--sdf-range", "-1", "--out", tmp_path / "x.png")
    assert "--sdf-range" in cli
    with pytest.raises(augscope.InputError) as e:
        augscope.render(run_dir, sdf_range=-1)
    assert str(e.value) == keyword_message(cli) == cli.replace("--sdf-range", "sdf_range")
    with pytest.raises(augscope.InputError, match=r"^max must be ≥ 0$"):
        augscope.render(run_dir, layout="sheet", max=-1)
    with pytest.raises(augscope.InputError, match=r"^objectives names 'nope'"):
        augscope.render(run_dir, objectives="nope")
    with pytest.raises(TypeError, match="unexpected keyword argument 'colour'"):
        augscope.render(run_dir, colour="red")
