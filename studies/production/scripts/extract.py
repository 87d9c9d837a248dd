"""One run file -> one small JSON extract, the committed record of a production run.

The run files and checkpoints stay out of the repository (they are large and do not carry
across machines); the extract holds what the analysis (analyse.py) reads, so the study can be
analysed from the repository alone:
  run:           phi, temperature target, seed, N, stepper, dt, steps, git revision, Gamma,
                 CPU seconds of the run's own process (timing), tag;
  summary:       T, T_error, P, P_error, P_contact, P_kinetic, z (second half of production);
  displacement:  lag_time, d2, d2_error, d4, d4_error, d6, alpha2, d2x, d2y (all disks) and
                 the fit attributes (D, D_error, D_method, not_diffusive, slope, eta2, x, ...);
  halves:        <d^2> of the origins in the first and in the second half of the run (from the
                 time blocks of /displacement/blocks), for D of each half (ageing);
  pdf:           per lag: lag_time, bin_edges, x, y, d2x, d2y, d4x, d4y, samples;
  fields:        per interval: interval_time, the mobile fraction (|d| > 0.5, half a small
                 diameter) and the number of mobile clusters (mobile disks whose starting
                 positions are closer than 1.2 (R_i + R_j), minimum image), and for the figure
                 runs the field itself (positions and displacements, 4 decimals);
  traces:        the 50 traces at about 100 log-spaced times (figure runs only).
Usage: extract.py RUN.h5 OUT.json --target-temperature T [--tag TAG] [--figure]
"""
import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                "python"))
import granudiff  # noqa: E402

MOBILE = 0.5  # half a small diameter (the seed's nucleation picture)
LINK = 1.2    # mobile disks closer than LINK (R_i + R_j) belong to one cluster


def listed(a, digits=None):
    a = np.asarray(a, dtype=float)
    if digits is not None:
        a = np.round(a, digits)
    return [None if not math.isfinite(v) else float(v) for v in a.ravel()]


def clusters(position, radius, mobile, box):
    """Connected components of the mobile disks, linked within LINK (R_i + R_j)."""
    idx = np.flatnonzero(mobile)
    if idx.size == 0:
        return 0
    parent = {i: i for i in idx}

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    p = position[idx]
    r = radius[idx]
    for a in range(idx.size):
        d = p[a + 1:] - p[a]
        d -= box * np.round(d / box)
        close = np.hypot(d[:, 0], d[:, 1]) < LINK * (r[a] + r[a + 1:])
        for b in np.flatnonzero(close) + a + 1:
            ra, rb = find(idx[a]), find(idx[b])
            if ra != rb:
                parent[ra] = rb
    return len({find(i) for i in idx})


def halves(d):
    """<d^2> per lag over the origins of the first and of the second half of the blocks."""
    b = d["blocks"]
    d2, origins = np.asarray(b["d2"]), np.asarray(b["origins"], dtype=float)
    used = int(np.max(np.flatnonzero(origins[:, 0] > 0))) + 1
    out = []
    for lo, hi in ((0, used // 2), (used // 2, used)):
        w = origins[lo:hi]
        s = np.nansum(np.where(w > 0, d2[lo:hi] * w, 0.0), axis=0)
        n = w.sum(axis=0)
        out.append(listed(np.where(n > 0, s / np.where(n > 0, n, 1), np.nan)))
    return out


def extract(path, tag, target, figure):
    r = granudiff.open(path)
    p, s, info, timing = r.parameters, r.summary, r.run_info, r.timing or {}
    out = {"run": {"phi": float(p.get("system.phi", float("nan"))),
                   "temperature_target": float(target),
                   "seed": int(p["run.seed"]), "n": int(p["system.n"]),
                   "stepper": p["integrator.stepper"], "dt": float(p["integrator.dt"]),
                   "steps": int(p["run.steps"]), "git_revision": r.attrs["git_revision"],
                   "Gamma": float(info["Gamma"]), "Gamma_source": info.get("Gamma_source"),
                   "wall_seconds": float(timing.get("wall_seconds", float("nan"))),
                   "tag": tag},
           "summary": {k: float(s[k]) for k in ("temperature", "temperature_error", "pressure",
                                               "pressure_error", "pressure_contact",
                                               "contact_number") if k in s}}
    out["summary"]["pressure_kinetic"] = out["summary"]["pressure"] - out["summary"]["pressure_contact"]
    d = r.displacement
    if d is not None:
        out["displacement"] = {k: listed(d[k]) for k in ("lag_time", "d2", "d2_error", "d4",
                                                         "d4_error", "d6", "alpha2", "d2x",
                                                         "d2y")}
        out["fit"] = {k: (v if isinstance(v, str) else listed([v])[0] if np.ndim(v) == 0
                          else listed(v)) for k, v in d.fit.items()
                      if not k.endswith("definition") and k not in ("units", "species")}
        if "blocks" in d:
            out["halves"] = halves(d)
    pdf = r.pdf
    if pdf is not None and len(pdf["lag_time"]):
        out["pdf"] = {k: listed(pdf[k]) for k in ("lag_time", "samples", "d2x", "d2y", "d4x",
                                                  "d4y") if k in pdf}
        out["pdf"]["bin_edges"] = np.asarray(pdf["bin_edges"]).tolist()
        out["pdf"]["x"] = np.asarray(pdf["x"]).tolist()
        out["pdf"]["y"] = np.asarray(pdf["y"]).tolist()
    f = r.fields
    if f is not None:
        box = r.box  # /final box
        fields = []
        for name, g in sorted(f.items()):
            # The intervals are the subgroups interval_<k> and interval_end; the datasets
            # interval_steps and interval_time beside them list the intervals.
            if not name.startswith("interval_") or not isinstance(g, dict):
                continue
            disp = np.asarray(g["displacement"])
            pos = np.asarray(g["position"])
            radius = np.asarray(g["radius"])
            mobile = np.hypot(disp[:, 0], disp[:, 1]) > MOBILE
            entry = {"name": name, "interval_time": float(g.attrs["interval_time"]),
                     "capped": int(g.attrs.get("capped", 0)),
                     "mobile_fraction": float(mobile.mean()),
                     "mobile_clusters": clusters(pos, radius, mobile, box)}
            if figure:
                entry["position"] = np.round(pos, 4).tolist()
                entry["displacement"] = np.round(disp, 4).tolist()
                entry["radius"] = listed(radius)
            fields.append(entry)
        out["fields"] = {"box": listed(box), "intervals": fields}
    tr = r.traces
    if figure and tr is not None:
        t = np.asarray(tr["time"])
        t = t - t[0]
        keep = np.unique(np.searchsorted(t, np.geomspace(max(t[1], 1e-12), t[-1], 100)))
        keep = keep[keep < t.size]
        out["traces"] = {"time": listed(t[keep]), "d2": np.round(np.asarray(tr["d2"])[keep], 6).tolist()}
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("out")
    ap.add_argument("--tag", default="")
    ap.add_argument("--target-temperature", required=True, help="the T the Gamma was calibrated to")
    ap.add_argument("--figure", action="store_true", help="keep the fields and traces themselves")
    a = ap.parse_args()
    data = extract(a.run, a.tag, a.target_temperature, a.figure)
    tmp = a.out + ".partial"
    with open(tmp, "w") as fh:
        json.dump(data, fh, separators=(",", ":"))
    os.replace(tmp, a.out)


if __name__ == "__main__":
    main()
