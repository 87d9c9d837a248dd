#!/usr/bin/python3
"""The summary row of one run: row.py PHI T SEED RUN.h5 LEGS.tsv ROW.tsv

Writes a TSV of a header and one line (ROW_FIELDS): the state point (phi, target T, seed), the
run's own numbers read from its file (runfile.read_row: N, stepper, dt, steps, measured T and
its error, D, D_error, diffusive, P, z, Gamma, git_revision) and, from the run's ledger
(leg.py), the CPU seconds summed over its recorded legs, the number of legs and their SLURM job
ids ("-" for a leg outside SLURM).
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runfile  # noqa: E402

ROW_FIELDS = ["phi", "T", "seed", "N", "stepper", "dt", "steps", "T_measured", "T_error", "D",
              "D_error", "diffusive", "P", "z", "Gamma", "cpu_seconds", "legs", "slurm_job_ids",
              "git_revision"]


def main():
    phi, temperature, seed, run, legs, out = sys.argv[1:7]
    row = dict(phi=phi, T=temperature, seed=seed, **runfile.read_row(run))
    with open(legs, newline="") as fh:
        ledger = list(csv.DictReader(fh, delimiter="\t"))
    row["cpu_seconds"] = f"{sum(float(leg['cpu_seconds']) for leg in ledger):.2f}"
    row["legs"] = len(ledger)
    row["slurm_job_ids"] = ",".join(leg["slurm_job_id"] for leg in ledger)
    with open(out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=ROW_FIELDS, delimiter="\t", lineterminator="\n")
        w.writeheader()
        w.writerow({k: repr(v) if isinstance(v, float) else v for k, v in row.items()})


if __name__ == "__main__":
    main()
