"""Shared fixtures: the package from this source tree, the binary, and small real runs made once
per session in a temporary directory (liquid scene, N = 200, 4000 steps: about a second each)."""
import os
import sys

import pytest

PYTHON_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPO = os.path.dirname(PYTHON_DIR)
sys.path.insert(0, PYTHON_DIR)

import granudiff  # noqa: E402

SCENE = os.path.join(REPO, "studies", "scenes", "liquid.toml")
# Small and short, with every observer that writes a group: /displacement and /pdf on by
# default, /traces, /fields and /trajectory asked for.
SMALL = {"system.n": 200, "system.box": [16.12, 28.85], "run.steps": 4000,
         "run.check_every": 100, "displacement.every": 10, "traces.every": 100,
         "fields.intervals": [1000, 4000], "integrator.stepper": "verlet",
         "run.trajectory_every": 1000}
SEEDS = (11, 12, 13, 14)


@pytest.fixture(scope="session")
def binary():
    return granudiff.find_binary()


@pytest.fixture(scope="session")
def seed_runs(tmp_path_factory, binary):
    """Four runs of one state point differing only in run.seed."""
    d = tmp_path_factory.mktemp("seeds")
    return [granudiff.run(SCENE, set=dict(SMALL, **{"run.seed": s}), out=d / ("s%d.h5" % s),
                          binary=binary) for s in SEEDS]


@pytest.fixture(scope="session")
def one_run(seed_runs):
    return seed_runs[0]
