"""Self-describing files through plain h5py (README "Output"): a run file of every scene in
studies/scenes (shortened, every observer on), a packing, a tiled packing and a jam file made by
the binary. Every object carries `units` and `description`; every string attribute comes back as
str; every attribute that its group's `units` calls a count ("count", "steps", "0 or 1", as
"name, name: unit; ..."), and every integer scene key of /parameters, comes back as an integer,
and so does every dataset of units "steps", "count" or "index".
Reference: h5py's own decoding of the files; exact."""
import glob
import os
import re
import subprocess

import h5py
import numpy as np
import pytest

import granudiff

from conftest import REPO

SCENES = sorted(glob.glob(os.path.join(REPO, "studies", "scenes", "*.toml")))
OBSERVERS = {"run.trajectory_every": 500, "pdf.every": 10, "pdf.lags": [100, 500],
             "traces.every": 50, "displacement.every": 10, "fields.intervals": [500, 100000]}
# As in tests/test_file_schema.cpp: about a second each; a scene not listed runs 2000 steps.
SHORTER = {
    "agitated": {"system.n": 60, "run.steps": 2000, "agitation.calibration_warmup": 0,
                 "agitation.calibration_block": 200, "agitation.calibration_tolerance": 0.2},
    "liquid": {"system.n": 100, "system.box": [11.4, 20.4], "run.steps": 2000},
    "free-langevin": {"system.n": 50, "run.steps": 2000},
    "two-disk": {"integrator.stepper": "arkode"},
}
SMALL_PACKING = ["--set", "system.n=60"]
COUNT_UNITS = ("count", "steps", "0 or 1")
# Scene keys given as integers (README "Scene keys").
INTEGER_KEYS = re.compile(r"^(system\.n|system\.periodic|run\.(steps|seed|trajectory_every|"
                          r"check_every|checkpoint_every|equilibrate)|pdf\.every|traces\.every|"
                          r"displacement\.(every|points_per_decade)|prepare\.max_relax_steps|"
                          r"jam\.seeds|agitation\.calibration_(block|warmup|max_steps)|"
                          r"integrator\.adaptive)$")


@pytest.fixture(scope="module")
def files(tmp_path_factory, binary):
    d = tmp_path_factory.mktemp("described")
    out = []
    for scene in SCENES:
        name = os.path.splitext(os.path.basename(scene))[0]
        sets = dict(OBSERVERS, **SHORTER.get(name, {"run.steps": 2000}))
        out.append(granudiff.run(scene, set=sets, out=d / (name + ".h5"), binary=binary).path)
    agitated = os.path.join(REPO, "studies", "scenes", "agitated.toml")
    packing, tiled, jam = d / "packing.h5", d / "tiled.h5", d / "jam.h5"
    for cmd in (["prepare", agitated] + SMALL_PACKING + ["--out", packing],
                ["tile", packing, "--copies", "2x1", "--out", tiled],
                ["jam", agitated] + SMALL_PACKING + ["--set", "jam.seeds=2", "--out", jam]):
        subprocess.run([binary] + [os.fspath(c) for c in cmd], check=True, capture_output=True)
    return out + [os.fspath(p) for p in (packing, tiled, jam)]


def objects(f):
    """Every object of an open file, the root first."""
    out = [f]
    f.visititems(lambda name, obj: out.append(obj))
    return out


def is_string_attribute(obj, name):
    return h5py.check_string_dtype(obj.attrs.get_id(name).dtype) is not None


def count_names(units):
    """The attribute names a group's units call counts: 'a, b: count; c: steps (...)'."""
    names = set()
    for part in units.split("; "):
        if ":" not in part:
            continue
        left, unit = part.rsplit(":", 1)
        if unit.strip().startswith(COUNT_UNITS):
            names.update(n.strip() for n in left.split(","))
    return names


def is_integer(value):
    return np.asarray(value).dtype.kind in "iu"


def test_every_object_has_units_and_description(files):
    missing = []
    for path in files:
        with h5py.File(path) as f:
            for obj in objects(f):
                for key in ("units", "description"):
                    if not isinstance(obj.attrs.get(key), str) or not obj.attrs[key]:
                        missing.append("%s %s: %s" % (os.path.basename(path), obj.name, key))
    assert missing == []


def test_every_string_attribute_is_str_and_no_dataset_holds_strings(files):
    wrong, strings = [], 0
    for path in files:
        with h5py.File(path) as f:
            for obj in objects(f):
                if isinstance(obj, h5py.Dataset):
                    assert h5py.check_string_dtype(obj.dtype) is None, obj.name
                for name in obj.attrs:
                    if is_string_attribute(obj, name):
                        strings += 1
                        if type(obj.attrs[name]) is not str:
                            wrong.append("%s %s@%s: %s" % (os.path.basename(path), obj.name, name,
                                                           type(obj.attrs[name]).__name__))
    assert wrong == []
    assert strings > 100  # units and descriptions alone: two per object


def test_every_count_attribute_is_an_integer(files):
    wrong, checked = [], set()
    for path in files:
        with h5py.File(path) as f:
            for obj in objects(f):
                counts = count_names(obj.attrs["units"]) if isinstance(obj, h5py.Group) else set()
                if obj.name == "/parameters":
                    counts = {k for k in obj.attrs if INTEGER_KEYS.match(k)}
                for name in counts & set(obj.attrs):
                    checked.add("%s@%s" % (obj.name, name))
                    if not is_integer(obj.attrs[name]):
                        wrong.append("%s %s@%s: %s" % (os.path.basename(path), obj.name, name,
                                                       np.asarray(obj.attrs[name]).dtype))
    assert wrong == []
    # The parse found the counts named in the issue, so the check is not empty.
    for name in ("/summary@neighbour_builds", "/summary@force_evaluations", "/calibration@rounds",
                 "/calibration@equilibration_steps", "/packing@relaxation_steps",
                 "/jam@seeds", "/collision@count", "/integrator@steps", "/tiling@copies",
                 "/@schema_version", "/parameters@run.steps"):
        assert name in checked, name
    assert len(checked) > 50


def test_every_count_dataset_is_an_integer(files):
    # A dataset's `units` are those of its values: "steps", "count" and "index" are counts.
    wrong, checked = [], set()
    for path in files:
        with h5py.File(path) as f:
            for obj in objects(f):
                if isinstance(obj, h5py.Dataset) and obj.attrs["units"] in ("steps", "count",
                                                                             "index"):
                    checked.add(obj.name)
                    if not is_integer(obj[()]):
                        wrong.append("%s %s: %s" % (os.path.basename(path), obj.name, obj.dtype))
    assert wrong == []
    for name in ("/thermo/step", "/trajectory/step", "/traces/step", "/pdf/counts_x",
                 "/final/pairs"):
        assert name in checked, name
