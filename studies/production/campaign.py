#!/usr/bin/python3
"""The production campaign: every series of the study through the Snakemake workflow, in an
order whose partial results are usable, its extracts written into the repository.

  studies/production/campaign.py WORKDIR [--cores K] [--series NAME ...] [--dry-run]
                                         [--snakemake "OPTIONS"]

Series, in order (config.yaml with the overlay series/NAME.yaml; README "Production study"):
revision-check (the build that runs the campaign, $GRANUDIFF or build/granudiff, at one sweep
point, compared with the sweep's first build: once per build, in revision-check/REVISION/), dt-check (the
stepper's dt near jamming, before the sweep is trusted there), the sweep's first seed (every
point), then gas, delta-dt, delta-stepper, size-2000, fast-compression, size-4000, long (so that
every part of the analysis has data early), then the sweep's other seeds.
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
import math
import os
import re
import shlex
import subprocess
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
import granudiff  # noqa: E402
SERIES = ["revision-check", "dt-check", "sweep", "gas", "delta-dt", "delta-stepper", "size-2000",
          "fast-compression", "size-4000", "long"]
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


def build_revision():
    """The git revision of the binary the workflow runs ($GRANUDIFF, else the source tree's
    build/granudiff, as the Snakefile finds it), from its --version line."""
    out = subprocess.run([granudiff.find_binary(), "--version"], capture_output=True, text=True,
                         check=True).stdout
    m = re.search(r"\(git ([0-9a-zA-Z-]+)\)", out)
    if not m:
        sys.exit(f"campaign: no git revision in the --version line {out.strip()!r}")
    return m.group(1)


def revision_agrees(results, sigmas=3.0):
    """The gate of a new build (issue item 2): D of its revision-check run against the sweep's
    run of the same point made by another revision, within `sigmas` of their combined errors.
    True when the sweep has no such run yet (the campaign's first build); False while the check
    has no extract (not run, or not finished)."""
    names = sorted(os.listdir(results)) if os.path.isdir(results) else []
    if not names:
        print(f"campaign: this build has no revision check yet ({results})", flush=True)
        return False
    for name in names:
        with open(os.path.join(results, name)) as fh:
            new = json.load(fh)
        path = os.path.join(EXTRACTS, "sweep", name)
        if not os.path.exists(path):
            continue
        with open(path) as fh:
            old = json.load(fh)
        if old["run"]["git_revision"] == new["run"]["git_revision"]:
            continue
        d = float(new["fit"]["D"]) - float(old["fit"]["D"])
        e = math.hypot(float(new["fit"]["D_error"]), float(old["fit"]["D_error"]))
        print(f"campaign: revision check {name}: D {new['fit']['D']:.4g} ({new['run']['git_revision']}) "
              f"vs {old['fit']['D']:.4g} ({old['run']['git_revision']}), {d / e:+.2f} sigma", flush=True)
        if not abs(d) <= sigmas * e:
            return False
    return True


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
    chosen = [s for s in SERIES if s in a.series]
    if "revision-check" not in chosen and not a.dry_run and not revision_agrees(
            os.path.join(EXTRACTS, "revision-check", build_revision())):
        print("campaign: run --series revision-check with this build first", flush=True)
        return 1
    for series, seeds in stages(chosen):
        config, files = load(series)
        # One revision check per build: its extract and its working directory under the
        # build's revision, so that a new build is checked before it continues the campaign.
        sub = [series, build_revision()] if series == "revision-check" else [series]
        results = os.path.join(EXTRACTS, *sub)
        os.makedirs(results, exist_ok=True)
        workdir = os.path.join(os.path.abspath(a.workdir), *sub)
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
        if series == "revision-check" and not a.dry_run and not revision_agrees(results):
            print("campaign: the revision check of this build did not pass (above); the campaign "
                  "stops (find why before continuing on this build)", flush=True)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
