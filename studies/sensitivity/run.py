#!/usr/bin/python3
"""Sensitivity of D(phi, T) and of the Arrhenius barrier Delta(phi) to the stepper and dt
(README "Sensitivity study"). A resumable driver:

  /usr/bin/python3 studies/sensitivity/run.py [--plan full|quick] [--results DIR] [--max-jobs K]
                                              [--workers W] [--estimate]

The job list is every (seed, phi, stepper, dt, T) of the plan, cheapest first within a seed.
Each finished run appends one row of small results (T, D_window, its block error, the
not_diffusive flag, P, z, costs; never trajectories) to DIR/runs.csv; a rerun skips the jobs already there. The
calibration of each (phi, T) (verlet, dt = 5e-4, one seed) is done once and kept in
DIR/calibration.csv: every run of that state point uses its Gamma (a fixed SDE), and reports
its own measured T. --estimate prints the projected CPU time of what is left and exits.
--workers W runs W jobs at once, each a one-thread process (OMP_NUM_THREADS=1); the rows are
the same whatever W, only their order in runs.csv changes.
"""
import argparse
import concurrent.futures
import csv
import os
import resource
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "python"))
import granudiff  # noqa: E402

SCENE = os.path.join(ROOT, "studies", "scenes", "agitated.toml")
# Relative cost per step (force evaluations per step on an agitated frictional packing).
COST = {"verlet": 1.0, "baoab": 1.0, "heun": 2.0, "arkode": 10.0}

PLANS = {
    # phi below our phi_J = 0.821 where the diffusive regime is reached within the run: at
    # N = 256 and T = 1.16 the log slope of <d^2> is 0.54 over [0.5, 5] at phi = 0.80 (still 0.5
    # at t = 28), 0.83 over [0.9, 9] at 0.75, 0.94 over [2, 21] at 0.70: the run lengths put the
    # fit decade (ending at run / 16) at [10, 100] for 0.70 and [20, 200] for 0.75.
    "full": dict(scene=SCENE, free=False, n=256, phis={0.70: 1600.0, 0.75: 3200.0}, temperatures=[1.16, 1.5, 2.08],
                 steppers=["verlet", "baoab", "heun", "arkode"], dts=[2e-3, 1e-3, 5e-4],
                 seeds=[1, 2, 3], equilibrate=20.0, cal_warmup=20000),
    # The suite's reduced version (tests/cli_study_sensitivity.sh): free Langevin disks
    # (studies/scenes/free-langevin.toml, phi recorded as 0), where Gamma = 4 m gamma T gives T
    # and D = T / (m gamma) exactly in the continuum, so the Arrhenius fit of ln(D / sqrt(T))
    # must return the free-gas Delta (README "Sensitivity study"). Long runs (fit decade [5, 50])
    # keep the exp(-gamma t) curvature of <d^2> out of the D fit.
    "quick": dict(scene=os.path.join(ROOT, "studies", "scenes", "free-langevin.toml"), free=True, n=200, phis={0.0: 800.0},
                  temperatures=[1.16, 1.5, 2.08], steppers=["verlet", "heun"], dts=[0.2, 0.05],
                  seeds=[1, 2], equilibrate=10.0, cal_warmup=0),
}

RUN_FIELDS = ["phi", "T_target", "seed", "stepper", "dt", "Gamma", "T", "T_error", "D",
              "D_error", "not_diffusive", "slope", "slope_error", "D_fit_t0", "D_fit_t1",
              "pressure", "contact_number", "force_evaluations", "production_seconds",
              "cpu_seconds", "t_run"]


def jobs(plan):
    out = []
    for seed in plan["seeds"]:
        for phi, t_run in plan["phis"].items():
            for stepper in plan["steppers"]:
                for dt in plan["dts"]:
                    for temp in plan["temperatures"]:
                        out.append(dict(seed=seed, phi=phi, stepper=stepper, dt=dt, T_target=temp,
                                        t_run=t_run))
    # cheapest first within a seed, so that whole comparable sets appear early
    out.sort(key=lambda j: (j["seed"], COST[j["stepper"]] / j["dt"] * j["t_run"], j["phi"]))
    return out


def key(j):
    return (float(j["phi"]), float(j["T_target"]), int(j["seed"]), j["stepper"], float(j["dt"]))


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def append_csv(path, fields, row):
    new = not os.path.exists(path)
    with open(path, "a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields)
        if new:
            w.writeheader()
        w.writerow(row)
        fh.flush()
        os.fsync(fh.fileno())


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def base_sets(plan, phi):
    sets = {"system.n": plan["n"], "run.observers": ["thermo", "displacement"]}
    if plan["free"]:
        sets.update({"neighbours.skin": 20.0, "displacement.points_per_decade": 4})
    else:
        sets["system.phi"] = phi
    return sets


def calibration(plan, phi, temp, results, scratch):
    if plan["free"]:
        return 4 * temp  # free disk, m = gamma = 1: T = Gamma / (4 m gamma) (README "Agitation")
    path = os.path.join(results, "calibration.csv")
    for r in read_csv(path):
        if float(r["phi"]) == phi and float(r["T_target"]) == temp and int(r["n"]) == plan["n"]:
            return float(r["Gamma"])
    c0 = child_cpu()
    with tempfile.TemporaryDirectory(dir=scratch) as here:  # the run file and its checkpoint
        run = granudiff.run(plan["scene"], dict(base_sets(plan, phi), **{
            "agitation.temperature": temp, "run.seed": 1000, "run.steps": 2000,
            "agitation.calibration_warmup": plan["cal_warmup"]}), out=os.path.join(here, "cal.h5"))
        gamma_big = float(run.run_info["Gamma"])
        t_cal = float(run.summary["temperature"])  # production's second half
    append_csv(path, ["phi", "T_target", "n", "Gamma", "T_calibration", "cpu_seconds"],
               dict(phi=phi, T_target=temp, n=plan["n"], Gamma=gamma_big, T_calibration=t_cal,
                    cpu_seconds=round(child_cpu() - c0, 2)))
    return gamma_big


def run_job(plan, j, gamma_big, scratch):
    dt = j["dt"]
    out = os.path.join(scratch, "run.h5")
    sets = dict(base_sets(plan, j["phi"]), **{
        "agitation.Gamma": gamma_big, "run.seed": j["seed"], "integrator.stepper": j["stepper"],
        "integrator.dt": dt, "run.equilibrate": int(round(plan["equilibrate"] / dt)),
        "run.steps": int(round(j["t_run"] / dt)), "run.check_every": max(1, int(round(0.05 / dt)))})
    c0 = child_cpu()
    try:
        run = granudiff.run(plan["scene"], sets, unset=[] if plan["free"] else ["agitation.temperature"],
                            out=out)
    except granudiff.RunError as e:
        if e.returncode != 3:  # 3: the run went unstable (README "Running a scene")
            raise
        return dict(j, Gamma=gamma_big, T="unstable", cpu_seconds=round(child_cpu() - c0, 2),
                    D=e.message[:80])
    s, d = run.summary, run.displacement.fit
    row = dict(j, Gamma=gamma_big, T=float(s["temperature"]), T_error=float(s["temperature_error"]),
               D=float(d["D_window"]), D_error=float(d["D_window_error"]),
               not_diffusive=int(d["not_diffusive"]),
               slope=float(d["slope"]), slope_error=float(d["slope_error"]),
               D_fit_t0=float(d["D_fit_range"][0]), D_fit_t1=float(d["D_fit_range"][1]),
               pressure=float(s["pressure"]), contact_number=float(s["contact_number"]),
               force_evaluations=float(s["force_evaluations"]),
               production_seconds=float(run.timing["production_seconds"]))
    os.remove(out)
    row["cpu_seconds"] = round(child_cpu() - c0, 2)
    return row


def run_job_alone(plan, j, gamma_big):
    """run_job in a worker process: its own scratch folder, its own child CPU clock."""
    with tempfile.TemporaryDirectory() as scratch:
        return run_job(plan, j, gamma_big, scratch)


def report(runs_csv, k, n_left, j, row):
    append_csv(runs_csv, RUN_FIELDS, {f: row.get(f, "") for f in RUN_FIELDS})
    print(f"[{k + 1}/{n_left}] phi {j['phi']} T* {j['T_target']} seed {j['seed']} "
          f"{j['stepper']} dt {j['dt']}: T {row['T']} D {row.get('D')} "
          f"(not diffusive {row.get('not_diffusive', '')}) cpu {row['cpu_seconds']} s", flush=True)


def work(plan, j):
    """Verlet-equivalent particle-steps of a job (cost per step times steps times N)."""
    return COST[j["stepper"]] * (float(j["t_run"]) + plan["equilibrate"]) / float(j["dt"]) * plan["n"]


def estimate(plan, left, done_rows):
    """CPU seconds of the jobs left, at the rate of the finished runs (particle-steps per CPU
    second, verlet-equivalent), else at 1e7 per second (verlet, N = 256, one core)."""
    cpu = sum(float(r["cpu_seconds"]) for r in done_rows if r["cpu_seconds"])
    w = sum(work(plan, r) for r in done_rows if r["cpu_seconds"])
    rate = w / cpu if cpu > 0 else 1e7
    return sum(work(plan, j) for j in left) / rate


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--plan", choices=PLANS, default="full")
    ap.add_argument("--results", default=os.path.join(HERE, "results"))
    ap.add_argument("--max-jobs", type=int, default=0, help="stop after K new runs (0: all)")
    ap.add_argument("--workers", type=int, default=1, help="jobs at once (default 1)")
    ap.add_argument("--estimate", action="store_true")
    a = ap.parse_args()
    plan = PLANS[a.plan]
    os.makedirs(a.results, exist_ok=True)
    runs_csv = os.path.join(a.results, "runs.csv")
    done_rows = read_csv(runs_csv)
    done = {key(r) for r in done_rows}
    left = [j for j in jobs(plan) if key(j) not in done]
    print(f"{len(done)} runs done, {len(left)} left; projected CPU of what is left: "
          f"{estimate(plan, left, done_rows) / 3600:.1f} h (CPU so far "
          f"{sum(float(r['cpu_seconds'] or 0) for r in done_rows) / 3600:.2f} h)", flush=True)
    if a.estimate:
        return
    if a.max_jobs:
        left = left[:a.max_jobs]
    with tempfile.TemporaryDirectory() as scratch:  # calibrations first, one at a time
        gammas = [calibration(plan, j["phi"], j["T_target"], a.results, scratch) for j in left]
    if a.workers > 1:
        os.environ["OMP_NUM_THREADS"] = "1"
    with concurrent.futures.ProcessPoolExecutor(max_workers=a.workers) as pool:
        futures = {pool.submit(run_job_alone, plan, j, g): j for j, g in zip(left, gammas)}
        for k, fut in enumerate(concurrent.futures.as_completed(futures)):
            report(runs_csv, k, len(left), futures[fut], fut.result())

if __name__ == "__main__":
    main()
