#!/usr/bin/python3
"""The production campaign: every series of the study through the Snakemake workflow, in an
order whose partial results are usable, its extracts written into the repository.

  studies/production/campaign.py WORKDIR [--cores K] [--series NAME ...] [--dry-run]
                                         [--snakemake "OPTIONS"]

Series, in order (config.yaml with the overlay series/NAME.yaml; README "Production study"):
revision-check (a new build against the extracts of the build before it), dt-check (the
stepper's dt near jamming, before the sweep is trusted there), the sweep's first seed (every
point), then gas, delta-dt, delta-stepper, size-2000, fast-compression, size-4000 (so that every
part of the analysis has data early), then the sweep's other seeds.
Each series has its own working directory WORKDIR/NAME (packings, calibrations, run files,
checkpoints: never committed) and writes one extract per run into
studies/production/results/extracts/NAME/ (committed). Only runs whose extract is missing are
asked for, so a campaign continued on a machine that has lost WORKDIR redoes no finished run;
one that still has WORKDIR continues killed runs from their checkpoints (every run passes
--resume; snakemake is started with --rerun-incomplete). Stop it at any time (Ctrl-C, SIGTERM:
the runs write checkpoints).
"""
import argparse
import json
import os
import shlex
import subprocess
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
SERIES = ["revision-check", "dt-check", "sweep", "gas", "delta-dt", "delta-stepper", "size-2000",
          "fast-compression", "size-4000"]
EXTRACTS = os.path.join(HERE, "results", "extracts")


def tag(x):
    return f"{float(x):g}"  # as the Snakefile spells a grid value


def load(series):
    with open(os.path.join(HERE, "config.yaml")) as fh:
        config = yaml.safe_load(fh)
    files = [os.path.join(HERE, "config.yaml")]
    if series != "sweep":
        overlay = os.path.join(HERE, "series", series + ".yaml")
        with open(overlay) as fh:
            config.update(yaml.safe_load(fh))
        files.append(overlay)
    return config, files


def run_steps(config, phi):
    for k, v in config["run_time"].items():
        if tag(k) == tag(phi):
            return int(round(float(v) / float(config["dt"])))
    raise ValueError(f"config: no run_time for phi = {phi}")


def missing(config, results, seeds):
    """The extracts to make: those absent, and those of runs shorter than the config asks for
    (run_time raised: the run is extended from its kept checkpoint where WORKDIR still has it)."""
    out = []
    for s in seeds:
        for p in config["phi"]:
            for t in config["temperature"]:
                path = os.path.join(results, f"phi{tag(p)}_T{tag(t)}_seed{s}.json")
                if os.path.exists(path):
                    with open(path) as fh:
                        if json.load(fh)["run"]["steps"] >= run_steps(config, p):
                            continue
                out.append(path)
    return out


def stages(chosen):
    """(series, seeds) in campaign order; seeds None means all of the series' seeds."""
    sweep_seeds = load("sweep")[0]["seeds"]
    first = [(s, [sweep_seeds[0]] if s == "sweep" else None) for s in chosen]
    rest = [("sweep", [s]) for s in sweep_seeds[1:]] if "sweep" in chosen else []
    return first + rest


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("workdir")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--series", nargs="*", default=SERIES, choices=SERIES)
    ap.add_argument("--dry-run", action="store_true")
    ap.add_argument("--snakemake", default="", help="extra snakemake options")
    a = ap.parse_args()
    for series, seeds in stages([s for s in SERIES if s in a.series]):
        config, files = load(series)
        results = os.path.join(EXTRACTS, series)
        os.makedirs(results, exist_ok=True)
        workdir = os.path.join(os.path.abspath(a.workdir), series)
        os.makedirs(workdir, exist_ok=True)
        for seeds in [seeds or config["seeds"]]:
            targets = missing(config, results, seeds)
            if not targets:
                continue
            # The targets first: --configfile and --config take every argument after them.
            cmd = (["snakemake", *targets, "-s", os.path.join(HERE, "Snakefile"), "-d", workdir,
                    "--cores", str(a.cores), "--rerun-incomplete", "--keep-going"]
                   + shlex.split(a.snakemake) + (["-n"] if a.dry_run else [])
                   + ["--configfile", *files, "--config", f"results={results}", f"tag={series}"])
            print(f"campaign: {series} seeds {seeds}: {len(targets)} runs", flush=True)
            subprocess.run(["snakemake", "-s", os.path.join(HERE, "Snakefile"), "-d", workdir,
                            "--unlock"], capture_output=True)
            status = subprocess.run(cmd).returncode
            if status != 0 and not a.dry_run:
                print(f"campaign: {series} ended with status {status} (see {workdir}/logs)",
                      flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
