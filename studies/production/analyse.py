#!/usr/bin/python3
"""The production study's scaling analysis (issue "The production study", items 3 to 5;
README "Production study" and studies/production/REPORT.md):

    analyse.py [--extracts DIR] [--out DIR] [--report REPORT.md]

reads every per-run extract (scripts/extract.py; DIR/<series>/phi*_T*_seed*.json or a flat
DIR/*.json, the series then from run.tag) and writes into --out: diffusion.csv (D per state
point, seeds combined), summary.json (every fitted number with its error), claims.md (the seed's
value beside ours for every claim, also put into REPORT.md between its markers) and the figures
(*.png). Every fit follows the seed's own
equations, cited by their labels in the seed's source:
  Eq. x2t   <d^2> ~ A t^eta2 (t << t_xi), ~ D t (t >> t_xi): the seed's D has no factor 4;
            the run files' D is Einstein's, <d^2> = 4 D t, so D_seed = 4 D wherever compared;
  Eq. dxib  D ~ sigma sqrt(T/m) exp(-Delta(phi)/T) (phi_J - phi)^(nu theta), theta = d_w - 2;
  Eq. delta2 Delta(phi)/Delta_J = 1 + C (phi - phi_J)/phi_J, C = 3 (N_cal + 1)/2;
  Eq. deltax Delta_J = T phi_J/N_cal + Kn sigma^(5/2) (phi_J/N_cal)^(3/2);
  Eqs. xi, txi, tauT  xi = sigma (phi_J - phi)^-nu, t_xi = tau_hop (xi/sigma)^d_w,
            tau_hop = (sigma_bar/sqrt(T/m)) exp(Delta/T);
  Eqs. d2tscal, g  <d^2>/xi^2 = G(t/t_xi), G ~ y^(2/d_w) (y << 1), ~ y (y >> 1);
  Eq. pdf1  P(d_x, t) = f(d_x/sqrt(<d_x^2>))/sqrt(<d_x^2>);
  Eq. diff  granular gas D ~ sqrt(T/(m phi)) sigma_bar.
A part that lacks data says so ("not yet: N of M runs") in claims.md and summary.json instead of
failing; what each part used is printed.
"""
import argparse
import csv
import glob
import json
import math
import os
import sys
import tomllib
import warnings

import numpy as np
from scipy import optimize, stats

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
sys.path.insert(0, os.path.join(HERE, "scripts"))
sys.path.insert(0, HERE)
import granudiff  # noqa: E402
import ensemble  # noqa: E402  (scripts/ensemble.py: the one place seeds are combined)
import campaign  # noqa: E402  (the series and their grids: config.yaml + series/*.yaml)

# Units (README "The model"): lengths in small diameters, m = 1, T = m<v^2>/2 (Eq. temp).
SIGMA = 1.0                # the seed's sigma in Eqs. xi, txi, dxib: the unit of length
SIGMA_BAR = (1.0 + 1.4) / 2  # mean diameter of the 50:50 mixture (Eqs. tau, tauT, diff)
MASS = 1.0
KN = 2e5                   # the seed's Kn (Eq. deltax)
THETA = 2.0                # theta = d_w - 2 (Eq. dxib2: d_w = 4)
D_W = 2.0 + THETA
PHI_J_MAX = 0.91           # upper bound of a fitted phi_J: beyond the densest packing of disks
# The seed's numbers and the project's own references (issue "The production study").
SEED = dict(phi_J=0.838, C=25.72, N_cal=16, nu=0.48, nu_error=0.024, Delta_J=10.0, eta2=0.5,
            x_high_phi=1.5, x_low_phi=1.8, d_w=4.0, phis=(0.822, 0.8319), T_fig=1.167)
PHI_J_JAM = 0.821          # granudiff jam, athermal, N = 1000 to 4000
PHI_J_FRICTIONLESS = 0.841
MIN_COUNTS = 10            # PDF bins used in fits and collapses hold at least this many counts
PDF_FLOOR = 1e-3           # the seed: below this the PDFs are noisy (Sec. extract)


# ----------------------------------------------------------------------------- reading
def num(v):
    """A JSON value as float: None (NaN in the extract) -> nan."""
    return float("nan") if v is None else float(v)


def arr(v):
    """A JSON list as a float array, None -> nan."""
    return np.array([num(x) for x in v], dtype=float)


def load_extracts(root):
    """Every extract under root (recursively), each the extract's dict with 'path' and
    'series' (run.tag, else the directory name) added; sorted by series, phi, T, seed."""
    runs = []
    for path in sorted(glob.glob(os.path.join(root, "**", "*.json"), recursive=True)):
        with open(path) as fh:
            r = json.load(fh)
        if "run" not in r:
            continue
        r["path"] = path
        r["series"] = r["run"].get("tag") or os.path.basename(os.path.dirname(path))
        runs.append(r)
    runs.sort(key=lambda r: (r["series"], r["run"]["phi"], r["run"]["temperature_target"],
                             r["run"]["seed"]))
    return runs


def expected_runs():
    """Runs per series of the production grid (config.yaml with series/*.yaml, campaign.load)."""
    out = {}
    for series in campaign.SERIES:
        config, _ = campaign.load(series)
        out[series] = len(config["phi"]) * len(config["temperature"]) * len(config["seeds"])
    return out


def background_gamma():
    """agitation.gamma of the study's scene (config.yaml 'scene'): a free disk has D = T/(m gamma)."""
    config, _ = campaign.load("sweep")
    with open(os.path.join(HERE, "..", "..", config["scene"]), "rb") as fh:
        return float(tomllib.load(fh)["agitation"]["gamma"])


def runs_of(series, counts, expected):
    """'N of M runs' for a series; the revision check has one run per build the campaign ran on."""
    if series == "revision-check":
        return f"{counts.get(series, 0)} builds checked"
    return f"{counts.get(series, 0)} of {expected.get(series, '?')} runs"


def not_yet(have, of, what="runs"):
    return f"not yet: {have} of {of} {what}"


# ----------------------------------------------------------------------------- seeds combined
def combine(values, errors=None):
    """Seeds of one state point as (mean, error, n): scripts/ensemble.combine over the finite
    values; the error is the seeds' spread sd/sqrt(n), or the runs' own errors sqrt(sum e^2)/n
    where there is a single seed (then marked by n = 1)."""
    values = np.asarray(values, dtype=float)
    errors = np.full_like(values, np.nan) if errors is None else np.asarray(errors, dtype=float)
    ok = np.isfinite(values)
    if not ok.any():
        return float("nan"), float("nan"), 0
    mean, spread, own = ensemble.combine(list(values[ok]), list(errors[ok]))
    return float(mean), float(spread if ok.sum() > 1 else own), int(ok.sum())


def fit_error(runs, key, err_key):
    """The error a fit weighs a combined quantity with: the larger of the seeds' spread and the
    runs' own errors (a spread of 2 seeds is itself uncertain by about 70 %)."""
    v = np.array([num(r["fit"].get(key)) for r in runs])
    e = np.array([num(r["fit"].get(err_key)) for r in runs])
    ok = np.isfinite(v)
    _, spread, own = ensemble.combine(list(v[ok]), list(e[ok])) if ok.any() else (0, np.nan, np.nan)
    return float(np.nanmax([spread, own]))


def group_points(runs):
    """State points: runs grouped by (series, phi, T target, N), seeds combined. Each point:
    phi, T (measured, mean), T_target, D (Einstein), D_error (seeds' spread), D_fit_error (what
    fits weigh by, fit_error), seeds, steps, Gamma, P_kinetic, P_contact, diffusive (seeds whose
    window is diffusive), series, n, runs."""
    groups = {}
    for r in runs:
        q = r["run"]
        groups.setdefault((r["series"], q["phi"], q["temperature_target"], q["n"]), []).append(r)
    points = []
    for (series, phi, target, n), rs in sorted(groups.items()):
        fits = [r.get("fit", {}) for r in rs]
        D, D_err, seeds = combine([num(f.get("D")) for f in fits], [num(f.get("D_error")) for f in fits])
        T, T_err, _ = combine([r["summary"]["temperature"] for r in rs],
                              [r["summary"]["temperature_error"] for r in rs])
        s = lambda k: combine([num(r["summary"].get(k)) for r in rs])[0]  # noqa: E731
        points.append(dict(
            series=series, phi=float(phi), T_target=float(target), n=int(n), T=T, T_error=T_err,
            D=D, D_error=D_err, D_fit_error=fit_error([r for r in rs if "fit" in r], "D", "D_error")
            if all("fit" in r for r in rs) else float("nan"),
            seeds=seeds, steps=int(max(r["run"]["steps"] for r in rs)),
            Gamma=combine([r["run"]["Gamma"] for r in rs])[0], P_kinetic=s("pressure_kinetic"),
            P_contact=s("pressure_contact"),
            diffusive=sum(1 for f in fits if f and num(f.get("not_diffusive")) == 0),
            runs=rs))
    return points


def series_points(points, series):
    return [p for p in points if p["series"] == series]


def mean_curve(runs, key, err_key=None):
    """<key>(t) averaged over the seeds on their common lag grid: (lag_time, mean, error). The
    error is the seeds' spread sd/sqrt(n); with err_key the larger of that and the runs' own
    block errors sqrt(sum e^2)/n (as fit_error: a spread of 2 seeds is itself uncertain)."""
    curves = [(arr(r["displacement"]["lag_time"]), arr(r["displacement"][key]),
               arr(r["displacement"][err_key]) if err_key else None)
              for r in runs if "displacement" in r]
    if not curves:
        return None
    n = min(len(c[0]) for c in curves)
    t = curves[0][0][:n]
    curves = [c for c in curves if np.allclose(c[0][:n], t)]
    v = np.array([c[1][:n] for c in curves])
    mean = v.mean(axis=0)
    spread = v.std(axis=0, ddof=1) / math.sqrt(len(curves)) if len(curves) > 1 else np.full(n, np.nan)
    if not err_key:
        return t, mean, spread
    own = np.sqrt(np.sum([c[2][:n] ** 2 for c in curves], axis=0)) / len(curves)
    return t, mean, np.fmax(spread, own)


def fit_range(run, key):
    """A run's fit range [t0, t1] from its fit attributes (nan where absent)."""
    v = run.get("fit", {}).get(key) or [None, None]
    return num(v[0]), num(v[1])


# ----------------------------------------------------------------------------- D(phi, T)
def write_diffusion_csv(points, path):
    """diffusion.csv: one line per state point of every series (D Einstein, <d^2> = 4 D t)."""
    fields = ["phi", "T", "T_target", "D", "D_error", "seeds", "steps", "Gamma", "P_kinetic",
              "P_contact", "diffusive", "series", "n"]
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        for p in points:
            w.writerow({k: (repr(p[k]) if isinstance(p[k], float) else p[k]) for k in fields})


# ----------------------------------------------------------------------------- Delta(phi)
def arrhenius_by_phi(points, min_T=2):
    """Delta(phi) from the weighted line ln(D/sqrt(T)) = a - Delta/T at each phi (Eq. dxib;
    granudiff.arrhenius, weights D_fit_error), with the line's residuals as the test of a
    T-independent Delta: chi2, dof and the p-value P(chi2' > chi2). Points of finite D only."""
    by_phi = {}
    for p in points:
        if math.isfinite(p["D"]) and p["D"] > 0 and math.isfinite(p["D_fit_error"]) and p["D_fit_error"] > 0:
            by_phi.setdefault(p["phi"], []).append(p)
    out = {}
    for phi, ps in sorted(by_phi.items()):
        if len(ps) < min_T:
            continue
        b = granudiff.arrhenius([p["T"] for p in ps], [p["D"] for p in ps],
                                [p["D_fit_error"] for p in ps])
        b["p_value"] = float(stats.chi2.sf(b["chi2"], b["dof"])) if b["dof"] > 0 else float("nan")
        b["T"] = [p["T"] for p in ps]
        b["residuals"] = [float(v) for v in b["residuals"]]
        out[phi] = b
    return out


def arrhenius_total(arr_fits):
    """The T-independence test over all phi: the summed chi2 and dof, and its p-value."""
    chi2 = sum(b["chi2"] for b in arr_fits.values())
    dof = sum(b["dof"] for b in arr_fits.values())
    return dict(chi2=chi2, dof=dof, p_value=float(stats.chi2.sf(chi2, dof)) if dof > 0 else float("nan"))


# ----------------------------------------------------------------------------- phi_J, nu theta
def fit_power_law(phi, lny, err):
    """ln y = c + p ln(phi_J - phi) by weighted least squares, phi_J free in (max phi, PHI_J_MAX]
    (Eq. dxib: p = nu theta). phi_J is found on its profile chi2 (c, p linear at fixed phi_J),
    the errors from the covariance of all three at the minimum, scaled by sqrt(chi2/dof) when
    that exceeds 1. Needs 4 distinct phi (one degree of freedom); returns None otherwise."""
    phi, lny, err = (np.asarray(v, dtype=float) for v in (phi, lny, err))
    if len(np.unique(phi)) < 4:
        return None
    w = 1.0 / err**2
    lo = phi.max()

    def linear(pj):
        x = np.log(pj - phi)
        A = np.vstack([np.ones_like(x), x]).T
        coef = np.linalg.solve(A.T @ (A * w[:, None]), A.T @ (w * lny))
        return coef, float(np.sum(w * (lny - A @ coef) ** 2))

    grid = lo + np.geomspace(1e-5, PHI_J_MAX - lo, 150)
    chi = np.array([linear(g)[1] for g in grid])
    k = int(np.argmin(chi))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    pj = optimize.minimize_scalar(lambda g: linear(g)[1], bounds=(a, b), method="bounded",
                                  options=dict(xatol=1e-9)).x if b > a else grid[k]
    (c, p), chi2 = linear(pj)
    dof = len(phi) - 3
    J = np.vstack([np.ones_like(phi), np.log(pj - phi), p / (pj - phi)]).T
    cov = np.linalg.pinv(J.T @ (J * w[:, None]))
    scale = max(1.0, chi2 / dof) if dof > 0 else 1.0
    cov = cov * scale
    at_bound = bool(pj - lo < 2e-5 or PHI_J_MAX - pj < 1e-4)
    return dict(phi_J=float(pj), phi_J_error=float(math.sqrt(cov[2, 2])), p=float(p),
                p_error=float(math.sqrt(cov[1, 1])), c=float(c), c_error=float(math.sqrt(cov[0, 0])),
                cov=cov.tolist(), chi2=chi2, dof=dof, scaled=scale > 1, at_bound=at_bound,
                n_points=int(len(phi)))


def fit_phi_j_nu(points, arr_fits):
    """phi_J and nu theta from y = D exp(Delta(phi)/T)/sqrt(T) ~ (phi_J - phi)^(nu theta) (Eq.
    dxib), per target T (each point with error sqrt((dD/D)^2 + (dDelta/T)^2)) and jointly (at
    fixed phi ln y is the Arrhenius intercept a(phi) at every T, so the joint fit is over a(phi)
    with its error: Delta's error enters once, not once per T). nu = (nu theta)/theta."""
    joint = None
    phis = sorted(arr_fits)
    if phis:
        joint = fit_power_law(phis, [arr_fits[f]["ln_prefactor"] for f in phis],
                              [arr_fits[f]["ln_prefactor_error"] for f in phis])
    per_T = {}
    for target in sorted({p["T_target"] for p in points}):
        ps = [p for p in points if p["T_target"] == target and p["phi"] in arr_fits
              and math.isfinite(p["D"]) and p["D"] > 0]
        if not ps:
            continue
        lny = [math.log(p["D"] / math.sqrt(p["T"])) + arr_fits[p["phi"]]["Delta"] / p["T"] for p in ps]
        err = [math.hypot(p["D_fit_error"] / p["D"], arr_fits[p["phi"]]["Delta_error"] / p["T"]) for p in ps]
        f = fit_power_law([p["phi"] for p in ps], lny, err)
        if f:
            per_T[target] = f
    for f in ([joint] if joint else []) + list(per_T.values()):
        f["nu"], f["nu_error"] = f["p"] / THETA, f["p_error"] / THETA
    spread = None
    if len(per_T) >= 2:
        nus = np.array([f["nu"] for f in per_T.values()])
        spread = dict(mean=float(nus.mean()), sd=float(nus.std(ddof=1)), min=float(nus.min()),
                      max=float(nus.max()))
    return dict(joint=joint, per_T={repr(k): v for k, v in per_T.items()}, nu_across_T=spread)


def fit_delta_line(arr_fits, phi_J, phi_J_error):
    """Eq. delta2 at the fitted phi_J: the weighted line Delta(phi) = u + v phi, Delta_J = u + v
    phi_J, C = v phi_J / Delta_J, N_cal = 2 C/3 - 1 (C = 3 (N_cal + 1)/2). Errors from the
    line's covariance and phi_J's error (taken as independent). Needs 3 phi."""
    phis = sorted(arr_fits)
    if len(phis) < 3:
        return None
    x = np.array(phis)
    y = np.array([arr_fits[f]["Delta"] for f in phis])
    e = np.array([arr_fits[f]["Delta_error"] for f in phis])
    (v, u), cov = np.polyfit(x, y, 1, w=1 / e, cov="unscaled")
    chi2 = float(np.sum(((y - (u + v * x)) / e) ** 2))
    dof = len(x) - 2
    DJ = u + v * phi_J
    C = v * phi_J / DJ
    # Gradients of Delta_J and C with respect to (v, u, phi_J).
    g_DJ = np.array([phi_J, 1.0, v])
    g_C = np.array([phi_J / DJ - v * phi_J**2 / DJ**2, -v * phi_J / DJ**2,
                    v / DJ - v * phi_J * v / DJ**2])
    full = np.zeros((3, 3))
    full[:2, :2] = cov
    full[2, 2] = phi_J_error**2
    DJ_err = math.sqrt(g_DJ @ full @ g_DJ)
    C_err = math.sqrt(g_C @ full @ g_C)
    return dict(Delta_J=float(DJ), Delta_J_error=DJ_err, C=float(C), C_error=C_err,
                N_cal=float(2 * C / 3 - 1), N_cal_error=2 * C_err / 3, slope=float(v),
                intercept=float(u), chi2=chi2, dof=dof,
                p_value=float(stats.chi2.sf(chi2, dof)) if dof > 0 else float("nan"))


def delta_x(T, phi_J, N_cal):
    """Eq. deltax: Delta_J = T phi_J/N_cal + Kn sigma^(5/2) (phi_J/N_cal)^(3/2)."""
    return T * phi_J / N_cal + KN * SIGMA**2.5 * (phi_J / N_cal) ** 1.5


# ----------------------------------------------------------------------------- scales
def scales(phi, T, Delta, phi_J, nu, d_w=D_W):
    """xi = sigma (phi_J - phi)^-nu (Eq. xi), tau_hop = (sigma_bar/sqrt(T/m)) exp(Delta/T) (Eqs.
    tau, tauT), t_xi = tau_hop (xi/sigma)^d_w (Eq. txi): no free scale. nan above phi_J."""
    if not phi < phi_J:
        return float("nan"), float("nan"), float("nan")
    xi = SIGMA * (phi_J - phi) ** (-nu)
    tau_hop = SIGMA_BAR / math.sqrt(T / MASS) * math.exp(Delta / T)
    return xi, tau_hop, tau_hop * (xi / SIGMA) ** d_w


def curve_window(run, t, d2):
    """The lags a collapse uses: from the run's crossover-fit start (past the ballistic head;
    else eta2's range start, else the first lag whose local log slope is below 1.2) to its D
    window's end (the longest lag <= run/16, where every block holds origins)."""
    t0, _ = fit_range(run, "crossover_fit_range")
    if not math.isfinite(t0):
        t0, _ = fit_range(run, "eta2_fit_range")
    if not math.isfinite(t0):
        s = np.diff(np.log(d2)) / np.diff(np.log(t))
        k = np.flatnonzero(s < 1.2)
        t0 = t[k[0]] if k.size else t[0]
    _, t1 = fit_range(run, "D_fit_range")
    if not math.isfinite(t1):
        t1 = t[-1]
    return (t >= t0 * (1 - 1e-9)) & (t <= t1 * (1 + 1e-9))


# ----------------------------------------------------------------------------- collapse of <d^2>
def collapse_curves(points, Delta_of, phi_J, nu, d_w=D_W):
    """Each point's <d^2>/xi^2 against t/t_xi (Eq. d2tscal) over its curve_window: a list of
    dict(point, y, G, err) with err the error of ln G (seeds' spread)."""
    out = []
    for p in points:
        Delta = Delta_of(p)
        if Delta is None or not math.isfinite(Delta):
            continue
        xi, _, t_xi = scales(p["phi"], p["T"], Delta, phi_J, nu, d_w)
        c = mean_curve(p["runs"], "d2", "d2_error")
        if c is None or not math.isfinite(t_xi):
            continue
        t, d2, e = c
        m = curve_window(p["runs"][0], t, d2) & np.isfinite(d2) & (d2 > 0)
        if m.sum() < 3:
            continue
        err = np.where(np.isfinite(e[m]) & (e[m] > 0), e[m] / d2[m], 0.01)
        out.append(dict(point=p, y=t[m] / t_xi, G=d2[m] / xi**2, err=err, xi=xi, t_xi=t_xi))
    return out


def spread_quality(curves, xkey, ykey, ekey=None, logx=True, grid_points=50):
    """The quality of a collapse: on a common grid of (log) x, the curves' ln y interpolated,
    at every grid point covered by >= 2 curves the sd of ln y between the curves; returns
    rms (the rms of that sd, ln units), reduced (mean between-curve variance / mean squared
    error of the curves there: about 1 when the curves agree within their errors), points."""
    if len(curves) < 2:
        return None
    X = [np.log(c[xkey]) if logx else c[xkey] for c in curves]
    lo, hi = min(x.min() for x in X), max(x.max() for x in X)
    grid = np.linspace(lo, hi, grid_points)
    var, err2 = [], []
    for g in grid:
        vals, errs = [], []
        for x, c in zip(X, curves):
            if x.min() <= g <= x.max():
                order = np.argsort(x)
                vals.append(np.interp(g, x[order], np.log(c[ykey])[order]))
                if ekey:
                    errs.append(np.interp(g, x[order], c[ekey][order]))
        if len(vals) >= 2:
            var.append(np.var(vals, ddof=1))
            err2.append(np.mean(np.square(errs)) if errs else np.nan)
    if not var:
        return None
    out = dict(rms=float(math.sqrt(np.mean(var))), points=len(var))
    if ekey:
        out["reduced"] = float(np.mean(var) / np.mean(err2))
    return out


def G_model(params, y):
    """The collapse function of Eq. g in the crossover form of the run files' D fit (README
    "The D fit"): ln G = ln g0 + ln y + ((1 - eta)/beta) ln(1 + (y_x/y)^beta); G ~ y^eta for
    y << y_x, g0 y for y >> y_x. params = (ln g0, ln y_x, beta, eta)."""
    lng0, lnyx, beta, eta = params
    ly = np.log(y)
    return lng0 + ly + (1 - eta) / beta * np.logaddexp(0.0, beta * (lnyx - ly))


def fit_G(curves):
    """G fitted to every collapsed curve at once, each lag weighted by its own ln error (floored
    at 1 %): least squares in ln G, beta started at 0.5, 1, 2, 4; returns dict(params, cov,
    rms) or None (fewer than 6 lags)."""
    if not curves:
        return None
    y = np.concatenate([c["y"] for c in curves])
    G = np.concatenate([c["G"] for c in curves])
    e = np.maximum(np.concatenate([c["err"] for c in curves]), 0.01)
    if len(y) < 6:
        return None
    best = None
    slope = np.polyfit(np.log(y), np.log(G), 1)
    for beta in (0.5, 1.0, 2.0, 4.0):
        x0 = [np.log(G[-1] / y[-1]), np.log(np.median(y)), beta, min(max(slope[0], 0.05), 0.95)]
        try:
            r = optimize.least_squares(lambda q: (G_model(q, y) - np.log(G)) / e, x0,
                                       bounds=([-50, -50, 0.1, 0.0], [50, 50, 20, 1.0]))
        except ValueError:
            continue
        if best is None or r.cost < best.cost:
            best = r
    if best is None:
        return None
    dof = max(len(y) - 4, 1)
    s2 = 2 * best.cost / dof
    cov = np.linalg.pinv(best.jac.T @ best.jac) * max(s2, 1.0)
    return dict(params=best.x.tolist(), cov=cov.tolist(), reduced_chi2=float(s2),
                rms=float(np.sqrt(np.mean((G_model(best.x, y) - np.log(G)) ** 2))),
                y_range=[float(y.min()), float(y.max())], lags=int(len(y)))


# ----------------------------------------------------------------------------- PDFs
def pdf_lags(run, min_origins=16):
    """A run's PDF lags usable for a shape (samples >= min_origins x N values per component):
    list of dict(t, u_edges, f_x, f_y, counts_x, counts_y, kurt_x, kurt_y) in the variables of
    Eq. pdf1: u = d_x/sqrt(<d_x^2>) with the lag's exact moment d2x, f = sqrt(<d_x^2>) P."""
    pdf = run.get("pdf")
    if not pdf:
        return []
    out = []
    for i, t in enumerate(pdf["lag_time"]):
        samples = num(pdf["samples"][i])
        if not samples >= min_origins * run["run"]["n"]:
            continue
        edges = np.asarray(pdf["bin_edges"][i], dtype=float)
        width = np.diff(edges)
        entry = dict(t=float(t), samples=samples)
        for ax in ("x", "y"):
            s2, s4 = num(pdf["d2" + ax][i]), num(pdf["d4" + ax][i])
            dens = arr(pdf[ax][i])
            scale = math.sqrt(s2)
            entry["u_edges_" + ax] = edges / scale
            entry["f_" + ax] = dens * scale
            entry["counts_" + ax] = dens * samples * width
            entry["d2" + ax] = s2
            entry["kurt_" + ax] = s4 / s2**2
        out.append(entry)
    return out


def tail_weight(u_edges, f, u_cut=3.0):
    """P(|u| > u_cut) of a binned density f on edges u_edges (bins cut at u_cut pro rata)."""
    lo, hi = u_edges[:-1], u_edges[1:]
    inside = np.clip(np.minimum(hi, -u_cut) - lo, 0, None) + np.clip(hi - np.maximum(lo, u_cut), 0, None)
    return float(np.nansum(f * inside))


def fold(u_edges, f, counts):
    """A symmetric binned density folded onto |u|: (|u| centres, f averaged over the two
    sides, counts summed), bins of >= MIN_COUNTS counts on both sides."""
    c = 0.5 * (u_edges[:-1] + u_edges[1:])
    n = len(c) // 2
    right, left = slice(n, None), slice(n - 1, None, -1)
    uc = 0.5 * (c[right] - c[left])
    ff = 0.5 * (f[right] + f[left])
    cc = counts[right] + counts[left]
    ok = (counts[right] >= MIN_COUNTS) & (counts[left] >= MIN_COUNTS) & (ff > 0)
    return uc[ok], ff[ok], cc[ok]


def stretched_tail(u, f, counts, u_min=1.5):
    """The PDF's tail, f(|u|) = a exp(-(|u|/u0)^beta) for |u| >= u_min, by least squares in
    ln f with Poisson weights sqrt(counts) (overlapping origins correlate the counts, so the
    error is a lower bound): dict(beta, beta_error, u0, a, bins) or None (fewer than 4 bins).
    Gaussian: beta = 2; exponential: 1."""
    m = (u >= u_min) & (counts >= MIN_COUNTS)
    if m.sum() < 4:
        return None
    uu, lf, w = u[m], np.log(f[m]), np.sqrt(counts[m])
    best = None
    for b0 in (0.7, 1.2, 2.0):
        r = optimize.least_squares(
            lambda q: (q[0] - np.exp(q[2] * (np.log(uu) - q[1])) - lf) * w,
            [lf[0] + 1, 0.0, b0], bounds=([-50, -5, 0.05], [50, 5, 10]))
        if best is None or r.cost < best.cost:
            best = r
    dof = max(int(m.sum()) - 3, 1)
    cov = np.linalg.pinv(best.jac.T @ best.jac) * max(2 * best.cost / dof, 1.0)
    return dict(beta=float(best.x[2]), beta_error=float(math.sqrt(cov[2, 2])),
                u0=float(math.exp(best.x[1])), ln_a=float(best.x[0]), bins=int(m.sum()))


def cached_pdf_lags(run):
    """pdf_lags(run), computed once per run (the prediction test asks for it per point left out)."""
    if "pdf_lags_cache" not in run:
        run["pdf_lags_cache"] = pdf_lags(run)
    return run["pdf_lags_cache"]


def pdf_point_shape(p, t_xi=None):
    """One state point's PDF for the collapse: the run's lag chosen as the longest usable lag
    at or beyond t_xi (the seed's Fig. testpdf: a time in the diffusive regime), else the
    longest usable one; f_x of every seed at that lag on a common u grid (mean over seeds, and
    their spread), the exact kurtosis d4x/d2x^2 (mean, spread), P(|u| > 3), the folded tail.
    None without a usable lag."""
    lags = [cached_pdf_lags(r) for r in p["runs"]]
    if not lags or not all(lags):
        return None
    common = sorted(set.intersection(*[{round(e["t"], 9) for e in L} for L in lags]))
    if not common:
        return None
    pick = [t for t in common if t_xi is not None and math.isfinite(t_xi) and t >= t_xi]
    t = pick[-1] if pick else common[-1]
    cache = p.setdefault("shape_cache", {})
    if t not in cache:
        cache[t] = shape_of([next(e for e in L if round(e["t"], 9) == t) for L in lags], t)
    return cache[t]


U_GRID = np.linspace(-10, 10, 201)


def on_grid(u_edges, f, counts):
    """A binned density at the centres of U_GRID's cells by linear interpolation of ln f over
    the bins with >= MIN_COUNTS counts (nan outside them)."""
    c = 0.5 * (u_edges[:-1] + u_edges[1:])
    ok = counts >= MIN_COUNTS
    out = np.full(U_GRID.shape, np.nan)
    if ok.sum() < 2:
        return out
    inside = (U_GRID >= c[ok].min()) & (U_GRID <= c[ok].max())
    out[inside] = np.exp(np.interp(U_GRID[inside], c[ok], np.log(np.maximum(f[ok], 1e-300))))
    return out


def shape_of(entries, t):
    """The shape numbers of one lag over seeds (entries: pdf_lags entries of each seed)."""
    fs = np.array([on_grid(e["u_edges_x"], e["f_x"], e["counts_x"]) for e in entries])
    kurt = [e["kurt_x"] for e in entries]
    k_mean, k_err, _ = combine(kurt)
    tails = [tail_weight(e["u_edges_x"], e["f_x"]) for e in entries]
    tail_mean, tail_err, _ = combine(tails)
    folded = [fold(e["u_edges_x"], e["f_x"], e["counts_x"]) for e in entries]
    u = np.concatenate([q[0] for q in folded])
    f = np.concatenate([q[1] for q in folded])
    cnt = np.concatenate([q[2] for q in folded])
    with warnings.catch_warnings():  # all-nan columns (u beyond every bin) stay nan
        warnings.simplefilter("ignore", RuntimeWarning)
        f_mean = np.nanmean(fs, axis=0) if len(fs) else None
        lnf_err = (np.nanstd(np.log(fs), axis=0, ddof=1) / math.sqrt(len(fs))
                   if len(fs) > 1 else np.full(U_GRID.shape, np.nan))
    iso = [abs(e["d2x"] / e["d2y"] - 1) for e in entries]
    return dict(t=t, f=f_mean, lnf_err=lnf_err, kurtosis=k_mean, kurtosis_error=k_err,
                kurtosis_y=float(np.mean([e["kurt_y"] for e in entries])),
                tail3=tail_mean, tail3_error=tail_err, tail=stretched_tail(u, f, cnt),
                folded=(u, f, cnt), isotropy_d2=float(np.max(iso)), entries=entries)


def pdf_collapse(shapes):
    """Eq. pdf1 tested: f of every state point on U_GRID; the shape's collapse quality is the
    rms between-point sd of ln f where f > PDF_FLOOR (spread_quality on U_GRID, linear in u),
    with its reduced form against the seeds' spread; and the kurtosis across points: mean, sd,
    sd over the rms of the seeds' errors (Gaussian: kurtosis 3), and the pooled tail fit."""
    good = [s for s in shapes if s is not None and s["f"] is not None]
    if len(good) < 2:
        return None
    curves = []
    for s in good:
        m = np.isfinite(s["f"]) & (s["f"] > PDF_FLOOR)
        if m.sum() < 3:
            continue
        e = np.where(np.isfinite(s["lnf_err"][m]), s["lnf_err"][m], 0.05)
        curves.append(dict(u=U_GRID[m], f=s["f"][m], err=np.maximum(e, 1e-3)))
    q = spread_quality(curves, "u", "f", "err", logx=False, grid_points=81)
    k = np.array([s["kurtosis"] for s in good])
    ke = np.array([s["kurtosis_error"] for s in good])
    ok = np.isfinite(ke) & (ke > 0)
    # Between-point sd of the kurtosis against the rms of its seeds' errors (about 1 when f is
    # one shape; a chi2 with the 2-seed errors would be dominated by chance-small spreads).
    ratio = float(k.std(ddof=1) / math.sqrt(np.mean(ke[ok] ** 2))) if ok.sum() > 1 else float("nan")
    u = np.concatenate([s["folded"][0] for s in good])
    f = np.concatenate([s["folded"][1] for s in good])
    c = np.concatenate([s["folded"][2] for s in good])
    return dict(quality=q, kurtosis_mean=float(k.mean()), kurtosis_sd=float(k.std(ddof=1)),
                kurtosis_spread_over_error=ratio, tail=stretched_tail(u, f, c),
                points=len(good), tail3_mean=float(np.mean([s["tail3"] for s in good])))


def pdf_scaled_quality(shapes, params, G):
    """The PDFs scaled by the variance the scaling predicts, <d_x^2> = xi^2 G(t/t_xi)/2 (Eqs.
    d2tscal, pdf1; isotropy), instead of their own: the spread of ln(s P) against d_x/s (s the
    predicted sd) between state points, where nu and d_w enter. params: point -> (xi, t_xi)."""
    curves = []
    for s, (xi, t_xi) in zip(shapes, params):
        if s is None or not math.isfinite(t_xi):
            continue
        pred = math.sqrt(xi**2 * math.exp(G_model(G["params"], np.array([s["t"] / t_xi]))[0]) / 2)
        e = s["entries"][0]
        own = math.sqrt(e["d2x"])
        u_edges = e["u_edges_x"] * own / pred
        fx = e["f_x"] * pred / own
        g = on_grid(u_edges, fx, e["counts_x"])
        m = np.isfinite(g) & (g > PDF_FLOOR)
        if m.sum() >= 3:
            curves.append(dict(u=U_GRID[m], f=g[m]))
    return spread_quality(curves, "u", "f", logx=False, grid_points=81)


# ----------------------------------------------------------------------------- exponents
def log_slope(t, v, lo, hi):
    """Slope of ln v against ln t over the lags in [lo, hi] (>= 3 lags), else nan."""
    m = (t >= lo * (1 - 1e-9)) & (t <= hi * (1 + 1e-9)) & np.isfinite(v) & (v > 0)
    if m.sum() < 3:
        return float("nan")
    return float(np.polyfit(np.log(t[m]), np.log(v[m]), 1)[0])


def exponents(points):
    """Per state point, seeds combined: eta2 and x from the runs' fits (<d^2> ~ A t^eta2, Eq.
    x2t; <d^4> ~ t^x, Eq. multi) and zeta(n) of <d^n> ~ t^zeta(n), n = 2, 4, 6, over each
    run's subdiffusive range (eta2_fit_range) and diffusive range (D_fit_range); d_w = 2/eta2."""
    out = []
    for p in points:
        rs = [r for r in p["runs"] if "fit" in r and "displacement" in r]
        if not rs:
            continue
        row = dict(phi=p["phi"], T=p["T"], T_target=p["T_target"], series=p["series"])
        for k in ("eta2", "x"):
            row[k], row[k + "_error"], row[k + "_seeds"] = combine(
                [num(r["fit"].get(k)) for r in rs], [num(r["fit"].get(k + "_error")) for r in rs])
        for name, key in (("sub", "eta2_fit_range"), ("diff", "D_fit_range")):
            for n, mom in ((2, "d2"), (4, "d4"), (6, "d6")):
                vals = []
                for r in rs:
                    lo, hi = fit_range(r, key)
                    vals.append(log_slope(arr(r["displacement"]["lag_time"]),
                                          arr(r["displacement"][mom]), lo, hi)
                                if math.isfinite(lo) else float("nan"))
                row[f"zeta{n}_{name}"], row[f"zeta{n}_{name}_error"], _ = combine(vals)
        out.append(row)
    return out


# ----------------------------------------------------------------------------- nucleation
def nucleation(points, txi_of):
    """The mobile fraction and l_nuc = sqrt(box area / mobile clusters) at each run's field
    interval nearest t_xi (in ln t), seeds combined, with xi for the comparison l_nuc ~ xi
    (Eq. xi; the seed's Sec. simresults) and the interval's distance from t_xi (factor)."""
    out = []
    for p in points:
        xi, t_xi = txi_of(p)
        vals = []
        for r in p["runs"]:
            f = r.get("fields")
            if not f or not f.get("intervals") or not math.isfinite(t_xi):
                continue
            iv = [i for i in f["intervals"] if not i.get("capped")] or f["intervals"]
            best = min(iv, key=lambda i: abs(math.log(i["interval_time"] / t_xi)))
            area = f["box"][0] * f["box"][1]
            lnuc = math.sqrt(area / best["mobile_clusters"]) if best["mobile_clusters"] > 0 else float("nan")
            vals.append((best["mobile_fraction"], lnuc, best["interval_time"]))
        if not vals:
            continue
        mf, mf_err, _ = combine([v[0] for v in vals])
        ln, ln_err, _ = combine([v[1] for v in vals])
        out.append(dict(phi=p["phi"], T=p["T"], T_target=p["T_target"], mobile_fraction=mf,
                        mobile_fraction_error=mf_err, l_nuc=ln, l_nuc_error=ln_err, xi=xi,
                        l_nuc_over_xi=ln / xi, interval_time=vals[0][2], t_xi=t_xi))
    return out


# ----------------------------------------------------------------------------- ageing, checks
def window_D(t, d2, lo, hi):
    """The window line <d^2> = 4 D t + c over the lags in [lo, hi], unweighted (the halves in
    the extracts carry no errors): D, or nan with fewer than 3 lags."""
    m = (t >= lo * (1 - 1e-9)) & (t <= hi * (1 + 1e-9)) & np.isfinite(d2)
    if m.sum() < 3:
        return float("nan")
    return float(np.polyfit(t[m], d2[m], 1)[0] / 4)


def ageing(points):
    """D of the first and the second half of every run (the window line over the run's own
    D_fit_range on the halves' <d^2>, window_D), seeds combined, and the ratio second/first."""
    out = []
    for p in points:
        D1, D2, ratio = [], [], []
        for r in p["runs"]:
            if "halves" not in r or "fit" not in r:
                continue
            t = arr(r["displacement"]["lag_time"])
            lo, hi = fit_range(r, "D_fit_range")
            a, b = (window_D(t, arr(h), lo, hi) for h in r["halves"])
            D1.append(a)
            D2.append(b)
            ratio.append(b / a)
        if not D1:
            continue
        row = dict(phi=p["phi"], T=p["T"], T_target=p["T_target"], series=p["series"])
        for k, v in (("D_first", D1), ("D_second", D2), ("ratio", ratio)):
            row[k], row[k + "_error"], row["seeds"] = combine(v)
        out.append(row)
    return out


def point_at(points, series, phi, T_target, n=None):
    for p in points:
        if (p["series"] == series and abs(p["phi"] - phi) < 1e-9 and abs(p["T_target"] - T_target) < 1e-9
                and (n is None or p["n"] == n)):
            return p
    return None


def compare(a, ea, b, eb):
    """a - b, its error (independent), and the difference in errors."""
    d, e = a - b, math.hypot(ea, eb)
    return dict(difference=d, error=e, sigmas=d / e if e > 0 else float("nan"),
                ratio=a / b if b else float("nan"))


def longest_alpha2(p):
    """alpha_2 at the longest lag common to the point's seeds, with its seeds' error."""
    c = mean_curve(p["runs"], "alpha2")
    if c is None:
        return float("nan"), float("nan"), float("nan")
    return float(c[0][-1]), float(c[1][-1]), float(c[2][-1])


def revision_check(points):
    """Each build that continued the campaign against its first (issue item 2): every
    revision-check run at 0.800/1.55 seed 1 (one per build) against the sweep's run of that
    seed made by another revision: T, P and D (each run's own errors); a list, or a not-yet
    string."""
    a = point_at(points, "revision-check", 0.8, 1.55)
    b = point_at(points, "sweep", 0.8, 1.55)
    if not a:
        return not_yet(0, 1)
    out = []
    for new in sorted(a["runs"], key=lambda r: r["run"]["git_revision"]):
        old = [r for r in (b["runs"] if b else [])
               if r["run"]["seed"] == new["run"]["seed"] and r["run"]["git_revision"] != new["run"]["git_revision"]]
        if not old:
            continue
        old = old[0]
        # Each revision calibrated its own Gamma (to agitation.calibration_tolerance): T and P
        # follow the Gamma, so the code is checked by D at the measured T and by T against
        # Gamma's ratio.
        row = dict(revisions=[new["run"]["git_revision"], old["run"]["git_revision"]],
                   Gamma_ratio=num(new["run"]["Gamma"]) / num(old["run"]["Gamma"]))
        for key, group, value, error in (("T", "summary", "temperature", "temperature_error"),
                                         ("P", "summary", "pressure", "pressure_error"),
                                         ("D", "fit", "D", "D_error")):
            va, ea, vb, eb = (num(r[group][k]) for r in (new, old) for k in (value, error))
            row[key] = dict(new=va, new_error=ea, old=vb, old_error=eb, compare=compare(va, ea, vb, eb))
        out.append(row)
    return out or "no sweep run of that seed by another revision"


def checks(points, arr_sweep, counts, gamma):
    """The study's checks (issue item 1): dt-check against the sweep at 0.828/1.16 (D and
    alpha_2 at the longest lag), the shifts of Delta(0.815) at half the dt (delta-dt) and with
    verlet (delta-stepper), D at N = 1000, 2000, 4000 at 0.815/1.55, the gas against Eq. diff
    (the seed's D = 4 D_Einstein) and against a free disk's D = T/(m gamma)."""
    out = {"revision_check": revision_check(points)}
    a, b = point_at(points, "dt-check", 0.828, 1.16), point_at(points, "sweep", 0.828, 1.16)
    if a and b:
        ta, aa, ea = longest_alpha2(a)
        tb, ab, eb = longest_alpha2(b)
        out["dt_check"] = dict(D_half_dt=a["D"], D_half_dt_error=a["D_error"], D=b["D"],
                               D_error=b["D_error"], D_compare=compare(a["D"], a["D_error"], b["D"], b["D_error"]),
                               alpha2_half_dt=aa, alpha2_half_dt_error=ea, alpha2=ab, alpha2_error=eb,
                               alpha2_lags=[ta, tb], alpha2_compare=compare(aa, ea, ab, eb))
    else:
        out["dt_check"] = not_yet(counts.get("dt-check", 0) + (2 if b else 0), 4)
    for series in ("delta-dt", "delta-stepper"):
        fits = arrhenius_by_phi(series_points(points, series))
        if 0.815 in fits and 0.815 in arr_sweep:
            f, s = fits[0.815], arr_sweep[0.815]
            out[series] = dict(Delta=f["Delta"], Delta_error=f["Delta_error"], Delta_sweep=s["Delta"],
                               Delta_sweep_error=s["Delta_error"],
                               shift=compare(f["Delta"], f["Delta_error"], s["Delta"], s["Delta_error"]))
        else:
            out[series] = not_yet(counts.get(series, 0), 10)
    sizes = []
    for series, n in (("sweep", None), ("size-2000", 2000), ("size-4000", 4000)):
        p = point_at(points, series, 0.815, 1.55, n)
        if p:
            sizes.append(dict(n=p["n"], D=p["D"], D_error=p["D_error"], T=p["T"], seeds=p["seeds"]))
    out["finite_size"] = sizes if len(sizes) >= 2 else not_yet(
        counts.get("size-2000", 0) + counts.get("size-4000", 0), 4)
    gas = []
    for p in series_points(points, "gas"):
        eq_diff = math.sqrt(p["T"] / (MASS * p["phi"])) * SIGMA_BAR
        free = p["T"] / (MASS * gamma)
        gas.append(dict(phi=p["phi"], T=p["T"], D=p["D"], D_error=p["D_error"],
                        D_seed=4 * p["D"], eq_diff=eq_diff, D_seed_over_eq_diff=4 * p["D"] / eq_diff,
                        D_free=free, D_over_free=p["D"] / free))
    out["gas"] = gas or not_yet(counts.get("gas", 0), 6)
    out["long"] = long_runs(points) or not_yet(counts.get("long", 0), 4)
    return out


def long_runs(points):
    """The series `long` (0.800, seed 1, 20 times the sweep's run time) against the sweep at
    the same (phi, T): the long run's D (diffusive where its window says so) against the
    sweep's seed-1 run (the same packing, prepared with the same seed), whose D is the crossover
    fit's, and against the sweep's seeds combined."""
    out = []
    for p in series_points(points, "long"):
        s = point_at(points, "sweep", p["phi"], p["T_target"])
        if not s:
            continue
        first = [r for r in s["runs"] if r["run"]["seed"] == p["runs"][0]["run"]["seed"] and "fit" in r]
        D1, e1 = (num(first[0]["fit"]["D"]), num(first[0]["fit"]["D_error"])) if first else (float("nan"),) * 2
        out.append(dict(phi=p["phi"], T_target=p["T_target"], diffusive=p["diffusive"],
                        D_method=p["runs"][0].get("fit", {}).get("D_method", ""),
                        D=p["D"], D_error=p["D_error"], D_same_seed=D1, D_same_seed_error=e1,
                        D_sweep=s["D"], D_sweep_error=s["D_error"],
                        same_seed=compare(D1, e1, p["D"], p["D_error"]),
                        sweep=compare(s["D"], s["D_error"], p["D"], p["D_error"])))
    return out


def preparation(points):
    """D at 0.828/1.16 from the fast compression against the sweep's quasistatic packings."""
    a, b = point_at(points, "fast-compression", 0.828, 1.16), point_at(points, "sweep", 0.828, 1.16)
    if not (a and b):
        return None
    return dict(D_fast=a["D"], D_fast_error=a["D_error"], D=b["D"], D_error=b["D_error"],
                compare=compare(a["D"], a["D_error"], b["D"], b["D_error"]))


# ----------------------------------------------------------------------------- the scaling fit
def scaling_fit(points):
    """Everything the scaling functions need, fitted on these points: the Arrhenius fits per
    phi, phi_J and nu theta jointly, Eq. delta2's line, the collapse curves and G. Returns a
    dict (missing parts None)."""
    arrh = arrhenius_by_phi(points)
    pj = fit_phi_j_nu(points, arrh)
    joint = pj["joint"]
    out = dict(arrhenius=arrh, phi_J=pj, delta_line=None, curves=[], G=None)
    if not joint:
        return out
    out["delta_line"] = fit_delta_line(arrh, joint["phi_J"], joint["phi_J_error"])
    Delta_of = lambda p: arrh[p["phi"]]["Delta"] if p["phi"] in arrh else None  # noqa: E731
    out["Delta_of"] = Delta_of
    out["curves"] = collapse_curves(points, Delta_of, joint["phi_J"], joint["nu"])
    out["G"] = fit_G(out["curves"])
    return out


def collapse_sensitivity(points, fit):
    """The <d^2> collapse's quality (spread_quality) at the fitted nu and d_w = 4, and with nu
    scaled by 0.8 ... 1.2 and d_w set to 3 ... 5 (the other held)."""
    j = fit["phi_J"]["joint"]
    res = {}
    for label, nu, dw in ([("fitted", j["nu"], D_W)]
                          + [(f"nu x {k:g}", j["nu"] * k, D_W) for k in (0.8, 0.9, 1.1, 1.2)]
                          + [(f"d_w = {d:g}", j["nu"], d) for d in (3.0, 3.5, 4.5, 5.0)]):
        curves = collapse_curves(points, fit["Delta_of"], j["phi_J"], nu, dw)
        res[label] = dict(nu=nu, d_w=dw, quality=spread_quality(curves, "y", "G", "err"))
    return res


# ----------------------------------------------------------------------------- prediction test
def predict_point(points, target, draws=0, rng=None):
    """Item 4: the scaling functions (Delta at the target's phi from its other temperatures,
    phi_J and nu theta jointly, G) fitted without the target point; its <d^2>(t) predicted as
    xi^2 G(t/t_xi) over its curve_window and compared with the measured curve, and its PDF at
    two lags (predict_pdf). z = (ln predicted - ln measured)/error_stat per lag, error_stat the
    measured curve's statistical error (seeds' spread). With draws > 0 the prediction's own
    error too: the spread of ln predicted over `draws` refits, each with (c, nu theta, phi_J)
    and the target's Delta drawn from their fitted errors and G refitted on the recollapsed
    curves (G absorbs much of a shift of phi_J or nu, so G must not be drawn on its own)."""
    rng = rng or np.random.default_rng(1)
    rest = [p for p in points if p is not target]
    fit = scaling_fit(rest)
    j = fit["phi_J"]["joint"]
    if not j or not fit["G"] or target["phi"] not in fit["arrhenius"] or not target["phi"] < j["phi_J"]:
        return None
    a = fit["arrhenius"][target["phi"]]
    t, d2, e = mean_curve(target["runs"], "d2", "d2_error")
    m = curve_window(target["runs"][0], t, d2)
    t, d2, e = t[m], d2[m], e[m]

    def ln_d2(pj, p, Delta, gpar):
        xi, _, t_xi = scales(target["phi"], target["T"], Delta, pj, p / THETA)
        return 2 * math.log(xi) + G_model(gpar, t / t_xi)

    lnpred = ln_d2(j["phi_J"], j["p"], a["Delta"], fit["G"]["params"])
    samples = []
    for _ in range(draws):
        c, p, pj = rng.multivariate_normal([j["c"], j["p"], j["phi_J"]], np.array(j["cov"]))
        if not pj > max(q["phi"] for q in points):
            continue
        G = fit_G(collapse_curves(rest, fit["Delta_of"], pj, p / THETA))
        if G:
            samples.append(ln_d2(pj, p, rng.normal(a["Delta"], a["Delta_error"]), G["params"]))
    err_pred = np.std(samples, axis=0, ddof=1) if len(samples) > 2 else np.full(t.shape, np.nan)
    err_stat = np.where(np.isfinite(e) & (e > 0), e / d2, np.nan)
    z = (lnpred - np.log(d2)) / err_stat
    out = dict(phi=target["phi"], T=target["T"], T_target=target["T_target"], lag_time=t.tolist(),
               d2=d2.tolist(), d2_predicted=np.exp(lnpred).tolist(),
               ln_error=(lnpred - np.log(d2)).tolist(), error_pred=err_pred.tolist(),
               error_stat=err_stat.tolist(), z=z.tolist(), draws=len(samples),
               rms_ln_error=float(np.sqrt(np.mean((lnpred - np.log(d2)) ** 2))),
               rms_error_pred=float(np.sqrt(np.nanmean(err_pred**2))) if samples else float("nan"),
               rms_error_stat=float(np.sqrt(np.nanmean(err_stat**2))),
               rms_z=float(np.sqrt(np.nanmean(z**2))), phi_J=j["phi_J"], nu=j["nu"])
    out["pdf"] = predict_pdf(rest, target, fit, j)
    return out


def predict_pdf(rest, target, fit, j):
    """The PDF part of predict_point: at two lags of the target, the predicted density
    f(d_x/s)/s against the measured one over the bins of >= MIN_COUNTS counts whose density
    (times s) exceeds PDF_FLOOR: rms of ln(predicted/measured), beside the seeds' spread of
    ln P there (the statistical error); and the predicted against the measured <d_x^2>."""
    shapes = []
    for p in rest:
        Delta = fit["Delta_of"](p)
        if Delta is None:
            continue
        shapes.append(pdf_point_shape(p, scales(p["phi"], p["T"], Delta, j["phi_J"], j["nu"])[2]))
    fs = np.array([s["f"] for s in shapes if s is not None])
    if not len(fs):
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        f_shape = np.nanmean(fs, axis=0)
    lags = [pdf_lags(r) for r in target["runs"]]
    if not lags or not all(lags):
        return None
    common = sorted(set.intersection(*[{round(e["t"], 9) for e in L} for L in lags]))
    if not common:
        return None
    xi, _, t_xi = scales(target["phi"], target["T"], fit["arrhenius"][target["phi"]]["Delta"],
                         j["phi_J"], j["nu"])
    out = []
    for t in sorted({common[0], common[-1]}):
        s2_pred = xi**2 * math.exp(G_model(fit["G"]["params"], np.array([t / t_xi]))[0]) / 2
        per_seed = []
        for L in lags:
            e = next(q for q in L if round(q["t"], 9) == t)
            s = math.sqrt(e["d2x"])
            c = 0.5 * (e["u_edges_x"][:-1] + e["u_edges_x"][1:]) * s  # d_x at the bin centres
            measured = e["f_x"] / s
            ok = np.isfinite(f_shape)
            predicted = np.exp(np.interp(c / math.sqrt(s2_pred), U_GRID[ok], np.log(f_shape[ok]),
                                         left=np.nan, right=np.nan)) / math.sqrt(s2_pred)
            use = (e["counts_x"] >= MIN_COUNTS) & (e["f_x"] > PDF_FLOOR) & np.isfinite(predicted)
            per_seed.append((c, measured, predicted, use, e["d2x"]))
        use = np.logical_and.reduce([q[3] for q in per_seed])
        meas = np.array([q[1] for q in per_seed])
        pred = per_seed[0][2]
        lnm = np.log(meas[:, use])
        stat = (np.std(lnm, axis=0, ddof=1) / math.sqrt(len(per_seed)) if len(per_seed) > 1
                else np.full(use.sum(), np.nan))
        err = np.log(pred[use]) - lnm.mean(axis=0)
        out.append(dict(lag_time=t, bins=int(use.sum()), d2x_measured=float(np.mean([q[4] for q in per_seed])),
                        d2x_predicted=s2_pred, rms_ln_error=float(np.sqrt(np.mean(err**2))),
                        rms_ln_stat=float(np.sqrt(np.mean(stat**2))) if stat.size else float("nan"),
                        d_x=per_seed[0][0][use].tolist(), P_measured=meas[:, use].mean(axis=0).tolist(),
                        P_predicted=pred[use].tolist()))
    return out


def prediction_test(points, headline=(0.815, 1.55)):
    """predict_point for every sweep point (leave one out), the headline point (the middle of
    the grid) in full with the prediction's own error, the others summarised (rms z against
    the statistical error, rms ln error)."""
    results = []
    head = None
    for p in points:
        headline_point = abs(p["phi"] - headline[0]) < 1e-9 and abs(p["T_target"] - headline[1]) < 1e-9
        r = predict_point(points, p, draws=40 if headline_point else 0)
        if r is None:
            continue
        if headline_point:
            head = r
        results.append({k: r[k] for k in ("phi", "T", "T_target", "rms_ln_error", "rms_error_pred",
                                         "rms_error_stat", "rms_z")})
    if head is None and results:
        mid = results[len(results) // 2]
        head = predict_point(points, next(p for p in points if p["phi"] == mid["phi"]
                                          and p["T_target"] == mid["T_target"]), draws=40)
    return dict(headline=head, all=results,
                median_rms_z=float(np.median([r["rms_z"] for r in results])) if results else float("nan"),
                fraction_rms_z_below_2=float(np.mean([r["rms_z"] < 2 for r in results])) if results else float("nan"))


# ----------------------------------------------------------------------------- seed comparisons
def twice(rows, key, T_target, phi_J, err_key=None):
    """A quantity compared with the seed twice (issue item 3): at the seed's phi of Figs. 1 to 3
    (0.822, 0.8319), once at equal phi (our nearest grid phi) and once at equal phi_J - phi (our
    phi nearest phi_J_ours - (0.838 - phi_seed)), at the grid T nearest T_target. Returns a list
    of dict(seed_phi, equal_phi, equal_distance), each entry (phi, value, error)."""
    rs = [r for r in rows if math.isfinite(r.get(key, float("nan")))]
    if not rs:
        return None
    Tn = min({r["T_target"] for r in rs}, key=lambda T: abs(T - T_target))
    rs = [r for r in rs if r["T_target"] == Tn]
    out = []
    for sp in SEED["phis"]:
        entry = dict(seed_phi=sp, T_target=Tn)
        targets = [("equal_phi", sp)]
        if phi_J is not None:
            targets.append(("equal_distance", phi_J - (SEED["phi_J"] - sp)))
        for name, phi in targets:
            r = min(rs, key=lambda r: abs(r["phi"] - phi))
            entry[name] = dict(phi=r["phi"], wanted_phi=phi, value=r[key],
                               error=r.get(err_key, float("nan")) if err_key else float("nan"))
        out.append(entry)
    return out


def seed_delta(phi):
    """The seed's Delta(phi) from Eq. delta2 with its phi_J = 0.838, C = 25.72, Delta_J = 10
    (its "of order 10"): a guide, not a value the seed prints."""
    return SEED["Delta_J"] * (1 + SEED["C"] * (phi - SEED["phi_J"]) / SEED["phi_J"])


# ----------------------------------------------------------------------------- figures
def figure_file(out, name):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt, os.path.join(out, name)


def save(fig, path):
    """Every figure: laid out, written at 110 dpi, closed."""
    import matplotlib.pyplot as plt
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def placeholder(out, name, title, message):
    """A figure without its data: a PNG that says what is missing (README links stay valid)."""
    plt, path = figure_file(out, name)
    fig, ax = plt.subplots(figsize=(5, 2))
    ax.axis("off")
    ax.text(0.5, 0.6, title, ha="center", fontsize=10)
    ax.text(0.5, 0.3, message, ha="center", fontsize=9, color="firebrick")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def figure_runs(runs):
    """The sweep's runs whose extract keeps the fields themselves, by phi (the figure runs)."""
    return sorted([r for r in runs if r["series"] == "sweep" and r.get("fields")
                   and r["fields"]["intervals"] and "position" in r["fields"]["intervals"][0]],
                  key=lambda r: r["run"]["phi"])


def fig_fields(runs, out):
    """The seed's Figs. 1, 2: displacement fields of the figure runs (two phi) at their two
    longest uncapped intervals; small disks drawn, arrows for every disk."""
    name = "fig_fields.png"
    fr = figure_runs(runs)
    if len(fr) < 1:
        return placeholder(out, name, "displacement fields (Figs. 1, 2)", "not yet: no figure run extracted")
    plt, path = figure_file(out, name)
    fig, axes = plt.subplots(len(fr), 2, figsize=(8, 6.5 * len(fr)), squeeze=False)
    for row, r in zip(axes, fr):
        iv = [i for i in r["fields"]["intervals"] if not i.get("capped")] or r["fields"]["intervals"]
        for ax, i in zip(row, iv[-2:]):
            pos, disp, rad = (np.asarray(i[k], dtype=float) for k in ("position", "displacement", "radius"))
            small = rad < rad.max()
            from matplotlib.collections import EllipseCollection
            ax.add_collection(EllipseCollection(2 * rad[small], 2 * rad[small], 0, units="x",
                                                offsets=pos[small], transOffset=ax.transData,
                                                facecolors="lightcoral", edgecolors="none"))
            ax.quiver(pos[:, 0], pos[:, 1], disp[:, 0], disp[:, 1], angles="xy", scale_units="xy",
                      scale=1, color="navy", width=0.002)
            box = r["fields"]["box"]
            ax.set_xlim(0, box[0]), ax.set_ylim(0, box[1]), ax.set_aspect("equal")
            ax.set_title(f"phi = {r['run']['phi']:g}, T = {r['run']['temperature_target']:g}, "
                         f"t = {i['interval_time']:g} ({i['interval_time'] / r['run']['dt']:.3g} steps)", fontsize=8)
    save(fig, path)
    return path


def fig_traces(runs, out):
    """The seed's Fig. 3: the squared displacements of the 50 traced disks, two phi."""
    name = "fig_traces.png"
    fr = [r for r in figure_runs(runs) if r.get("traces")]
    if not fr:
        return placeholder(out, name, "50 traces (Fig. 3)", "not yet: no figure run extracted")
    plt, path = figure_file(out, name)
    fig, axes = plt.subplots(len(fr), 1, figsize=(5, 3.2 * len(fr)), squeeze=False)
    for ax, r in zip(axes[:, 0], fr):
        t = arr(r["traces"]["time"])
        d2 = np.asarray(r["traces"]["d2"], dtype=float)
        ax.plot(t, d2, lw=0.6)
        ax.set_xscale("log"), ax.set_yscale("log")
        ax.set_xlabel("t"), ax.set_ylabel("d^2 of one disk")
        ax.set_title(f"phi = {r['run']['phi']:g}, T = {r['run']['temperature_target']:g}", fontsize=9)
    save(fig, path)
    return path


def fig_moments(points, phi_J, out):
    """The seed's Fig. 4 (msdvt): <d^2> and <d^4> against t at the grid T nearest 1.167, one
    curve per phi, labelled by our phi_J - phi."""
    name = "fig_moments.png"
    if not points:
        return placeholder(out, name, "<d^2>, <d^4> (Fig. 4)", "not yet: no sweep point")
    Tn = min({p["T_target"] for p in points}, key=lambda T: abs(T - SEED["T_fig"]))
    ps = [p for p in points if p["T_target"] == Tn]
    plt, path = figure_file(out, name)
    fig, axes = plt.subplots(2, 1, figsize=(5, 7))
    for p in ps:
        lab = f"phi = {p['phi']:g}" + (f", phi_J - phi = {phi_J - p['phi']:.3f}" if phi_J else "")
        for ax, (k, ek) in zip(axes, (("d2", "d2_error"), ("d4", "d4_error"))):
            c = mean_curve(p["runs"], k, ek)
            if c:
                ax.errorbar(c[0], c[1], yerr=c[2], lw=1, label=lab)
    for ax, lab in zip(axes, ("<d^2>", "<d^4>")):
        ax.set_xscale("log"), ax.set_yscale("log"), ax.set_xlabel("t"), ax.set_ylabel(lab)
    axes[0].legend(fontsize=6)
    axes[0].set_title(f"T = {Tn:g} (target)", fontsize=9)
    save(fig, path)
    return path


def fig_pdfs(points, out):
    """The seed's Fig. 5 (figpdf): ln P(d_x, t) at every usable lag of the point nearest
    (0.822, 1.167), and P(d_x) with P(d_y) superposed at its longest usable lag (isotropy)."""
    name = "fig_pdfs.png"
    ps = [p for p in points if all(pdf_lags(r) for r in p["runs"])]
    if not ps:
        return placeholder(out, name, "PDFs and isotropy (Fig. 5)", "not yet: no run with PDF lags")
    p = min(ps, key=lambda p: (abs(p["phi"] - 0.822), abs(p["T_target"] - SEED["T_fig"])))
    lags = pdf_lags(p["runs"][0])
    plt, path = figure_file(out, name)
    fig, axes = plt.subplots(2, 1, figsize=(5, 7))
    for e in lags:
        s = math.sqrt(e["d2x"])
        c = 0.5 * (e["u_edges_x"][:-1] + e["u_edges_x"][1:]) * s
        ok = e["counts_x"] >= MIN_COUNTS
        axes[0].semilogy(c[ok], e["f_x"][ok] / s, ".-", ms=2, lw=0.7, label=f"t = {e['t']:g}")
    e = lags[-1]
    for ax_name, mk in (("x", "o"), ("y", "s")):
        s = math.sqrt(e["d2" + ax_name])
        c = 0.5 * (e["u_edges_" + ax_name][:-1] + e["u_edges_" + ax_name][1:]) * s
        ok = e["counts_" + ax_name] >= MIN_COUNTS
        axes[1].semilogy(c[ok], e["f_" + ax_name][ok] / s, mk, ms=3, mfc="none", label=f"P(d_{ax_name})")
    axes[0].set_xlabel("d_x"), axes[0].set_ylabel("P(d_x, t)"), axes[0].legend(fontsize=6)
    axes[0].set_title(f"phi = {p['phi']:g}, T = {p['T_target']:g}, seed {p['runs'][0]['run']['seed']}", fontsize=9)
    axes[1].set_xlabel("d"), axes[1].set_ylabel("P"), axes[1].legend(fontsize=7)
    axes[1].set_title(f"isotropy at t = {e['t']:g}", fontsize=9)
    save(fig, path)
    return path


def fig_delta_extraction(points, arrh, out):
    """The seed's Fig. 6 upper: ln(D/sqrt(T)) against 1/T per phi with its line (Eq. dxib)."""
    name = "fig_delta_extraction.png"
    if not arrh:
        return placeholder(out, name, "Delta extraction (Fig. 6 upper)", "not yet: no phi with 2 temperatures")
    plt, path = figure_file(out, name)
    fig, ax = plt.subplots(figsize=(5, 4))
    for phi, b in arrh.items():
        ps = [p for p in points if p["phi"] == phi and math.isfinite(p["D"]) and p["D"] > 0]
        x = np.array([1 / p["T"] for p in ps])
        y = np.array([math.log(p["D"] / math.sqrt(p["T"])) for p in ps])
        e = np.array([p["D_fit_error"] / p["D"] for p in ps])
        line = ax.errorbar(x, y, yerr=e, fmt="o", ms=3, capsize=2,
                           label=f"phi = {phi:g}: Delta = {b['Delta']:.2f} +- {b['Delta_error']:.2f}")
        xx = np.linspace(x.min(), x.max(), 10)
        ax.plot(xx, b["ln_prefactor"] - b["Delta"] * xx, color=line[0].get_color(), lw=0.8)
    ax.set_xlabel("1 / T"), ax.set_ylabel("ln(D / sqrt(T))  (D Einstein)")
    ax.legend(fontsize=6)
    save(fig, path)
    return path


def fig_delta_phi(arrh, line, phi_J, out):
    """The seed's Fig. 6 lower: Delta(phi)/Delta_J against (phi - phi_J)/phi_J with Eq. delta2's
    line (ours), and the seed's slope C = 25.72 for comparison."""
    name = "fig_delta_phi.png"
    if not arrh or not line:
        return placeholder(out, name, "Delta(phi) (Fig. 6 lower)", "not yet: needs phi_J (4 phi) and 3 Delta")
    plt, path = figure_file(out, name)
    fig, ax = plt.subplots(figsize=(5, 4))
    phis = np.array(sorted(arrh))
    x = (phis - phi_J) / phi_J
    y = np.array([arrh[f]["Delta"] for f in phis]) / line["Delta_J"]
    e = np.array([arrh[f]["Delta_error"] for f in phis]) / line["Delta_J"]
    ax.errorbar(x, y, yerr=e, fmt="o", capsize=2, label="ours")
    xx = np.linspace(min(x.min(), -0.05), 0, 10)
    ax.plot(xx, 1 + line["C"] * xx, label=f"Eq. delta2: C = {line['C']:.1f} +- {line['C_error']:.1f}")
    ax.plot(xx, 1 + SEED["C"] * xx, "--", label="seed: C = 25.72")
    ax.set_xlabel("(phi - phi_J) / phi_J"), ax.set_ylabel("Delta / Delta_J")
    ax.set_title(f"phi_J = {phi_J:.4f}, Delta_J = {line['Delta_J']:.2f} +- {line['Delta_J_error']:.2f}", fontsize=9)
    ax.legend(fontsize=7)
    save(fig, path)
    return path


def fig_nu(points, arrh, pj, out):
    """The seed's Fig. 7: ln(D exp(Delta/T)/sqrt(T)) against ln(phi_J - phi), per T, with the
    joint line of slope nu theta (Eq. dxib)."""
    name = "fig_nu.png"
    j = pj["joint"]
    if not j:
        return placeholder(out, name, "nu fit (Fig. 7)", "not yet: needs Delta at 4 phi")
    plt, path = figure_file(out, name)
    fig, ax = plt.subplots(figsize=(5, 4))
    for T in sorted({p["T_target"] for p in points}):
        ps = [p for p in points if p["T_target"] == T and p["phi"] in arrh and p["phi"] < j["phi_J"]
              and math.isfinite(p["D"]) and p["D"] > 0]
        if not ps:
            continue
        x = [math.log(j["phi_J"] - p["phi"]) for p in ps]
        y = [math.log(p["D"] / math.sqrt(p["T"])) + arrh[p["phi"]]["Delta"] / p["T"] for p in ps]
        f = pj["per_T"].get(repr(T))
        ax.plot(x, y, "o", ms=3, label=f"T = {T:g}" + (f": nu = {f['nu']:.3f} +- {f['nu_error']:.3f}" if f else ""))
    xx = np.linspace(math.log(j["phi_J"] - max(arrh)), math.log(j["phi_J"] - min(arrh)), 10)
    ax.plot(xx, j["c"] + j["p"] * xx, "k-", lw=1,
            label=f"joint: nu theta = {j['p']:.3f} +- {j['p_error']:.3f}, phi_J = {j['phi_J']:.4f}")
    ax.set_xlabel("ln(phi_J - phi)"), ax.set_ylabel("ln(D exp(Delta/T) / sqrt(T))")
    ax.legend(fontsize=6)
    save(fig, path)
    return path


def fig_collapse_d2(fit, out):
    """The seed's Fig. 8 (success): <d^2>/xi^2 against t/t_xi (Eq. d2tscal), every point, with
    the fitted G and the asymptotes y^(2/d_w) and y of Eq. g."""
    name = "fig_collapse_d2.png"
    if not fit.get("curves"):
        return placeholder(out, name, "<d^2> collapse (Fig. 8)", "not yet: needs phi_J and nu")
    plt, path = figure_file(out, name)
    fig, ax = plt.subplots(figsize=(5, 4))
    for c in fit["curves"]:
        ax.loglog(c["y"], c["G"], lw=0.8, label=f"{c['point']['phi']:g}, {c['point']['T_target']:g}")
    if fit["G"]:
        y = np.geomspace(*fit["G"]["y_range"], 100)
        ax.loglog(y, np.exp(G_model(fit["G"]["params"], y)), "k--", lw=1.2, label="G fit")
    ax.set_xlabel("t / t_xi"), ax.set_ylabel("<d^2> / xi^2")
    ax.legend(fontsize=4, ncol=2)
    save(fig, path)
    return path


def fig_collapse_pdf(shapes, pc, out):
    """The seed's Fig. 9 (testpdf): the measured P(d_x) (upper) and collapsed by Eq. pdf1 with
    the exact <d_x^2> (lower), a Gaussian and the pooled stretched-exponential tail beside."""
    name = "fig_collapse_pdf.png"
    good = [s for s in shapes if s is not None]
    if not good:
        return placeholder(out, name, "PDF collapse (Fig. 9)", "not yet: no run with PDF lags")
    plt, path = figure_file(out, name)
    fig, axes = plt.subplots(2, 1, figsize=(5, 7))
    for s in good:
        e = s["entries"][0]
        sd = math.sqrt(e["d2x"])
        cx = 0.5 * (e["u_edges_x"][:-1] + e["u_edges_x"][1:])
        ok = e["counts_x"] >= MIN_COUNTS
        axes[0].semilogy(cx[ok] * sd, e["f_x"][ok] / sd, lw=0.7)
        axes[1].semilogy(cx[ok], e["f_x"][ok], lw=0.7)
    u = np.linspace(-8, 8, 200)
    axes[1].semilogy(u, np.exp(-u**2 / 2) / math.sqrt(2 * math.pi), "k:", label="Gaussian")
    if pc and pc["tail"]:
        t = pc["tail"]
        axes[1].semilogy(u[np.abs(u) > 1.5], np.exp(t["ln_a"] - (np.abs(u[np.abs(u) > 1.5]) / t["u0"]) ** t["beta"]),
                         "k--", label=f"tail: beta = {t['beta']:.2f} +- {t['beta_error']:.2f}")
    axes[0].set_xlabel("d_x"), axes[0].set_ylabel("P(d_x)")
    axes[1].set_xlabel("d_x / sqrt(<d_x^2>)"), axes[1].set_ylabel("sqrt(<d_x^2>) P")
    axes[1].set_ylim(1e-5, 2), axes[1].legend(fontsize=7)
    save(fig, path)
    return path


def fig_prediction(pred, out):
    """Item 4: the headline point's measured <d^2> and its prediction from the other points."""
    name = "fig_prediction.png"
    h = pred.get("headline") if pred else None
    if not h:
        return placeholder(out, name, "prediction test (item 4)", "not yet: needs the scaling fit")
    plt, path = figure_file(out, name)
    fig, axes = plt.subplots(2, 1, figsize=(5, 7))
    axes[0].errorbar(h["lag_time"], h["d2"], yerr=np.array(h["error_stat"]) * np.array(h["d2"]), fmt="o", ms=3,
                     label="measured")
    axes[0].loglog(h["lag_time"], h["d2_predicted"], "k-", label="predicted (point left out)")
    axes[0].set_xlabel("t"), axes[0].set_ylabel("<d^2>"), axes[0].legend(fontsize=7)
    axes[0].set_title(f"phi = {h['phi']:g}, T = {h['T_target']:g}: rms z = {h['rms_z']:.2f}", fontsize=9)
    for q in h.get("pdf") or []:
        axes[1].semilogy(q["d_x"], q["P_measured"], "o", ms=3, mfc="none", label=f"measured t = {q['lag_time']:g}")
        axes[1].semilogy(q["d_x"], q["P_predicted"], "-", lw=1, label=f"predicted t = {q['lag_time']:g}")
    axes[1].set_xlabel("d_x"), axes[1].set_ylabel("P(d_x)"), axes[1].legend(fontsize=6)
    save(fig, path)
    return path


# ----------------------------------------------------------------------------- outputs
DROP = {"runs", "entries", "folded", "point", "f", "lnf_err", "Delta_of", "curves", "shape_cache",
        "pdf_lags_cache"}


def clean(v):
    """A result as JSON: numpy to lists, nan/inf to null, internal keys (DROP) left out."""
    if isinstance(v, dict):
        return {str(k): clean(x) for k, x in v.items() if k not in DROP}
    if isinstance(v, (list, tuple)):
        return [clean(x) for x in v]
    if isinstance(v, np.ndarray):
        return clean(v.tolist())
    if isinstance(v, (np.floating, float)):
        return float(v) if math.isfinite(v) else None
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (np.bool_,)):
        return bool(v)
    return v


def fmt(v, e=None, digits=3):
    """v +- e in `digits` significant figures; '-' for a missing value."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    s = f"{v:.{digits}g}"
    if e is not None and isinstance(e, float) and math.isfinite(e):
        s += f" +- {e:.2g}"
    return s


def claims_table(R, have, of):
    """claims.md: one row per claim of the seed (issue item 3), the seed's value, ours at equal
    phi and at equal phi_J - phi where the claim sits at a phi, and a note; "not yet: N of M
    runs" where a part lacks data."""
    ny = not_yet(have, of)
    j = R["phi_J"]["joint"] if R.get("phi_J") else None
    line = R.get("delta_line")
    rows = []

    def add(claim, seed, equal_phi, equal_distance="", note=""):
        rows.append(f"| {claim} | {seed} | {equal_phi} | {equal_distance} | {note} |")

    def both(entry_list, digits=3):
        if not entry_list:
            return ny, ny
        def at(q):  # our phi, and the wanted one where the grid has nothing within 0.003
            far = abs(q["phi"] - q["wanted_phi"]) > 0.003
            return f"{q['phi']:g}" + (f" (nearest to {q['wanted_phi']:.4g})" if far else "")
        a = "; ".join(f"{at(e['equal_phi'])}: {fmt(e['equal_phi']['value'], e['equal_phi']['error'], digits)}"
                      for e in entry_list)
        b = "; ".join(f"{at(e['equal_distance'])} for {e['seed_phi']:g}: "
                      f"{fmt(e['equal_distance']['value'], e['equal_distance']['error'], digits)}"
                      for e in entry_list if "equal_distance" in e) or "needs phi_J"
        return a, b

    a, b = both(R.get("twice", {}).get("eta2"))
    add("subdiffusion exponent eta_2 = 2/d_w (Eq. x2t)", "1/2", a, b,
        "runs' eta2 fit, seeds combined; T nearest 1.167")
    a, b = both(R.get("twice", {}).get("x"))
    add("<d^4> ~ t^x in the diffusive regime (Eq. multi)", "1.5 (high phi) to 1.8 (low phi)", a, b,
        "runs' x fit over the D window")
    a, b = both(R.get("twice", {}).get("kurtosis"))
    add("non-Gaussian PDF (Eq. standard fails)", "far from Gaussian (kurtosis 3)", a, b,
        "exact d4x/d2x^2 at the PDF lag of the collapse")
    pc = R.get("pdf_collapse")
    add("PDF tail a stretched exponential", "\"more similar to a stretched exponential\"",
        fmt(pc["tail"]["beta"], pc["tail"]["beta_error"]) if pc and pc.get("tail") else ny, "",
        "pooled fit of f over abs(u) >= 1.5, exponent beta (Gaussian 2)")
    iso = R.get("isotropy")
    add("isotropic PDFs", "P(d_x) = P(d_y)", fmt(iso) if iso is not None else ny, "",
        "largest abs(<d_x^2>/<d_y^2> - 1) over the collapse's points")
    tot = R.get("arrhenius_total")
    add("Delta independent of T (Eq. dxib)", "assumed",
        f"chi2/dof = {fmt(tot['chi2'])}/{tot['dof']}, p = {fmt(tot['p_value'], digits=2)}" if tot and tot["dof"] else ny,
        "", "residuals of the lines ln(D/sqrt T) vs 1/T")
    a, b = both(R.get("twice", {}).get("Delta"))
    add("Delta(phi) (Eq. dxib)", "Eq. delta2 with Delta_J = 10, C = 25.72, phi_J = 0.838: "
        f"{fmt(seed_delta(0.822))} at 0.822, {fmt(seed_delta(0.8319))} at 0.8319", a, b,
        "per-phi Arrhenius slopes, any T")
    add("phi_J (Eq. dxib)", "0.838 (chosen)", fmt(j["phi_J"], j["phi_J_error"], 4) + (" (at its bound)" if j["at_bound"] else "")
        if j else not_yet(have, of), "", f"fitted, phi_J free above the largest phi; jam (athermal) {PHI_J_JAM}, frictionless {PHI_J_FRICTIONLESS}")
    add("nu (Eq. dxib, theta = 2)", "0.48 +- 0.024 across T; 0.5 at T = 1.94",
        fmt(j["nu"], j["nu_error"]) + " (joint)" if j else ny,
        (f"per T: {fmt(R['phi_J']['nu_across_T']['min'])} to {fmt(R['phi_J']['nu_across_T']['max'])}, "
         f"sd {fmt(R['phi_J']['nu_across_T']['sd'], digits=2)}") if R.get("phi_J") and R["phi_J"]["nu_across_T"] else "",
        "joint fit over the Arrhenius intercepts; per T with phi_J free each")
    add("C of Eq. delta2", "25.72", fmt(line["C"], line["C_error"]) if line else ny, "", "at our phi_J")
    add("N_cal = 2C/3 - 1", "about 16", fmt(line["N_cal"], line["N_cal_error"]) if line else ny, "", "")
    dx = R.get("deltax")
    add("Delta_J", "\"of order 10\"; Eq. deltax with Kn = 2e5: "
        + (f"{fmt(dx['seed'])}" if dx else "-"), fmt(line["Delta_J"], line["Delta_J_error"]) if line else ny,
        "", (f"Eq. deltax with our phi_J, N_cal: {fmt(dx['ours'])}" if dx and dx.get("ours") else ""))
    ex = R.get("d_w_from_eta2")
    add("d_w = 4 (Eq. dxib2)", "4 (theory, used throughout)", fmt(ex["mean"], ex["error"]) if ex else ny, "",
        "2/eta2, mean over the sweep's points")
    cs = R.get("collapse_sensitivity")
    if cs and cs["fitted"]["quality"]:
        q = cs["fitted"]["quality"]
        worst = ", ".join(f"{k}: {fmt(v['quality']['rms'], digits=2)}" for k, v in cs.items()
                          if k != "fitted" and v["quality"])
        add("<d^2>/xi^2 = G(t/t_xi) collapses (Eq. d2tscal)", "\"extremely satisfactory\"",
            f"rms spread {fmt(q['rms'], digits=2)} (ln units), reduced {fmt(q['reduced'], digits=2)}", "",
            f"moved off: {worst}")
    else:
        add("<d^2>/xi^2 = G(t/t_xi) collapses (Eq. d2tscal)", "\"extremely satisfactory\"", ny, "", "")
    G = R.get("G")
    add("G ~ y^(2/d_w) for y << 1 (Eq. g)", "exponent 1/2", fmt(G["params"][3], math.sqrt(G["cov"][3][3])) if G else ny,
        "", "eta of the fitted G")
    add("PDF collapse (Eq. pdf1)", "vindicated",
        (f"ln f spread {fmt(pc['quality']['rms'], digits=2)}, reduced {fmt(pc['quality'].get('reduced'), digits=2)}; "
         f"kurtosis {fmt(pc['kurtosis_mean'])} sd {fmt(pc['kurtosis_sd'], digits=2)} "
         f"({fmt(pc['kurtosis_spread_over_error'], digits=2)} x its seeds' error)") if pc and pc.get("quality") else ny,
        "", "shape only: Eq. pdf1 fixes the variance")
    nuc = R.get("nucleation_summary")
    add("l_nuc ~ xi (Sec. simresults)", "l_nuc ~ xi at low T, smaller at high T",
        f"l_nuc/xi {fmt(nuc['min'])} to {fmt(nuc['max'])}" if nuc else ny, "", "at the field interval nearest t_xi")
    a, b = both(R.get("twice", {}).get("mobile_fraction"))
    add("mobile regions sparser closer to phi_J", "fewer movers at 0.8319 than 0.822", a, b,
        "mobile fraction at the interval nearest t_xi")
    tc = R.get("t_cross_summary")
    add("t_cross ~ t_xi", "t_xi sets the crossover", (f"t_cross/t_xi {fmt(tc['min'])} to {fmt(tc['max'])} over {tc['points']} points "
                                                        f"({', '.join(tc['where'])})") if tc
        else ("none: no run diffusive in its window (t_cross needs one)" if R.get("scales") else ny),
        "", "measured t_cross (diffusive runs only) against t_xi of Eq. txi")
    gas = R["checks"].get("gas")
    add("granular gas D ~ sqrt(T/(m phi)) sigma_bar (Eq. diff)", "up to O(1)",
        ", ".join(f"T {g['T']:.2f}: {fmt(g['D_seed_over_eq_diff'])}" for g in gas) if isinstance(gas, list) else gas,
        "", "D_seed/Eq. diff; the damping's free-disk D = T/(m gamma): "
        + (", ".join(fmt(g["D_over_free"]) for g in gas) if isinstance(gas, list) else "-"))
    pr = R.get("prediction")
    h = pr.get("headline") if pr else None
    add("scaling functions predict <d^2> at other (phi, T) (abstract)", "\"a predictive tool\"",
        (f"({h['phi']:g}, {h['T_target']:g}): rms ln error {fmt(h['rms_ln_error'], digits=2)}, prediction error "
         f"{fmt(h['rms_error_pred'], digits=2)}, statistical {fmt(h['rms_error_stat'], digits=2)}, rms z {fmt(h['rms_z'], digits=2)}")
        if h else ny, "",
        (f"leave-one-out over {len(pr['all'])} points: median rms z {fmt(pr['median_rms_z'], digits=2)}") if h else "")
    head = ["| claim | seed | ours (at equal phi) | ours (at equal phi_J - phi) | note |",
            "| --- | --- | --- | --- | --- |"]
    return "\n".join(head + rows) + "\n"


def checks_table(C, ageing_rows, prep, have_counts, expected):
    """claims.md's second table: the study's own checks (dt, stepper, size, ageing, preparation)."""
    rows = ["| check | result |", "| --- | --- |"]
    for v in (C["revision_check"] if isinstance(C["revision_check"], list) else [C["revision_check"]]):
        rows.append("| build " + (" vs ".join(v["revisions"]) if isinstance(v, dict) else "") + " at 0.800/1.55 seed 1 | " + (
            "; ".join(f"{k} {fmt(v[k]['new'], v[k]['new_error'])} vs {fmt(v[k]['old'], v[k]['old_error'])} "
                      f"({fmt(v[k]['compare']['sigmas'], digits=2)} sigma)" for k in ("T", "P", "D"))
            + f"; Gamma ratio {fmt(v['Gamma_ratio'], digits=4)} (each build calibrated its own)"
            if isinstance(v, dict) else v) + " |")
    d = C["dt_check"]
    rows.append("| dt 5e-4 vs 1e-3 at 0.828/1.16 | " + (
        f"D {fmt(d['D_half_dt'], d['D_half_dt_error'])} vs {fmt(d['D'], d['D_error'])} "
        f"({fmt(d['D_compare']['sigmas'], digits=2)} sigma); alpha_2(longest lag) {fmt(d['alpha2_half_dt'], d['alpha2_half_dt_error'])} "
        f"vs {fmt(d['alpha2'], d['alpha2_error'])}" if isinstance(d, dict) else d) + " |")
    for s, what in (("delta-dt", "Delta(0.815) at dt 5e-4 - at 1e-3"), ("delta-stepper", "Delta(0.815) verlet - baoab")):
        v = C[s]
        rows.append(f"| {what} | " + (f"{fmt(v['shift']['difference'], v['shift']['error'])} "
                                      f"({fmt(v['shift']['sigmas'], digits=2)} sigma)" if isinstance(v, dict) else v) + " |")
    fs = C["finite_size"]
    rows.append("| D at 0.815/1.55 vs N | " + ("; ".join(f"N = {q['n']}: {fmt(q['D'], q['D_error'])}" for q in fs)
                                              if isinstance(fs, list) else fs) + " |")
    if ageing_rows:
        r = np.array([a["ratio"] for a in ageing_rows if a["series"] == "sweep"])
        r = r[np.isfinite(r)]
        rows.append(f"| ageing: D(second half)/D(first half), sweep | " + (
            f"{fmt(float(r.min()))} to {fmt(float(r.max()))}, median {fmt(float(np.median(r)))} over {r.size} points"
            if r.size else "no finite ratio") + " |")
    else:
        rows.append("| ageing | " + not_yet(have_counts.get("sweep", 0), expected["sweep"]) + " |")
    rows.append("| fast compression vs quasistatic at 0.828/1.16 | " + (
        f"D {fmt(prep['D_fast'], prep['D_fast_error'])} vs {fmt(prep['D'], prep['D_error'])}, ratio "
        f"{fmt(prep['compare']['ratio'])} ({fmt(prep['compare']['sigmas'], digits=2)} sigma)" if prep
        else not_yet(have_counts.get("fast-compression", 0), expected["fast-compression"])) + " |")
    lr = C.get("long")
    rows.append("| sweep D (crossover fit) vs long runs (20x, 0.800) | " + (
        "; ".join(f"T {q['T_target']:g}: {fmt(q['D_same_seed'], q['D_same_seed_error'])} (seed 1; "
                  f"{fmt(q['same_seed']['sigmas'], digits=2)} sigma), {fmt(q['D_sweep'], q['D_sweep_error'])} (seeds) vs "
                  f"{fmt(q['D'], q['D_error'])} ({'diffusive' if q['diffusive'] else 'not diffusive'})" for q in lr)
        if isinstance(lr, list) else lr) + " |")
    return "\n".join(rows) + "\n"


CLAIMS_BEGIN, CLAIMS_END = "<!-- claims.md begins (analyse.py) -->", "<!-- claims.md ends -->"


def include_claims(report, text):
    """Puts claims.md's text into REPORT.md between its two markers (README "Production study")."""
    with open(report) as fh:
        old = fh.read()
    if CLAIMS_BEGIN not in old or CLAIMS_END not in old:
        print(f"analyse.py: {report} has no claims markers; not updated", file=sys.stderr)
        return
    head, rest = old.split(CLAIMS_BEGIN, 1)
    tail = rest.split(CLAIMS_END, 1)[1]
    with open(report + ".partial", "w") as fh:
        fh.write(head + CLAIMS_BEGIN + "\n" + text + CLAIMS_END + tail)
    os.replace(report + ".partial", report)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--extracts", default=os.path.join(HERE, "results", "extracts"))
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--report", default=None,
                    help="REPORT.md to include claims.md in (default: REPORT.md beside analyse.py "
                         "when --out is the default, else none)")
    a = ap.parse_args(argv)
    if a.report is None and os.path.abspath(a.out) == os.path.join(HERE, "results"):
        a.report = os.path.join(HERE, "REPORT.md")
    if not os.path.isdir(a.extracts):
        print(f"analyse.py: --extracts {a.extracts}: not a directory; give the extracts' directory", file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    runs = load_extracts(a.extracts)
    expected = expected_runs()
    counts = {}
    for r in runs:
        counts[r["series"]] = counts.get(r["series"], 0) + 1
    for s in sorted(set(expected) | set(counts)):
        print(f"analyse.py: {s}: {runs_of(s, counts, expected)}")
    points = group_points(runs)
    write_diffusion_csv(points, os.path.join(a.out, "diffusion.csv"))
    sweep = series_points(points, "sweep")
    have, of = counts.get("sweep", 0), expected["sweep"]
    R = dict(runs=counts, expected=expected)
    fit = scaling_fit(sweep)
    R["arrhenius"] = {repr(k): v for k, v in fit["arrhenius"].items()}
    R["arrhenius_total"] = arrhenius_total(fit["arrhenius"]) if fit["arrhenius"] else None
    R["phi_J"] = fit["phi_J"]
    R["delta_line"] = fit["delta_line"]
    j = fit["phi_J"]["joint"]
    print(f"analyse.py: Delta at {len(fit['arrhenius'])} phi; phi_J: "
          + (f"{j['phi_J']:.4f} +- {j['phi_J_error']:.4f}, nu = {j['nu']:.3f} +- {j['nu_error']:.3f}" if j
             else "not yet (needs Delta at 4 phi)"))
    if fit["delta_line"]:
        dl = fit["delta_line"]
        R["deltax"] = dict(seed=delta_x(1.5, SEED["phi_J"], SEED["N_cal"]),
                           ours=delta_x(1.5, j["phi_J"], dl["N_cal"]) if dl["N_cal"] > 0 else None,
                           T=1.5)
        print(f"analyse.py: Delta_J = {dl['Delta_J']:.3f} +- {dl['Delta_J_error']:.3f}, "
              f"C = {dl['C']:.2f} +- {dl['C_error']:.2f}, N_cal = {dl['N_cal']:.2f}")
    R["G"] = fit["G"]
    # Scales per point, the collapse's sensitivity, t_cross against t_xi.
    txi = {}
    if j:
        for p in sweep:
            D = fit["Delta_of"](p)
            if D is not None:
                xi, tau_hop, t_xi = scales(p["phi"], p["T"], D, j["phi_J"], j["nu"])
                txi[(p["phi"], p["T_target"])] = (xi, t_xi)
        R["scales"] = [dict(phi=k[0], T_target=k[1], xi=v[0], t_xi=v[1]) for k, v in sorted(txi.items())]
        R["collapse_sensitivity"] = collapse_sensitivity(sweep, fit)
        ratios = []
        for p in sweep + series_points(points, "long"):  # the long runs at the sweep's t_xi
            tc = combine([num(r["fit"].get("t_cross")) for r in p["runs"] if "fit" in r])[0]
            key = (p["phi"], p["T_target"])
            if math.isfinite(tc) and key in txi:
                ratios.append(dict(series=p["series"], phi=p["phi"], T_target=p["T_target"], t_cross=tc, t_xi=txi[key][1],
                                   ratio=tc / txi[key][1]))
        R["t_cross"] = ratios
        if ratios:
            R["t_cross_summary"] = dict(min=min(r["ratio"] for r in ratios), max=max(r["ratio"] for r in ratios),
                                        points=len(ratios),
                                        where=[f"{r['series']} {r['phi']:g}/{r['T_target']:g}" for r in ratios])
    txi_of = lambda p: txi.get((p["phi"], p["T_target"]), (float("nan"), float("nan")))  # noqa: E731
    # PDFs: the shape at each point's lag in the diffusive regime; the collapse; scaled variance.
    shapes = [pdf_point_shape(p, txi_of(p)[1]) for p in sweep]
    pc = pdf_collapse(shapes)
    R["pdf_collapse"] = pc
    R["pdf_points"] = [dict(phi=p["phi"], T_target=p["T_target"], lag_time=s["t"], kurtosis=s["kurtosis"],
                            kurtosis_error=s["kurtosis_error"], kurtosis_y=s["kurtosis_y"], tail3=s["tail3"],
                            tail=s["tail"], isotropy_d2=s["isotropy_d2"])
                       for p, s in zip(sweep, shapes) if s is not None]
    R["isotropy"] = max((q["isotropy_d2"] for q in R["pdf_points"]), default=None)
    if j and fit["G"]:
        sens = {}
        for label, nu, dw in ([("fitted", j["nu"], D_W)] + [(f"nu x {k:g}", j["nu"] * k, D_W) for k in (0.8, 1.2)]
                              + [(f"d_w = {d:g}", j["nu"], d) for d in (3.0, 5.0)]):
            params = [scales(p["phi"], p["T"], fit["Delta_of"](p), j["phi_J"], nu, dw)[::2]
                      if fit["Delta_of"](p) is not None else (float("nan"), float("nan")) for p in sweep]
            sens[label] = pdf_scaled_quality(shapes, params, fit["G"])
        R["pdf_scaled_sensitivity"] = sens
    print(f"analyse.py: PDF shapes at {len(R['pdf_points'])} points; <d^2> collapse over {len(fit['curves'])} curves")
    # Exponents, nucleation, ageing, checks.
    ex = exponents(points)
    R["exponents"] = ex
    sw = [e for e in ex if e["series"] == "sweep" and math.isfinite(e["eta2"])]
    if sw:
        dw = np.array([2 / e["eta2"] for e in sw])
        R["d_w_from_eta2"] = dict(mean=float(dw.mean()), error=float(dw.std(ddof=1) / math.sqrt(len(dw)))
                                  if len(dw) > 1 else float("nan"), points=len(dw))
    nuc = nucleation(sweep, txi_of)
    R["nucleation"] = nuc
    if nuc:
        v = [n["l_nuc_over_xi"] for n in nuc if math.isfinite(n["l_nuc_over_xi"])]
        R["nucleation_summary"] = dict(min=min(v), max=max(v)) if v else None
    R["ageing"] = ageing(points)
    R["preparation"] = preparation(points)
    R["checks"] = checks(points, fit["arrhenius"], counts, background_gamma())
    # The seed's claims at its phi, twice (equal phi, equal phi_J - phi).
    phi_J = j["phi_J"] if j else None
    sweep_ex = [e for e in ex if e["series"] == "sweep"]
    delta_rows = [dict(phi=float(k), T_target=SEED["T_fig"], Delta=v["Delta"], Delta_error=v["Delta_error"])
                  for k, v in fit["arrhenius"].items()]
    R["twice"] = dict(eta2=twice(sweep_ex, "eta2", SEED["T_fig"], phi_J, "eta2_error"),
                      x=twice(sweep_ex, "x", SEED["T_fig"], phi_J, "x_error"),
                      kurtosis=twice(R["pdf_points"], "kurtosis", SEED["T_fig"], phi_J, "kurtosis_error"),
                      Delta=twice(delta_rows, "Delta", SEED["T_fig"], phi_J, "Delta_error"),
                      mobile_fraction=twice(nuc, "mobile_fraction", SEED["T_fig"], phi_J, "mobile_fraction_error"))
    # The prediction test (item 4).
    R["prediction"] = prediction_test(sweep) if j and fit["G"] else None
    if R["prediction"] and R["prediction"]["headline"]:
        h = R["prediction"]["headline"]
        print(f"analyse.py: prediction at ({h['phi']:g}, {h['T_target']:g}): rms ln error {h['rms_ln_error']:.3f}, "
              f"prediction error {h['rms_error_pred']:.3f}, statistical {h['rms_error_stat']:.3f}, rms z {h['rms_z']:.2f}")
    # Figures.
    figs = [fig_fields(runs, a.out), fig_traces(runs, a.out), fig_moments(sweep, phi_J, a.out),
            fig_pdfs(sweep, a.out), fig_delta_extraction(sweep, fit["arrhenius"], a.out),
            fig_delta_phi(fit["arrhenius"], fit["delta_line"], phi_J, a.out),
            fig_nu(sweep, fit["arrhenius"], fit["phi_J"], a.out), fig_collapse_d2(fit, a.out),
            fig_collapse_pdf(shapes, pc, a.out), fig_prediction(R["prediction"], a.out)]
    R["figures"] = [os.path.basename(f) for f in figs]
    with open(os.path.join(a.out, "summary.json"), "w") as fh:
        json.dump(clean(R), fh, indent=1)
    text = ("<!-- generated by studies/production/analyse.py; do not edit -->\n"
            + "Runs analysed: " + ", ".join(f"{s} {runs_of(s, counts, expected)}" for s in expected)
            + ".\n\n" + claims_table(R, have, of) + "\nChecks of the study itself:\n\n"
            + checks_table(R["checks"], R["ageing"], R["preparation"], counts, expected))
    with open(os.path.join(a.out, "claims.md"), "w") as fh:
        fh.write(text)
    if a.report:
        include_claims(a.report, text)
    print(f"analyse.py: wrote diffusion.csv, summary.json, claims.md and {len(figs)} figures into {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
