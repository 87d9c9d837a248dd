"""An ensemble of runs of one state point that differ only by run.seed: granudiff.ensemble(runs).

Every quantity is the mean over the runs and its error the standard error of that mean from the
spread between the runs, sd / sqrt(n) (sd with n - 1; NaN for a single run). The runs are
independent (different kicks, and packings when prepared per seed), so this error needs no
assumption about the correlations inside a run, unlike the block errors of one run file.
"""
import numpy as np

from .groups import Group
from .run_file import Run


def _mean_and_error(values):
    values = np.asarray(values, dtype=float)
    n = values.shape[0]
    mean = values.mean(axis=0)
    if n < 2:
        return mean, np.full_like(mean, np.nan)
    return mean, values.std(axis=0, ddof=1) / np.sqrt(n)


def _same(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.shape(a) == np.shape(b) and np.array_equal(a, b)
    return a == b


def _check_parameters(runs, vary):
    first = runs[0]
    for r in runs[1:]:
        for key in sorted(set(first.parameters) | set(r.parameters)):
            if key in vary:
                continue
            a = first.parameters.get(key, "<absent>")
            b = r.parameters.get(key, "<absent>")
            if not _same(a, b):
                raise ValueError(
                    "granudiff.ensemble: parameter %s differs: %r in %s, %r in %s (only %s may "
                    "differ between the runs of an ensemble)"
                    % (key, a, first.path, b, r.path, ", ".join(sorted(vary))))
    for key in sorted(vary):
        seen = {}
        for r in runs:
            value = r.parameters.get(key)
            if isinstance(value, np.ndarray):
                continue
            if value in seen:
                raise ValueError(
                    "granudiff.ensemble: parameter %s = %r in both %s and %s (the same run "
                    "twice would understate the spread)" % (key, value, seen[value], r.path))
            seen[value] = r.path


def _check_grid(runs, group, names):
    for name in names:
        first = getattr(runs[0], group)[name]
        for r in runs[1:]:
            other = getattr(r, group)[name]
            if not _same(first, other):
                raise ValueError("granudiff.ensemble: /%s/%s (the lag grid) differs between %s "
                                 "and %s" % (group, name, runs[0].path, r.path))


class Ensemble:
    """Runs of one state point combined (module docstring). n, seeds, runs; lag_time,
    lag_steps; d2, d4, alpha2 (and d2x, d2y, d6) with *_error; D, D_error (the runs' fitted D,
    /displacement); T, T_error (the runs' /summary temperature); pdf(lag_index)."""

    def __init__(self, runs, vary):
        self.runs = runs
        self.n = len(runs)
        self.seeds = [r.parameters.get("run.seed") for r in runs]
        for r in runs:
            if r.displacement is None:
                raise ValueError("granudiff.ensemble: %s has no /displacement" % r.path)
        _check_grid(runs, "displacement", ("lag_steps", "lag_time"))
        disp = [r.displacement for r in runs]
        self.lag_time = disp[0]["lag_time"]
        self.lag_steps = disp[0]["lag_steps"]
        for name in ("d2", "d2x", "d2y", "d4", "d6", "alpha2"):
            if all(name in d for d in disp):
                mean, error = _mean_and_error([d[name] for d in disp])
                setattr(self, name, mean)
                setattr(self, name + "_error", error)
        self.D, self.D_error = _mean_and_error([d.fit["D"] for d in disp])
        self.T, self.T_error = _mean_and_error([r.summary["temperature"] for r in runs])
        self.D, self.D_error, self.T, self.T_error = map(
            float, (self.D, self.D_error, self.T, self.T_error))

    def __repr__(self):
        return "<granudiff.Ensemble of %d runs, seeds %s>" % (self.n, self.seeds)

    def pdf(self, lag_index):
        """P(d_x, t), P(d_y, t) at /pdf lag `lag_index`, the runs' counts added.

        A run's bins are fixed in units of its own sigma_L (/pdf/scale; README "/pdf in
        detail"), the same edges in those units for every run, so counts add bin by bin in
        d / sigma_L; the combined edges are shown at the runs' mean sigma_L (`scale`).
        `x`, `y` are densities (counts / (samples x width)); `x_error`, `y_error` the spread
        of the runs' own densities on those bins, sd / sqrt(n)."""
        runs = self.runs
        for r in runs:
            if r.pdf is None:
                raise ValueError("granudiff.ensemble: %s has no /pdf" % r.path)
        _check_grid(runs, "pdf", ("lag_steps", "lag_time"))
        pdfs = [r.pdf for r in runs]
        i = int(lag_index)
        if not -len(pdfs[0]["lag_steps"]) <= i < len(pdfs[0]["lag_steps"]):
            raise IndexError("granudiff.Ensemble.pdf: lag_index %d out of range, the runs have "
                             "%d PDF lags" % (i, len(pdfs[0]["lag_steps"])))
        scales = np.array([p["scale"][i] for p in pdfs], dtype=float)
        unit = pdfs[0]["bin_edges"][i] / scales[0]
        for p, s, r in zip(pdfs, scales, runs):
            if not np.allclose(p["bin_edges"][i] / s, unit, rtol=1e-12, atol=0):
                raise ValueError("granudiff.ensemble: /pdf/bin_edges of lag %d in %s are not "
                                 "those of %s in units of sigma_L" % (i, r.path, runs[0].path))
        scale = scales.mean()
        edges = unit * scale
        width = np.diff(edges)
        samples = np.array([p["samples"][i] for p in pdfs], dtype=float)
        out = {"lag_time": pdfs[0]["lag_time"][i], "lag_steps": pdfs[0]["lag_steps"][i],
               "scale": scale, "bin_edges": edges, "samples": samples.sum()}
        for axis in ("x", "y"):
            counts = np.array([p["counts_" + axis][i] for p in pdfs], dtype=float)
            out["counts_" + axis] = counts.sum(axis=0)
            out[axis] = out["counts_" + axis] / (out["samples"] * width)
            out[axis + "_error"] = _mean_and_error(counts / (samples[:, None] * width))[1]
            if all("outside_" + axis in p for p in pdfs):
                out["outside_" + axis] = sum(p["outside_" + axis][i] for p in pdfs)
        return Group("ensemble pdf lag %d" % i, out, {"n": self.n})


def ensemble(runs_or_paths, vary=("run.seed",)):
    """Combines run files (Run objects or paths) of one state point. Refuses (ValueError naming
    the key) runs whose scene parameters other than those in `vary` differ, whose lag grids
    differ, or that repeat a value of a `vary` key."""
    runs = [r if isinstance(r, Run) else Run(r) for r in runs_or_paths]
    if not runs:
        raise ValueError("granudiff.ensemble: no runs given")
    vary = set(vary)
    _check_parameters(runs, vary)
    return Ensemble(runs, vary)
