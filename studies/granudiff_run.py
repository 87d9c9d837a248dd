"""Running build/granudiff from the studies and reading what they need from its run file.

One run = one process: `granudiff run SCENE --set k=v ... --out FILE --quiet`; a failed run
raises with its exit status and stderr (exit 3 is a run that went unstable, reported as such).
"""
import os
import subprocess
import time

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def binary():
    return os.environ.get("GRANUDIFF", os.path.join(ROOT, "build", "granudiff"))


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return v
    if isinstance(v, (list, tuple)):
        return "[" + ",".join(toml_value(x) for x in v) + "]"
    return repr(float(v)) if isinstance(v, float) else str(v)


class Unstable(RuntimeError):
    pass


def run(scene, sets, out, unset=(), cwd=ROOT):
    """Runs one scene; returns the process wall time in seconds."""
    # --force: the drivers own their scratch run files (their results are the rows they keep).
    cmd = [binary(), "run", scene, "--quiet", "--force", "--out", out]
    for k in unset:
        cmd += ["--unset", k]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={toml_value(v)}"]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode == 3:
        raise Unstable(p.stderr.strip().splitlines()[-1] if p.stderr.strip() else "unstable")
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}\nexit {p.returncode}: {p.stderr.strip()}")
    return wall


def attrs(f, group):
    return {k: (v.item() if hasattr(v, "item") and np.ndim(v) == 0 else v)
            for k, v in f[group].attrs.items()} if group in f else {}


def cost(f):
    """Force evaluations and production wall seconds of a run file (README "Output file")."""
    s, t = attrs(f, "/summary"), attrs(f, "/timing")
    return dict(force_evaluations=float(s.get("force_evaluations", np.nan)),
                production_seconds=float(t.get("production_seconds", np.nan)))


def open_run(path):
    return h5py.File(path, "r")
