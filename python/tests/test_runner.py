"""granudiff.run: the command it builds, its TOML values (checked by Python's own tomllib), the
binary's discovery order, failures surfaced with the binary's exit status and message, the
other commands (prepare, tile, export) against the files they write, the process record (peak
memory from /usr/bin/time, the environment passed on) and signals passed on to the command."""
import os
import signal
import subprocess
import sys
import textwrap
import time
import tomllib

import h5py

import numpy as np
import pytest

import granudiff
from granudiff import runner

from conftest import PYTHON_DIR, REPO, SCENE, SMALL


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


def test_observers_become_run_observers_once(tmp_path):
    cmd = runner.command(SCENE, {"run.steps": 10}, out="o.h5", binary="b",
                         observers=["thermo", "pdf"])
    assert cmd[3:7] == ["--set", "run.steps=10", "--set", 'run.observers=["thermo", "pdf"]']
    assert "run.observers" not in " ".join(runner.command(SCENE, out="o.h5", binary="b"))
    with pytest.raises(ValueError):
        runner.command(SCENE, {"run.observers": []}, out="o.h5", binary="b", observers=[])
    with pytest.raises(TypeError):
        runner.command(SCENE, out="o.h5", binary="b", observers="pdf")


def test_observers_choose_the_groups_of_a_run(binary, tmp_path):
    # The scene lists every observer; observers=[...] replaces its list.
    sets = dict(SMALL, **{"run.steps": 1000})
    only = granudiff.run(SCENE, set=sets, out=tmp_path / "pdf.h5", binary=binary,
                         observers=["pdf"])
    none = granudiff.run(SCENE, set=sets, out=tmp_path / "none.h5", binary=binary, observers=[])
    with h5py.File(only.path) as a, h5py.File(none.path) as b:
        measured = {"thermo", "pdf", "traces", "fields", "displacement"}
        assert measured & set(a) == {"pdf"}
        assert measured & set(b) == set()
        assert "trajectory" in a  # not chosen by run.observers: run.trajectory_every
    assert only.parameters["run.observers"] == '["pdf"]'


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


def test_prepare_tile_export_write_what_they_say_and_refuse_an_existing_out(binary, tmp_path):
    agitated = os.path.join(REPO, "studies", "scenes", "agitated.toml")
    packing = granudiff.prepare(agitated, set={"system.n": 60}, out=tmp_path / "p.h5",
                                binary=binary)
    with h5py.File(packing) as f:
        assert f.attrs["kind"] == "packing" and f["packing"].attrs["n"] == 60
        phi, radius = f["packing"].attrs["phi"], f["packing/radius"][()]
    # the package's packing reader returns the file's own values (h5py the reference)
    p = granudiff.open_packing(packing)
    assert p.packing.attrs["phi"] == phi and (p.packing.radius == radius).all()
    assert p.parameters["system.n"] == 60 and p.compression is not None
    with pytest.raises(ValueError):
        granudiff.open(packing)  # not a run file
    before = os.stat(packing).st_mtime_ns
    # --reuse keeps a packing of the same preparation parameters (README "Preparing a packing")
    granudiff.prepare(agitated, set={"system.n": 60}, out=packing, reuse=True, binary=binary)
    assert os.stat(packing).st_mtime_ns == before
    tiled = granudiff.tile(packing, (2, 1), tmp_path / "t.h5", binary=binary)
    with h5py.File(tiled) as f:
        assert f["packing"].attrs["n"] == 120 and list(f["tiling"].attrs["copies"]) == [2, 1]
    data = granudiff.export(tiled, "lammps", tmp_path / "t.data", binary=binary)
    with open(data) as fh:
        assert "120 atoms" in fh.read()
    with pytest.raises(granudiff.RunError) as info:  # no silent overwrite (README "Output")
        granudiff.tile(packing, (1, 2), tiled, binary=binary)
    assert info.value.returncode == 2 and "--force" in info.value.message
    granudiff.tile(packing, (1, 2), tiled, force=True, binary=binary)
    with h5py.File(tiled) as f:
        assert list(f["tiling"].attrs["copies"]) == [1, 2]


def test_run_records_its_process_peak_memory_and_environment(binary, tmp_path):
    r = granudiff.run(SCENE, set=dict(SMALL, **{"run.steps": 200}), out=tmp_path / "t.h5",
                      binary=binary, timed=True, env={"OMP_NUM_THREADS": 1})
    p = r.process
    assert p.returncode == 0 and p.wall_seconds > 0 and p.command[0] == binary
    # At least the 200 disks' state; at most what the machine has.
    assert 200 * 8 * 7 < p.peak_rss_bytes < os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    assert r.attrs["threads"] == 1  # OMP_NUM_THREADS reached the binary
    untimed = granudiff.run(SCENE, set=dict(SMALL, **{"run.steps": 200}), out=tmp_path / "u.h5",
                            binary=binary)
    assert untimed.process.peak_rss_bytes is None


def test_execute_passes_sigterm_on_to_the_command(tmp_path):
    # A command that exits 7 on SIGTERM; the Python process running it receives the SIGTERM.
    script = textwrap.dedent("""
        import sys
        sys.path.insert(0, %r)
        from granudiff import execute
        p = execute(["sh", "-c", "trap 'exit 7' TERM; echo up >&2; while :; do sleep 0.05; done"],
                    forward_signals=True)
        print(p.returncode)
    """ % PYTHON_DIR)
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    time.sleep(1.0)
    child.send_signal(signal.SIGTERM)
    out, _ = child.communicate(timeout=20)
    assert child.returncode == 0 and out.strip() == "7"
