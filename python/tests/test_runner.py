"""granudiff.run: the command it builds, its TOML values (checked by Python's own tomllib), the
binary's discovery order, and failures surfaced with the binary's exit status and message."""
import os
import tomllib

import numpy as np
import pytest

import granudiff
from granudiff import runner

from conftest import SCENE


@pytest.mark.parametrize("value", [True, False, 3, -2.5e-4, 1e300, "verlet", 'a "q" \\ b',
                                   [1, 2], [[2.0, 0.0], [-2.0, 0.0]], np.float64(0.1),
                                   np.int64(7), np.array([1.5, 2.5])])
def test_toml_values_read_back_as_given(value):
    back = tomllib.loads("v = " + runner.toml_value(value))["v"]
    expected = value.tolist() if hasattr(value, "tolist") else value
    assert back == expected and type(back) is type(expected)


def test_command_passes_resume_and_force_only_when_asked(tmp_path):
    base = runner.command(SCENE, {"run.steps": 10}, ["agitation.Gamma"], tmp_path / "o.h5",
                          binary="/bin/gd")
    assert base == ["/bin/gd", "run", SCENE, "--unset", "agitation.Gamma", "--set",
                    "run.steps=10", "--out", str(tmp_path / "o.h5"), "--quiet"]
    both = runner.command(SCENE, out="o.h5", resume=True, force=True, binary="b", quiet=False)
    assert both[-2:] == ["--resume", "--force"]


def test_binary_discovery_order(monkeypatch, tmp_path):
    monkeypatch.setenv("GRANUDIFF", "/from/env")
    assert granudiff.find_binary("/from/arg") == "/from/arg"
    assert granudiff.find_binary() == "/from/env"
    monkeypatch.delenv("GRANUDIFF")
    source_tree = os.path.normpath(os.path.join(os.path.dirname(granudiff.__file__), "..", "..",
                                                "build", "granudiff"))
    if os.path.isfile(source_tree):
        assert granudiff.find_binary() == source_tree
    fake = tmp_path / "granudiff"
    fake.write_text("#!/bin/sh\n")
    fake.chmod(0o755)
    monkeypatch.setattr(runner, "HERE", str(tmp_path / "nowhere" / "a"))
    monkeypatch.setenv("PATH", str(tmp_path))
    assert granudiff.find_binary() == str(fake)


@pytest.mark.parametrize("sets, words", [({"run.steps": -5}, ("run.steps", "-5")),
                                         ({"run.stepz": 1}, ("run.stepz",))])
def test_bad_input_surfaces_exit_2_and_the_message(binary, tmp_path, sets, words):
    out = tmp_path / "bad.h5"
    with pytest.raises(granudiff.RunError) as info:
        granudiff.run(SCENE, set=sets, out=out, binary=binary)
    assert info.value.returncode == 2
    for w in words:
        assert w in info.value.message and w in str(info.value)
    assert "status 2" in str(info.value)
    assert not out.exists()


def test_not_quiet_shows_stderr_and_still_raises(binary, tmp_path, capsys):
    with pytest.raises(granudiff.RunError) as info:
        granudiff.run(SCENE, set={"run.steps": -5}, out=tmp_path / "bad.h5", binary=binary,
                      quiet=False)
    assert info.value.message in capsys.readouterr().err


def test_run_returns_the_run_it_wrote(one_run):
    assert isinstance(one_run, granudiff.Run) and os.path.isfile(one_run.path)
    assert one_run.parameters["run.seed"] == 11
