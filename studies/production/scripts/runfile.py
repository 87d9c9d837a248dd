"""The one place where the sweep reads granudiff's HDF5 files (README "Output").

read_row(path) gives the numbers of one run file that go into its summary row. The displacement
flag is read under either name: `not_diffusive` (1 when the D fit window is not diffusive) or
the older `D_upper_bound`; the row stores `diffusive` = 1 - flag.
"""
import h5py
import numpy as np


def _scalar(v):
    v = v.item() if hasattr(v, "item") and np.ndim(v) == 0 else v
    return v.decode() if isinstance(v, bytes) else v


def _attrs(f, group):
    return {k: _scalar(v) for k, v in f[group].attrs.items()} if group in f else {}


def not_diffusive(displacement_attrs):
    """The run's "not diffusive in the fit window" flag (0 or 1), under its new or old name."""
    for name in ("not_diffusive", "D_upper_bound"):
        if name in displacement_attrs:
            return int(displacement_attrs[name])
    raise KeyError("/displacement has neither not_diffusive nor D_upper_bound")


def read_row(path):
    with h5py.File(path, "r") as f:
        root, p = _attrs(f, "/"), _attrs(f, "/parameters")
        s, d, r = _attrs(f, "/summary"), _attrs(f, "/displacement"), _attrs(f, "/run")
        return dict(
            N=int(p["system.n"]), stepper=p["integrator.stepper"], dt=float(p["integrator.dt"]),
            steps=int(p["run.steps"]), T_measured=float(s["temperature"]),
            T_error=float(s["temperature_error"]), D=float(d["D"]), D_error=float(d["D_error"]),
            diffusive=1 - not_diffusive(d), P=float(s["pressure"]), z=float(s["contact_number"]),
            Gamma=float(r["Gamma"]), git_revision=root["git_revision"])
