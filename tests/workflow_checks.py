#!/usr/bin/python3
"""Checks of a finished reduced sweep (tests/workflow_harness.sh): workflow_checks.py DIR LEGS_RE VERSION

References, each independent of the code under test (studies/production/scripts):
- the grid: config-reduced.yaml, every (phi, T, seed) exactly once in runs.tsv;
- each row against its run file, read here with h5py (exact, the row stores repr of the
  float): T, T_error, P, z from /summary, D, D_error and the flag (either name) from
  /displacement, N, stepper, dt, steps from /parameters, git_revision from the root;
- Gamma: every seed's row and run file carry the calibration file's /run Gamma, whose
  Gamma_source is "calibrated" (exact: frozen once per (phi, T)), and /run Gamma_source names
  that file;
- git_revision: the one `granudiff --version` prints (VERSION);
- each leg's SLURM job id matches LEGS_RE ("-" outside SLURM);
- D_table.tsv: per (phi, T) the mean over seeds of the rows' D and sd / sqrt(n) (numpy,
  ddof = 1) to 1e-12 relative, the diffusive count; D.png a PNG.
"""
import csv
import os
import re
import sys

import h5py
import numpy as np
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study_checks import check, finish  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_tsv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh, delimiter="\t"))


def attr(group, name):
    v = group.attrs[name]
    v = v.item() if np.ndim(v) == 0 and hasattr(v, "item") else v
    return v.decode() if isinstance(v, bytes) else v


def main():
    d, legs_re, version = sys.argv[1], re.compile(sys.argv[2]), sys.argv[3]
    cfg = yaml.safe_load(open(os.path.join(ROOT, "studies/production/config-reduced.yaml")))
    grid = {(f"{p:g}", f"{t:g}", str(s)) for p in cfg["phi"] for t in cfg["temperature"]
            for s in cfg["seeds"]}
    rows = read_tsv(os.path.join(d, "runs.tsv"))
    keys = [(r["phi"], r["T"], r["seed"]) for r in rows]
    check(sorted(keys) == sorted(grid), f"runs.tsv holds each of the {len(grid)} grid points once")

    for r in rows:
        stem = f"phi{r['phi']}_T{r['T']}_seed{r['seed']}"
        cal_path = f"calibration/phi{r['phi']}_T{r['T']}.h5"
        with h5py.File(os.path.join(d, "runs", stem + ".h5"), "r") as f, \
                h5py.File(os.path.join(d, cal_path), "r") as c:
            s, disp, p = f["summary"], f["displacement"], f["parameters"]
            flag = "not_diffusive" if "not_diffusive" in disp.attrs else "D_upper_bound"
            expected = dict(T_measured=attr(s, "temperature"), T_error=attr(s, "temperature_error"),
                            P=attr(s, "pressure"), z=attr(s, "contact_number"), D=attr(disp, "D"),
                            D_error=attr(disp, "D_error"), Gamma=attr(f["run"], "Gamma"))
            bad = [k for k, v in expected.items() if float(r[k]) != float(v)]
            bad += [k for k, v in dict(N=attr(p, "system.n"), steps=attr(p, "run.steps")).items()
                    if int(r[k]) != int(v)]
            bad += [] if r["stepper"] == attr(p, "integrator.stepper") else ["stepper"]
            bad += [] if float(r["dt"]) == attr(p, "integrator.dt") else ["dt"]
            bad += [] if int(r["diffusive"]) == 1 - int(attr(disp, flag)) else ["diffusive"]
            bad += [] if r["git_revision"] == attr(f, "git_revision") else ["git_revision"]
            check(not bad, f"{stem}: the row equals its run file" + (f" (differ: {bad})" if bad else ""))
            # The calibrated Gamma: /run Gamma with Gamma_source "calibrated" (README "Output").
            cal_gamma = attr(c["run"], "Gamma")
            check(attr(c["run"], "Gamma_source") == "calibrated" and float(r["Gamma"]) == cal_gamma
                  and attr(f["run"], "Gamma_source") == cal_path,
                  f"{stem}: Gamma {r['Gamma']} is the calibration's {cal_gamma!r} from "
                  f"{attr(f['run'], 'Gamma_source')}")
        check(r["git_revision"] != "" and r["git_revision"] in version,
              f"{stem}: git_revision {r['git_revision']} is the binary's ({version.strip()})")
        ids = r["slurm_job_ids"].split(",")
        check(int(r["legs"]) == len(ids) >= 1 and all(legs_re.fullmatch(i) for i in ids),
              f"{stem}: legs {r['legs']}, SLURM job ids {r['slurm_job_ids']} match {legs_re.pattern}")

    table = read_tsv(os.path.join(d, "D_table.tsv"))
    check(len(table) == len(cfg["phi"]) * len(cfg["temperature"]),
          f"D_table.tsv has one line per state point ({len(table)})")
    for t in table:
        seeds = [r for r in rows if (r["phi"], r["T"]) == (t["phi"], t["T"])]
        D = np.array([float(r["D"]) for r in seeds])
        mean, sem = D.mean(), D.std(ddof=1) / np.sqrt(len(D))
        ok = (int(t["seeds"]) == len(cfg["seeds"]) == len(D)
              and abs(float(t["D"]) - mean) <= 1e-12 * abs(mean)
              and abs(float(t["D_error"]) - sem) <= 1e-12 * abs(sem)
              and t["diffusive"] == f"{sum(int(r['diffusive']) for r in seeds)}/{len(D)}")
        check(ok, f"phi {t['phi']} T {t['T']}: D {float(t['D']):.5g} +- {float(t['D_error']):.2g} "
                  f"is the mean of its {len(D)} seeds {D.round(5).tolist()} +- sd/sqrt(n) {sem:.2g}")
    with open(os.path.join(d, "D.png"), "rb") as fh:
        check(fh.read(8) == b"\x89PNG\r\n\x1a\n", "D.png is a PNG")
    finish()


if __name__ == "__main__":
    main()
