"""augscope.evaluate scores runs as `augscope evaluate` does: the same evaluation.json bytes and
table text; bad input raises the CLI's one-line message."""

import pytest

import augscope
from conftest import cli_error, example_path, run_cli


@pytest.fixture(scope="module")
def runs(scene, tmp_path_factory):
    root = tmp_path_factory.mktemp("evaluate")
    scene.augment(example_path("draped_engine"), n=3, seed=1, out=root / "optimize")
    scene.augment(example_path("draped_engine"), n=3, seed=1, method="gaussian",
                  out=root / "gaussian")
    return root


def test_evaluate_equals_the_cli(runs, tmp_path):
    cli_out, py_out = tmp_path / "cli", tmp_path / "py"
    cli = run_cli("evaluate", runs / "optimize", runs / "gaussian", "--bootstrap", "100",
                  "--include-rejected", "--out", cli_out)
    table = augscope.evaluate([runs / "optimize", runs / "gaussian"], py_out, bootstrap=100,
                              include_rejected=True)
    assert [m["method"] for m in table["methods"]] == ["none", "gaussian", "contact"]
    assert table["methods"][1]["used"] == 3
    assert table["methods"][0]["metrics"]["resim_mean"]["value"] < 1e-6
    assert (py_out / "evaluation.json").read_bytes() == (cli_out / "evaluation.json").read_bytes()
    assert (py_out / "map.png").read_bytes() == (cli_out / "map.png").read_bytes()
    assert "| contact |" in cli.stdout


def test_bad_runs_carry_the_cli_message(tmp_path):
    message = cli_error("evaluate", tmp_path / "absent", "--out", tmp_path / "o")
    with pytest.raises(augscope.InputError) as e:
        augscope.evaluate(tmp_path / "absent", tmp_path / "o2")
    assert str(e.value) == message
