"""The numbers of one run file that go into its summary row, read through the granudiff Python
package (python/granudiff; README "Python package"), the one reader of the files.

read_row(path) -> dict. The displacement flag is read under either name: `not_diffusive` (1 when
the D fit window is not diffusive) or the older `D_upper_bound`; the row stores `diffusive` =
1 - flag.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                "python"))
import granudiff  # noqa: E402


def not_diffusive(displacement_attrs):
    """The run's "not diffusive in the fit window" flag (0 or 1), under its new or old name."""
    for name in ("not_diffusive", "D_upper_bound"):
        if name in displacement_attrs:
            return int(displacement_attrs[name])
    raise KeyError("/displacement has neither not_diffusive nor D_upper_bound")


def read_row(path):
    r = granudiff.open(path)
    p, s, d = r.parameters, r.summary, r.displacement.fit
    return dict(
        N=int(p["system.n"]), stepper=p["integrator.stepper"], dt=float(p["integrator.dt"]),
        steps=int(p["run.steps"]), T_measured=float(s["temperature"]),
        T_error=float(s["temperature_error"]), D=float(d["D"]), D_error=float(d["D_error"]),
        diffusive=1 - not_diffusive(d), P=float(s["pressure"]), z=float(s["contact_number"]),
        Gamma=float(r.run_info["Gamma"]), git_revision=r.attrs["git_revision"])
