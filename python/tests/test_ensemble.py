"""granudiff.ensemble against the spread of the seeds computed by hand from their files (plain
h5py): mean over seeds, error sd / sqrt(n) with n - 1; reference exact up to summation order
(rtol 1e-12). Refusals tested on copies of a run file with one parameter or the lag grid
changed."""
import shutil

import h5py
import numpy as np
import pytest

import granudiff


def by_hand(paths, read):
    values = []
    for p in paths:
        with h5py.File(p) as f:
            values.append(read(f))
    values = np.array(values, dtype=float)
    return values.mean(axis=0), values.std(axis=0, ddof=1) / np.sqrt(len(values))


def test_moments_d_and_t_are_seed_means_with_spread_errors(seed_runs):
    paths = [r.path for r in seed_runs]
    e = granudiff.ensemble(paths)
    assert e.n == len(paths) and e.seeds == [11, 12, 13, 14]
    for name in ("d2", "d4", "alpha2", "d2x", "d6"):
        mean, error = by_hand(paths, lambda f: f["displacement"][name][()])
        assert np.allclose(getattr(e, name), mean, rtol=1e-12, atol=0), name
        assert np.allclose(getattr(e, name + "_error"), error, rtol=1e-12, atol=0), name
        assert np.all(error > 0), name  # the seeds do differ
    mean, error = by_hand(paths, lambda f: f["displacement"].attrs["D"])
    assert e.D == pytest.approx(mean, rel=1e-12) and e.D_error == pytest.approx(error, rel=1e-12)
    mean, error = by_hand(paths, lambda f: f["summary"].attrs["temperature"])
    assert e.T == pytest.approx(mean, rel=1e-12) and e.T_error == pytest.approx(error, rel=1e-12)
    with h5py.File(paths[0]) as f:
        assert np.array_equal(e.lag_time, f["displacement/lag_time"][()])


def test_pdf_adds_the_counts_of_the_seeds(seed_runs):
    e = granudiff.ensemble(seed_runs)
    paths = [r.path for r in seed_runs]
    i = 1
    p = e.pdf(i)
    counts = by_hand(paths, lambda f: f["pdf/counts_x"][i])[0] * len(paths)
    assert np.array_equal(p.counts_x, counts)
    samples = by_hand(paths, lambda f: f["pdf/samples"][i])[0] * len(paths)
    outside = by_hand(paths, lambda f: f["pdf/outside_x"][i])[0] * len(paths)
    # Unit area but for what fell outside the last edges.
    width = np.diff(p.bin_edges)
    assert np.sum(p.x * width) == pytest.approx(1 - outside / samples, rel=1e-12)
    # Each seed's density on the shared bins (its edges / its sigma_L times the mean sigma_L).
    scale = by_hand(paths, lambda f: f["pdf/scale"][i])[0]
    unit = by_hand(paths, lambda f: f["pdf/bin_edges"][i] / f["pdf/scale"][i])[0]
    w = np.diff(unit) * scale
    _, error = by_hand(paths, lambda f: f["pdf/counts_y"][i] / (f["pdf/samples"][i] * w))
    assert np.allclose(p.y_error, error, rtol=1e-12, atol=1e-300)
    assert p.lag_steps == seed_runs[0].pdf.lag_steps[i]


def test_one_run_has_no_spread(one_run):
    e = granudiff.ensemble([one_run])
    assert e.n == 1 and np.isnan(e.D_error) and np.all(np.isnan(e.d2_error))


def edited_copy(run, tmp_path, name, edit):
    path = tmp_path / name
    shutil.copy(run.path, path)
    with h5py.File(path, "r+") as f:
        f["parameters"].attrs["run.seed"] = 99
        edit(f)
    return path


def test_refuses_a_differing_parameter_naming_it(one_run, tmp_path):
    other = edited_copy(one_run, tmp_path, "mu.h5", lambda f: f["parameters"].attrs.modify(
        "contact.mu", 0.2))
    with pytest.raises(ValueError, match="parameter contact.mu differs"):
        granudiff.ensemble([one_run, other])
    # ... unless asked to let it vary.
    assert granudiff.ensemble([one_run, other], vary=("run.seed", "contact.mu")).n == 2


def test_refuses_a_differing_lag_grid(one_run, tmp_path):
    def double_lags(f):
        f["displacement/lag_steps"][...] = 2 * f["displacement/lag_steps"][()]
    other = edited_copy(one_run, tmp_path, "grid.h5", double_lags)
    with pytest.raises(ValueError, match="lag_steps .the lag grid. differs"):
        granudiff.ensemble([one_run, other])


def test_refuses_the_same_seed_twice(one_run):
    with pytest.raises(ValueError, match="run.seed = 11 in both"):
        granudiff.ensemble([one_run, one_run.path])
