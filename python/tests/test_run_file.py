"""granudiff.open against the file read independently: every dataset and attribute of each group
through plain h5py (bytes decoded by hand), and a few values through h5dump; reference exact
equality (the reader copies, it computes nothing)."""
import shutil
import subprocess

import h5py
import numpy as np
import pytest

import granudiff

from conftest import SMALL


def plain(value):
    """What the reader must return for an h5py value: str for byte strings, Python scalars."""
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray) and value.dtype.kind == "S":
        return [v.decode() for v in value.ravel()]
    if isinstance(value, np.generic):
        return value.item()
    return value


def equal(read, expected):
    """Exactly equal, NaN equal to NaN."""
    if isinstance(read, np.ndarray) and read.dtype.kind == "U":
        read = list(read.ravel())
    if isinstance(expected, np.ndarray) or isinstance(read, np.ndarray):
        nan_ok = np.asarray(expected).dtype.kind == "f"
        return (np.shape(read) == np.shape(expected)
                and np.array_equal(read, expected, equal_nan=nan_ok))
    if isinstance(expected, float) and np.isnan(expected):
        return isinstance(read, float) and np.isnan(read)
    return type(read) is type(expected) and read == expected


def check_group(read, g):
    """Every dataset, subgroup and attribute of h5py group g is in `read`, equal; nothing more."""
    shared = {"lag_time", "lag_steps", "origins"} if g.name.endswith(("/small", "/large")) else set()
    assert set(read) - shared == set(g)
    for name, obj in g.items():
        if isinstance(obj, h5py.Group):
            check_group(read[name], obj)
        else:
            assert equal(read[name], plain(obj[()])), (g.name, name)
            assert equal(getattr(read, name), read[name]) if name.isidentifier() else True
    assert set(read.attrs) == set(g.attrs)
    for name in g.attrs:
        assert equal(read.attrs[name], plain(g.attrs[name])), (g.name, name)


def test_parameters_are_the_files_with_strings_as_str(one_run):
    with h5py.File(one_run.path) as f:
        g = f["parameters"]
        # Every attribute but the group's own units and description (README "Output").
        expected = {k: plain(g.attrs[k]) for k in g.attrs if k not in ("units", "description")}
        expected.update({k: plain(d[()]) for k, d in g.items()})
    assert set(one_run.parameters) == set(expected)
    for key, value in expected.items():
        assert equal(one_run.parameters[key], value), key
    assert not any(isinstance(v, bytes) for v in one_run.parameters.values())
    # The values the run was given (conftest.SMALL), an independent reference.
    assert one_run.parameters["system.n"] == SMALL["system.n"]
    assert one_run.parameters["run.steps"] == SMALL["run.steps"]
    assert one_run.parameters["integrator.stepper"] == "verlet"
    assert one_run.parameters["run.seed"] == 11


@pytest.mark.parametrize("prop, group", [("summary", "summary"), ("run_info", "run"),
                                         ("timing", "timing")])
def test_attribute_groups(one_run, prop, group):
    read = getattr(one_run, prop)
    with h5py.File(one_run.path) as f:
        assert set(read) == set(f[group].attrs)
        for k in f[group].attrs:
            assert equal(read[k], plain(f[group].attrs[k])), k


def test_box_is_the_final_box(one_run):
    # README "Output", each value once: the box is /final's (not /run's, schema_version 3).
    with h5py.File(one_run.path) as f:
        assert "box" not in f["run"].attrs
        assert equal(one_run.box, f["final"].attrs["box"])
    assert one_run.box.tolist() == SMALL["system.box"]


def test_calibration_absent_is_none(one_run):
    # The liquid scene sets Gamma, so there is no calibration.
    with h5py.File(one_run.path) as f:
        assert "calibration" not in f
    assert one_run.calibration is None


@pytest.mark.parametrize("prop", ["displacement", "pdf", "thermo", "traces", "fields", "final",
                                  "trajectory"])
def test_groups_equal_the_file(one_run, prop):
    with h5py.File(one_run.path) as f:
        assert prop in f, "the test run must write /%s" % prop
        check_group(getattr(one_run, prop), f[prop])


@pytest.mark.parametrize("group", ["thermo", "trajectory", "traces"])
def test_steps_are_integers(one_run, group):
    # README "Output": counts are stored as integers (int64), and read back as such.
    step = getattr(one_run, group)["step"]
    assert step.dtype == np.int64, (group, step.dtype)
    every = {"thermo": SMALL["run.check_every"], "trajectory": SMALL["run.trajectory_every"],
             "traces": SMALL["traces.every"]}[group]
    assert len(step) > 1 and np.all(step % every == 0)


def test_displacement_fields_fit_and_units(one_run):
    d = one_run.displacement
    for name in ("lag_time", "lag_steps", "origins", "d2", "d2_error", "d2x", "d2y", "d4",
                 "d4_error", "d6", "alpha2"):
        for part in (d, d.small, d.large):
            assert isinstance(getattr(part, name), np.ndarray), name
    with h5py.File(one_run.path) as f:
        g = f["displacement"]
        assert d.fit["D"] == g.attrs["D"] and d.fit["D_error"] == g.attrs["D_error"]
        assert np.array_equal(d.small.d2, g["small/d2"][()], equal_nan=True)
        assert np.array_equal(d.large.lag_time, g["lag_time"][()])
        assert d.units == g.attrs["units"]
        assert isinstance(d.definition, str)


def test_values_agree_with_h5dump(one_run):
    # A second, h5py-free reading: h5dump prints D and the units string.
    if shutil.which("h5dump") is None:
        pytest.fail("h5dump missing (Debian hdf5-tools; scripts/setup installs it)")
    out = subprocess.run(["h5dump", "-m", "%.17g", "-a", "/displacement/D", one_run.path],
                         capture_output=True, text=True, check=True).stdout
    value = float(out.split("(0):")[1].split()[0])
    assert value == one_run.displacement.fit["D"]
    out = subprocess.run(["h5dump", "-a", "/displacement/units", one_run.path],
                         capture_output=True, text=True, check=True).stdout
    assert '"%s"' % one_run.displacement.units in out


def test_missing_name_says_what_there_is(one_run):
    with pytest.raises(AttributeError, match="d2"):
        one_run.displacement.no_such_dataset


def test_open_refuses_what_is_not_a_run_file(tmp_path):
    with pytest.raises(FileNotFoundError):
        granudiff.open(tmp_path / "absent.h5")
    with h5py.File(tmp_path / "packing.h5", "w") as f:
        f.attrs["kind"] = np.bytes_("packing")
    with pytest.raises(ValueError, match="not a run file"):
        granudiff.open(tmp_path / "packing.h5")
