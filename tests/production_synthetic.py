#!/usr/bin/python3
"""Synthetic extracts of a known scaling model, for tests/cli_study_production.sh:

    production_synthetic.py OUT_DIR [--seed S]

writes OUT_DIR/sweep/phi{phi}_T{T}_seed{seed}.json in the format of
studies/production/scripts/extract.py (the keys analyse.py reads) on the production grid
(config.yaml: 8 phi x 5 T x 2 seeds, its run times, N = 1000, dt = 1e-3), from the model
  Delta(phi) = Delta_J (1 + C (phi - phi_J)/phi_J)                       (Eq. delta2)
  D (Einstein) = sqrt(T) exp(-Delta/T) (phi_J - phi)^(2 nu)              (Eq. dxib, theta = 2)
  <d^2>(t) = xi^2 G(t/t_xi), xi = (phi_J - phi)^-nu, t_xi = tau_hop xi^4,
  tau_hop = (sigma_bar/sqrt(T)) exp(Delta/T)                             (Eqs. xi, txi, tauT)
  G(y) = g0 y (1 + (y_x/y)^b)^((1 - 1/2)/b)                              (Eq. g, d_w = 4)
with g0 = 4 sigma_bar, so that <d^2> -> 4 D t exactly (the same D), and PDFs of d_x / s drawn
from a generalised normal of exponent TRUE["beta_pdf"] and unit variance (Eq. pdf1 holds exactly,
the tail is stretched-exponential). Noise: each seed's <d^2> per lag multiplied by exp(N(0,
e(t)^2)), e = 0.3 % at short lags to 2 % at the run's end (d2_error = e d2), its D by exp(N(0,
3 %^2)) (D_error 3 %), T by 0.3 %. The model's numbers are TRUE (printed as JSON with --print).
"""
import argparse
import json
import math
import os
import sys

import numpy as np
from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "studies", "production"))
import campaign  # noqa: E402

SIGMA_BAR = 1.2
TRUE = dict(phi_J=0.84, nu=0.5, Delta_J=4.0, C=10.0, d_w=4.0, y_x=1e-3, b=2.0, beta_pdf=1.2,
            D_noise=0.03)
TRUE["g0"] = 4 * SIGMA_BAR
TRUE["N_cal"] = 2 * TRUE["C"] / 3 - 1


def delta(phi):
    return TRUE["Delta_J"] * (1 + TRUE["C"] * (phi - TRUE["phi_J"]) / TRUE["phi_J"])


def scales(phi, T):
    xi = (TRUE["phi_J"] - phi) ** -TRUE["nu"]
    t_xi = SIGMA_BAR / math.sqrt(T) * math.exp(delta(phi) / T) * xi ** TRUE["d_w"]
    return xi, t_xi


def d2_model(phi, T, t):
    xi, t_xi = scales(phi, T)
    y = np.asarray(t) / t_xi
    b = TRUE["b"]
    return xi**2 * TRUE["g0"] * y * (1 + (TRUE["y_x"] / y) ** b) ** ((1 - 2 / TRUE["d_w"]) / b)


def D_model(phi, T):
    return math.sqrt(T) * math.exp(-delta(phi) / T) * (TRUE["phi_J"] - phi) ** (2 * TRUE["nu"])


def edges():
    k = np.arange(61)
    u = (0.05 / 0.075) * np.sinh(0.075 * k)
    return np.concatenate([-u[::-1], u[1:]])


def pdf_block(rng, phi, T, run_time, n):
    """P(d_x), P(d_y) at the half-decade lags: samples of s x (unit-variance generalised normal)."""
    beta = TRUE["beta_pdf"]
    unit = math.sqrt(math.gamma(1 / beta) / math.gamma(3 / beta))  # scale of unit variance
    out = {k: [] for k in ("lag_time", "samples", "d2x", "d2y", "d4x", "d4y", "bin_edges", "x", "y")}
    for lag in (1.0, 3.2, 10.0, 32.0, 100.0, 320.0, 1000.0, 3200.0, 10000.0):
        if lag > run_time:
            break
        samples = 20 * n
        s = math.sqrt(d2_model(phi, T, lag) / 2)
        dx = s * unit * stats.gennorm.rvs(beta, size=(2, samples), random_state=rng)
        sigma_l = math.sqrt(np.mean(dx[0, :2 * n] ** 2))
        e = edges() * sigma_l
        out["lag_time"].append(lag)
        out["samples"].append(float(samples))
        out["bin_edges"].append(e.tolist())
        for i, ax in enumerate("xy"):
            counts, _ = np.histogram(dx[i], bins=e)
            out[ax].append((counts / (samples * np.diff(e))).tolist())
            out["d2" + ax].append(float(np.mean(dx[i] ** 2)))
            out["d4" + ax].append(float(np.mean(dx[i] ** 4)))
    return out


def extract(rng, phi, T, seed, config, figure):
    n, dt = int(config["n"]), float(config["dt"])
    run_time = float(next(v for k, v in config["run_time"].items() if abs(float(k) - phi) < 1e-9))
    every = 100 * dt
    lags = np.unique(np.round(10 ** (np.arange(0, 60) / 8))) * every
    lags = lags[lags <= run_time]
    xi, t_xi = scales(phi, T)
    t_x = TRUE["y_x"] * t_xi
    true = d2_model(phi, T, lags)
    e = 0.003 + 0.017 * np.sqrt(lags / run_time)
    d2 = true * np.exp(rng.normal(0, e))
    t1 = float(lags[lags <= run_time / 16][-1])
    D = D_model(phi, T) * math.exp(rng.normal(0, TRUE["D_noise"]))
    diffusive = t1 / 10 > 30 * t_x
    a2 = 0.5
    eta2_range = [1.0, float(lags[lags <= t_x / 3][-1])] if t_x / 3 > 3 else [None, None]
    Tm = T * (1 + rng.normal(0, 0.003))
    out = {
        "run": dict(phi=phi, temperature_target=T, seed=seed, n=n, stepper="baoab", dt=dt,
                    steps=int(round(run_time / dt)), git_revision="synthetic", Gamma=4 * T,
                    Gamma_source="synthetic", wall_seconds=0.0, tag="sweep"),
        "summary": dict(temperature=Tm, temperature_error=0.003 * T, pressure=100.0, pressure_error=1.0,
                        pressure_contact=90.0, contact_number=3.0, pressure_kinetic=10.0),
        "displacement": dict(lag_time=lags.tolist(), d2=d2.tolist(), d2_error=(e * d2).tolist(),
                             d4=(2 * (1 + a2) * d2**2).tolist(), d4_error=(2 * e * 2 * (1 + a2) * d2**2).tolist(),
                             d6=(6 * (1 + a2) ** 2 * d2**3).tolist(), alpha2=[a2] * len(lags),
                             d2x=(d2 / 2).tolist(), d2y=(d2 / 2).tolist()),
        "fit": dict(D=D, D_error=TRUE["D_noise"] * D, D_method="crossover", D_fit_range=[t1 / 10, t1],
                    crossover_fit_range=[1.0, t1], eta2=0.5 + rng.normal(0, 0.01), eta2_error=0.01,
                    eta2_fit_range=eta2_range, x=1.7 + rng.normal(0, 0.02), x_error=0.02,
                    not_diffusive=0.0 if diffusive else 1.0,
                    t_cross=t_x * (1 + rng.normal(0, 0.05)) if diffusive else None, t_x=t_x),
        "halves": [(true * np.exp(rng.normal(0, e))).tolist() for _ in range(2)],
        "pdf": pdf_block(rng, phi, T, run_time, n),
    }
    area = n * 1.1624 / phi
    box = [math.sqrt(area * 57 / 102), math.sqrt(area * 102 / 57)]
    intervals = []
    for t in (1.0, 3.2, 10.0, 32.0, 100.0, 320.0, 1000.0, 3200.0, 10000.0):
        if t > run_time:
            break
        entry = dict(name=f"interval_{int(t / dt)}", interval_time=t, capped=0,
                     mobile_fraction=float(1 - math.exp(-d2_model(phi, T, t) / 0.25)),
                     mobile_clusters=max(1, int(round(area / xi**2))))
        if figure:
            pos = rng.uniform(0, 1, (n, 2)) * box
            entry["position"] = np.round(pos, 4).tolist()
            entry["displacement"] = np.round(rng.normal(0, math.sqrt(d2_model(phi, T, t) / 2), (n, 2)), 4).tolist()
            entry["radius"] = [0.5] * (n // 2) + [0.7] * (n - n // 2)
        intervals.append(entry)
    out["fields"] = dict(box=box, intervals=intervals)
    if figure:
        tt = np.geomspace(0.1, run_time, 100)
        out["traces"] = dict(time=tt.tolist(), d2=(rng.exponential(1, (100, 50)) * d2_model(phi, T, tt)[:, None]).tolist())
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--print", action="store_true", help="print the model's numbers as JSON")
    a = ap.parse_args()
    if a.print:
        print(json.dumps(TRUE))
        return 0
    config, _ = campaign.load("sweep")
    rng = np.random.default_rng(a.seed)
    figure = {(float(p), float(t), int(s)) for p, t, s in config["figure_runs"]}
    os.makedirs(os.path.join(a.out, "sweep"), exist_ok=True)
    for phi in config["phi"]:
        for T in config["temperature"]:
            for seed in config["seeds"]:
                data = extract(rng, float(phi), float(T), int(seed), config,
                               (float(phi), float(T), int(seed)) in figure)
                with open(os.path.join(a.out, "sweep", f"phi{phi:g}_T{T:g}_seed{seed}.json"), "w") as fh:
                    json.dump(data, fh, separators=(",", ":"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
