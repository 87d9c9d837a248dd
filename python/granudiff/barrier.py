"""The Arrhenius barrier at fixed phi: granudiff.arrhenius(T, D, D_error).

The seed's Eq. dxib, D ~ sigma sqrt(T/m) exp(-Delta/T) (phi_J - phi)^(nu theta), gives at fixed
phi the straight line ln(D / sqrt(T)) = a - Delta / T in 1/T. It is fitted by weighted least
squares with the errors of ln D, D_error / D (T taken as exact). Fitting ln D instead would fold
the prefactor's (1/2) ln T into the slope and bias Delta by about T/2 (README "Python package").
"""
import numpy as np


def arrhenius(T, D, D_error):
    """Returns dict(Delta, Delta_error, ln_prefactor, ln_prefactor_error, residuals, chi2, dof):
    the line ln(D / sqrt(T)) = ln_prefactor - Delta / T; residuals = data - line in ln units;
    chi2 = sum (residual / (D_error / D))^2 with dof = len(T) - 2. The errors are those of the
    weighted fit with the given D_error (not rescaled by chi2 / dof)."""
    T, D, D_error = (np.asarray(v, dtype=float).ravel() for v in (T, D, D_error))
    if not len(T) == len(D) == len(D_error):
        raise ValueError("granudiff.arrhenius: T, D, D_error have lengths %d, %d, %d; they must "
                         "be equal" % (len(T), len(D), len(D_error)))
    if len(T) < 2:
        raise ValueError("granudiff.arrhenius: %d points; a line needs at least 2" % len(T))
    for name, v in (("T", T), ("D", D), ("D_error", D_error)):
        bad = ~(np.isfinite(v) & (v > 0))
        if bad.any():
            i = int(np.argmax(bad))
            raise ValueError("granudiff.arrhenius: %s[%d] = %r; must be finite and > 0"
                             % (name, i, v[i]))
    x = 1.0 / T
    y = np.log(D / np.sqrt(T))
    w = (D / D_error) ** 2
    x_mean = np.sum(w * x) / np.sum(w)
    sxx = np.sum(w * (x - x_mean) ** 2)
    slope = np.sum(w * (x - x_mean) * y) / sxx
    intercept = np.sum(w * y) / np.sum(w) - slope * x_mean
    residuals = y - (intercept + slope * x)
    return dict(Delta=float(-slope), Delta_error=float(np.sqrt(1.0 / sxx)),
                ln_prefactor=float(intercept),
                ln_prefactor_error=float(np.sqrt(1.0 / np.sum(w) + x_mean**2 / sxx)),
                residuals=residuals, chi2=float(np.sum(w * residuals**2)), dof=len(T) - 2)
