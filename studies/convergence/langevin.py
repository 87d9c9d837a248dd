"""Weak error of free Langevin disks (studies/scenes/free-langevin.toml: 1000 contact-free disks,
gamma = 1, Gamma = 6) against the exact Ornstein-Uhlenbeck results (README "Agitation"):
  <v^2> = Gamma / (2 gamma m^2), i.e. T = m <v^2> / 2 = Gamma / (4 m gamma) = 1.5;
  <d^2>(t) = 4 (T / (m gamma)) (t - (1 - exp(-gamma t)) / gamma)   (2D, stationary start).
T is the run's second-half mean with its block error (/summary); <d^2> is /displacement/d2_raw
(no centre-of-mass removal: the disks are independent) with its block error, at the grid lags
nearest to 1, 2 and 5. Every stepper at one dt sees the same kicks (same seed: common random
numbers), uniform and Gaussian noise.
"""
import csv
import os
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
import granudiff  # noqa: E402

SCENE = os.path.join(ROOT, "studies", "scenes", "free-langevin.toml")

GAMMA_BIG, GAMMA, MASS = 6.0, 1.0, 1.0
T_EXACT = GAMMA_BIG / (4 * MASS * GAMMA)
LAGS = [1.0, 2.0, 5.0]  # below run / 16, where the block errors hold
EQUILIBRATE = 10.0  # 10 / gamma: the start from rest is forgotten to exp(-20) in <v^2>


def d2_exact(t):
    return 4 * T_EXACT / (MASS * GAMMA) * (t - (1 - np.exp(-GAMMA * t)) / GAMMA)


def configurations(quick):
    dts = [0.5, 0.25] if quick else [0.5, 0.25, 0.125, 0.0625]
    steppers = [dict(label=s, stepper=s) for s in
                (["verlet", "baoab"] if quick else ["verlet", "euler", "heun", "baoab", "gjf"])]
    if not quick:
        steppers += [dict(label="arkode dormand-prince lie", stepper="arkode"),
                     dict(label="arkode dormand-prince strang", stepper="arkode", splitting="strang")]
    for s in steppers:
        for dt in dts:
            yield dict(s, dt=dt)


def measure(cfg, noise, t_run, scratch):
    dt = cfg["dt"]
    sets = {"integrator.stepper": cfg["stepper"], "integrator.dt": dt,
            "agitation.noise": noise, "run.steps": int(round(t_run / dt)),
            "run.equilibrate": int(round(EQUILIBRATE / dt)), "run.check_every": 1,
            "displacement.every": 1, "displacement.points_per_decade": 20,
            "neighbours.skin": 20.0, "run.observers": ["thermo", "displacement"]}
    if "splitting" in cfg:
        sets["integrator.splitting"] = cfg["splitting"]
    with tempfile.TemporaryDirectory(dir=scratch) as here:
        run = granudiff.run(SCENE, sets, out=os.path.join(here, "free.h5"))
        s = run.summary
        row = dict(T=float(s["temperature"]), T_error=float(s["temperature_error"]), 
                   force_evaluations=float(s["force_evaluations"]),
                   production_seconds=float(run.timing["production_seconds"]))
        lag = run.displacement["lag_time"]
        d2 = run.displacement["d2_raw"]
        d2e = run.displacement["d2_error"]  # block error of the centre-of-mass d2 (1e-3 apart)
        for k, t in enumerate(LAGS):
            i = int(np.argmin(np.abs(lag - t)))
            row[f"lag{k}"] = float(lag[i])
            row[f"d2_{k}"] = float(d2[i])
            row[f"d2_{k}_error"] = float(d2e[i])
    return row


def study(outdir, scratch, quick=False):
    rows = []
    t_run = 100.0 if quick else 200.0
    for noise in ["uniform", "gaussian"]:
        for cfg in configurations(quick):
            m = measure(cfg, noise, t_run, scratch)
            row = dict(noise=noise, label=cfg["label"], stepper=cfg["stepper"], dt=cfg["dt"],
                       rtol="", **m, T_exact=T_EXACT,
                       err_T=abs(m["T"] / T_EXACT - 1), err_T_sigma=m["T_error"] / T_EXACT)
            for k in range(len(LAGS)):
                ex = d2_exact(m[f"lag{k}"])
                row[f"d2_{k}_exact"] = ex
                row[f"err_d2_{k}"] = abs(m[f"d2_{k}"] / ex - 1)
                row[f"err_d2_{k}_sigma"] = m[f"d2_{k}_error"] / ex
            rows.append(row)
    with open(os.path.join(outdir, "langevin.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return rows
