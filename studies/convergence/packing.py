"""Time-step and stepper error on the seed's agitated packing (N = 1000, mu = 0.1), at phi = 0.83
(jammed at rest: our phi_J = 0.821) and 0.80 (below it).

Per phi: one calibration (verlet, dt = 5e-4, T = 1.5, seed S0) fixes Gamma; per seed s: a
packing prepared in-process and aged at that Gamma (verlet, dt = 5e-4, AGE time units) whose
final state starts every stepper run. Each run: EQUIL unmeasured time units at its own dt, then
PROD measured. Reference: heun at the smallest dt. Errors of T, P, z and <d^2> at three lags
relative to the reference, per seed (the same seed gives every stepper at one dt the same kicks:
common random numbers; a different dt draws different kicks), then averaged over the seeds; the
statistical error of a difference is sqrt(e_run^2 + e_ref^2) from the runs' block errors,
combined over seeds. A discretisation error is claimed only where it exceeds 2 of those.
"""
import csv
import os
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import granudiff  # noqa: E402
from two_disk import cost  # noqa: E402

SCENE = os.path.join(ROOT, "studies", "scenes", "agitated.toml")
QUANTITIES = ["temperature", "pressure", "contact_number"]
LAGS = [0.05, 0.2, 0.5]


def plan(quick):
    if quick:
        return dict(phis=[0.80], seeds=[1], n=300, age=10.0, equil=1.0, prod=4.0,
                    steppers=["verlet", "heun"], dts=[1e-3, 5e-4], ref_dt=2.5e-4, cal_warmup=5000)
    return dict(phis=[0.83, 0.80], seeds=[1, 2], n=1000, age=30.0, equil=2.0, prod=8.0,
                steppers=["verlet", "baoab", "heun", "arkode"], dts=[1e-3, 5e-4],
                ref_dt=2.5e-4, cal_warmup=40000)


def common(p, phi):
    return {"system.n": p["n"], "system.phi": phi, "run.observers": ["thermo", "displacement"]}


def calibrate(p, phi, scratch):
    out = os.path.join(scratch, f"cal-{phi}.h5")
    if not os.path.exists(out):
        granudiff.run(SCENE, dict(common(p, phi), **{"run.steps": 2000, "run.seed": 1000,
                                                      "agitation.calibration_warmup": p["cal_warmup"]}),
                      out=out)
    return float(granudiff.open(out).run_info["Gamma"])


def aged(p, phi, seed, gamma_big, scratch):
    out = os.path.join(scratch, f"aged-{phi}-{seed}.h5")
    if not os.path.exists(out):
        granudiff.run(SCENE, dict(common(p, phi), **{"agitation.Gamma": gamma_big, "run.seed": seed,
                                                      "run.steps": int(p["age"] / 5e-4)}),
                      unset=["agitation.temperature"], out=out)
    return out


def measure(p, phi, start, seed, gamma_big, stepper, dt, scratch):
    sets = {"initial.from": start, "system.n": p["n"], "agitation.Gamma": gamma_big,
            "run.seed": seed, "integrator.stepper": stepper, "integrator.dt": dt,
            "run.equilibrate": int(round(p["equil"] / dt)), "run.steps": int(round(p["prod"] / dt)),
            "run.check_every": max(1, int(round(0.01 / dt))),
            "run.observers": ["thermo", "displacement"]}
    with tempfile.TemporaryDirectory(dir=scratch) as here:
        run = granudiff.run(SCENE, sets, unset=["agitation.temperature", "system.phi"],
                            out=os.path.join(here, "pk.h5"))
        s = run.summary
        row = {q: float(s[q]) for q in QUANTITIES}
        row["temperature_error"] = float(s["temperature_error"])
        row["pressure_error"] = float(s["pressure_error"])
        z = run.thermo["contact_number"]
        z = z[len(z) // 2:]
        blocks = np.array_split(z, 8)
        row["contact_number_error"] = float(np.std([b.mean() for b in blocks], ddof=1) / np.sqrt(8))
        lag = run.displacement["lag_time"]
        d2, d2e = run.displacement["d2"], run.displacement["d2_error"]
        for k, t in enumerate(LAGS):
            i = int(np.argmin(np.abs(lag - t)))
            row[f"d2_{k}"], row[f"d2_{k}_error"], row[f"lag{k}"] = float(d2[i]), float(d2e[i]), float(lag[i])
        row.update(cost(run))
    return row


def pairs(p):
    """(stepper, dt) of the plan; arkode (10 force evaluations a step here) at the largest dt only."""
    return [(s, dt) for s in p["steppers"] for dt in p["dts"] if s != "arkode" or dt == p["dts"][0]]


KEYS = QUANTITIES + [f"d2_{k}" for k in range(len(LAGS))]


def study(outdir, scratch, quick=False):
    p = plan(quick)
    raw = []
    for phi in p["phis"]:
        gamma_big = calibrate(p, phi, scratch)
        for seed in p["seeds"]:
            start = aged(p, phi, seed, gamma_big, scratch)
            runs = [("heun", p["ref_dt"], True)] + [(s, dt, False) for s, dt in pairs(p)]
            for stepper, dt, is_ref in runs:
                m = measure(p, phi, start, seed, gamma_big, stepper, dt, scratch)
                raw.append(dict(phi=phi, seed=seed, Gamma=gamma_big, stepper=stepper, dt=dt,
                                reference=int(is_ref), **m))
    with open(os.path.join(outdir, "packing_runs.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(raw[0]))
        w.writeheader()
        w.writerows(raw)
    # Errors against the reference, per seed, then over seeds.
    rows = []
    for phi in p["phis"]:
        for stepper, dt in pairs(p):
            row = dict(phi=phi, label=stepper, stepper=stepper, dt=dt, rtol="")
            runs = [r for r in raw if r["phi"] == phi and r["stepper"] == stepper
                    and r["dt"] == dt and not r["reference"]]
            refs = {r["seed"]: r for r in raw if r["phi"] == phi and r["reference"]}
            row["force_evaluations"] = np.mean([r["force_evaluations"] for r in runs])
            row["production_seconds"] = np.mean([r["production_seconds"] for r in runs])
            for key in KEYS:
                diffs = [(r[key] - refs[r["seed"]][key]) / refs[r["seed"]][key] for r in runs]
                errs = [np.hypot(r[key + "_error"], refs[r["seed"]][key + "_error"])
                        / refs[r["seed"]][key] for r in runs]
                row[f"bias_{key}"] = float(np.mean(diffs))
                row[f"err_{key}"] = abs(float(np.mean(diffs)))
                # block errors understate the slow wandering of T and P near jamming: with
                # several seeds the scatter of the differences over seeds is used if larger
                sigma = float(np.sqrt(np.sum(np.square(errs)))) / len(errs)
                if len(diffs) > 1:
                    sigma = max(sigma, float(np.std(diffs, ddof=1) / np.sqrt(len(diffs))))
                row[f"err_{key}_sigma"] = sigma
                row[f"significant_{key}"] = int(row[f"err_{key}"] > 2 * row[f"err_{key}_sigma"])
            rows.append(row)
    with open(os.path.join(outdir, "packing.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return rows, p
