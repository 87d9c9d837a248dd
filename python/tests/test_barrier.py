"""granudiff.arrhenius against the synthetic law D = C sqrt(T) exp(-Delta / T) of known Delta
(the seed's Eq. dxib at fixed phi): exact data give Delta back to rounding; noisy data (ln D
Gaussian with the stated D_error / D) give errors that cover the truth at the Gaussian rates."""
import numpy as np
import pytest

import granudiff

DELTA, LN_C = 3.7, -1.3
T = np.array([0.5, 0.7, 0.9, 1.2, 1.6, 2.0])


def law(t):
    return np.exp(LN_C) * np.sqrt(t) * np.exp(-DELTA / t)


def test_exact_law_gives_delta_back_to_rounding():
    # Reference: the law itself; tolerance 1e-10 relative (double rounding of exp and log).
    b = granudiff.arrhenius(T, law(T), 0.03 * law(T))
    assert b["Delta"] == pytest.approx(DELTA, rel=1e-10)
    assert b["ln_prefactor"] == pytest.approx(LN_C, rel=1e-10)
    assert b["chi2"] < 1e-16 and b["dof"] == len(T) - 2
    assert np.max(np.abs(b["residuals"])) < 1e-12


def test_errors_cover_the_truth_at_the_stated_rate():
    # 4000 synthetic data sets, ln D_i = ln D_true_i + s_i N(0, 1), D_error_i = s_i D_i.
    # Reference: a Gaussian estimate with the right error lies within 1 (2) errors of the truth
    # in 68.27 (95.45) % of the sets; tolerance 4 binomial sd (0.029, 0.013). The mean chi2 is
    # dof = 4 within 4 sd of its mean (sqrt(2 dof / M) each: 0.18).
    rng = np.random.default_rng(20260101)
    m = 4000
    s = np.linspace(0.02, 0.1, len(T))
    pulls, chi2 = np.empty(m), np.empty(m)
    for k in range(m):
        d = law(T) * np.exp(s * rng.standard_normal(len(T)))
        b = granudiff.arrhenius(T, d, s * d)
        pulls[k] = (b["Delta"] - DELTA) / b["Delta_error"]
        chi2[k] = b["chi2"]
    for width, rate in ((1, 0.6827), (2, 0.9545)):
        within = np.mean(np.abs(pulls) <= width)
        assert abs(within - rate) < 4 * np.sqrt(rate * (1 - rate) / m), (width, within)
    assert abs(np.mean(pulls)) < 4 / np.sqrt(m)
    assert abs(np.mean(chi2) - (len(T) - 2)) < 4 * np.sqrt(2 * (len(T) - 2) / m)


def test_fitting_ln_d_would_be_biased_by_about_half_t():
    # Why the sqrt(T) is divided out: the line through ln D has slope -(Delta + T/2) locally;
    # over T = 0.5 .. 2 the barrier it gives is off by more than 0.3 (a guard that the
    # synthetic law above actually discriminates the two fits).
    x, y = 1 / T, np.log(law(T))
    wrong = -np.polyfit(x, y, 1)[0]
    assert wrong - DELTA > 0.3
    assert granudiff.arrhenius(T, law(T), 0.03 * law(T))["Delta"] == pytest.approx(DELTA)


@pytest.mark.parametrize("args, word", [
    (([1.0, 2.0], [1.0], [0.1, 0.1]), "lengths"),
    (([1.0], [1.0], [0.1]), "at least 2"),
    (([1.0, -2.0], [1.0, 1.0], [0.1, 0.1]), "T[1]"),
    (([1.0, 2.0], [1.0, 0.0], [0.1, 0.1]), "D[1]"),
    (([1.0, 2.0], [1.0, 1.0], [0.1, np.nan]), "D_error[1]"),
])
def test_bad_input_is_refused_naming_the_entry(args, word):
    with pytest.raises(ValueError, match=word.replace("[", r"\[").replace("]", r"\]")):
        granudiff.arrhenius(*args)
