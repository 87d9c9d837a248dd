#!/usr/bin/python3
"""Tables and figures of the sensitivity study from DIR/runs.csv (studies/sensitivity/run.py).

  /usr/bin/python3 studies/sensitivity/analyse.py [--results DIR]

Writes DIR/state_points.csv (D per phi, T*, stepper, dt: mean over seeds), DIR/barriers.csv
(Delta per phi, stepper, dt), DIR/table.md and DIR/arrhenius.png, DIR/bias.png.

Arrhenius barrier (the seed's Eq. dxib: D ~ sigma sqrt(T/m) exp(-Delta(phi)/T)
(phi_J - phi)^(nu theta)): at fixed phi, Delta = -slope of ln(D / sqrt(T)) against 1/T, a
weighted straight line (weights from the errors of ln D). Fitting ln D instead would add the
sqrt(T) prefactor's 1/2 ln T to the barrier, i.e. bias Delta by about T/2. T is the runs' own
measured T (m <v^2> / 2, README; the seed's T is read as m <v^2>), D the run file's D_window
(2D Einstein line fit over the fit decade, /displacement) with its block error; runs flagged
not_diffusive (log slope of <d^2> over the fit decade off 1 by more than max(0.05, 2 errors))
are counted in the tables. They are kept in the fits: all runs of a phi have the same fit
decade, so D_window is the same observable for every stepper and dt, and its differences
between steppers are still measured.

Errors: per (phi, T*, stepper, dt) the mean of D over seeds, its error the larger of the seeds'
standard error and the combined block errors. The bias of a stepper at dt is the mean over T* of
D / D_ref - 1 against the reference (heun at the smallest dt); "within" when |bias| < 2 sigma.
The barrier's shift Delta - Delta_ref is tested the same way ("Delta within"). Both errors are
combined as if independent; the runs of one seed share the packing (and, at one dt, the kicks),
so the true error of a difference is smaller and the test is conservative.
"""
import argparse
import csv
import os
from collections import defaultdict

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def load(path):
    rows = []
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            if r["T"] == "unstable":
                continue
            for k in ["phi", "T_target", "dt", "T", "T_error", "D", "D_error", "cpu_seconds"]:
                r[k] = float(r[k])
            r["seed"], r["not_diffusive"] = int(r["seed"]), int(r["not_diffusive"])
            rows.append(r)
    return rows


def state_points(rows):
    groups = defaultdict(list)
    for r in rows:
        groups[(r["phi"], r["T_target"], r["stepper"], r["dt"])].append(r)
    out = []
    for (phi, tt, stepper, dt), rs in sorted(groups.items()):
        good = rs
        d = np.array([r["D"] for r in good])
        de = np.array([r["D_error"] for r in good])
        t = np.array([r["T"] for r in rs])
        n = len(good)
        if n:
            block = np.sqrt(np.sum(de**2)) / n
            sem = np.std(d, ddof=1) / np.sqrt(n) if n > 1 else np.nan
            d_err = np.nanmax([block, sem])
        out.append(dict(phi=phi, T_target=tt, stepper=stepper, dt=dt, seeds=len(rs),
                        not_diffusive=sum(r["not_diffusive"] for r in rs), T=t.mean(),
                        T_error=np.std(t, ddof=1) / np.sqrt(len(t)) if len(t) > 1 else rs[0]["T_error"],
                        D=d.mean() if n else np.nan, D_error=d_err if n else np.nan))
    return out


def arrhenius(points):
    """Weighted fit of ln(D / sqrt(T)) = a - Delta / T; returns Delta, its error, a."""
    pts = [p for p in points if np.isfinite(p["D"])]
    if len(pts) < 2:
        return np.nan, np.nan, np.nan
    x = np.array([1 / p["T"] for p in pts])
    y = np.array([np.log(p["D"] / np.sqrt(p["T"])) for p in pts])
    s = np.array([p["D_error"] / p["D"] for p in pts])
    w = 1 / s**2
    a_mat = np.vstack([np.ones_like(x), x]).T
    cov = np.linalg.inv(a_mat.T @ (w[:, None] * a_mat))
    coef = cov @ (a_mat.T @ (w * y))
    return -coef[1], np.sqrt(cov[1, 1]), coef[0]


def reference(at_phi):
    """The reference state points of one phi, by T*: heun at its smallest dt (none without heun)."""
    heun_dts = sorted({p["dt"] for p in at_phi if p["stepper"] == "heun"})
    return {p["T_target"]: p for p in at_phi
            if p["stepper"] == "heun" and heun_dts and p["dt"] == heun_dts[0]}


def analyse(results):
    rows = load(os.path.join(results, "runs.csv"))
    points = state_points(rows)
    with open(os.path.join(results, "state_points.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(points[0]))
        w.writeheader()
        w.writerows(points)
    barriers = []
    for phi in sorted({p["phi"] for p in points}):
        at_phi = [p for p in points if p["phi"] == phi]
        ref = reference(at_phi)
        ref_delta, ref_delta_err, _ = arrhenius(list(ref.values()))
        for stepper in sorted({p["stepper"] for p in at_phi}):
            for dt in sorted({p["dt"] for p in at_phi if p["stepper"] == stepper}):
                sel = [p for p in at_phi if p["stepper"] == stepper and p["dt"] == dt]
                delta, delta_err, _ = arrhenius(sel)
                bias, sig = [], []
                for p in sel:
                    r = ref.get(p["T_target"])
                    if r is None or r is p or not np.isfinite(p["D"] * r["D"]):
                        continue
                    bias.append(p["D"] / r["D"] - 1)
                    sig.append(np.hypot(p["D_error"] / r["D"], p["D"] * r["D_error"] / r["D"] ** 2))
                b = float(np.mean(bias)) if bias else np.nan
                sb = float(np.sqrt(np.sum(np.square(sig)))) / len(sig) if sig else np.nan
                shift = delta - ref_delta if bias else np.nan
                shift_err = float(np.hypot(delta_err, ref_delta_err)) if bias else np.nan
                barriers.append(dict(phi=phi, stepper=stepper, dt=dt, temperatures=len(sel),
                                     not_diffusive=sum(p["not_diffusive"] for p in sel),
                                     Delta=delta, Delta_error=delta_err, D_bias=b, D_bias_error=sb,
                                     within=("reference" if not bias and stepper == "heun" else
                                             int(abs(b) < 2 * sb) if bias else ""),
                                     Delta_shift=shift, Delta_shift_error=shift_err,
                                     Delta_within=int(abs(shift) < 2 * shift_err) if bias else ""))
    with open(os.path.join(results, "barriers.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(barriers[0]))
        w.writeheader()
        w.writerows(barriers)
    cpu = sum(r["cpu_seconds"] for r in rows)
    with open(os.path.join(results, "table.md"), "w") as fh:
        fh.write(f"{len(rows)} runs, CPU {cpu / 3600:.2f} h\n\n")
        fh.write("| phi | stepper | dt | T points | D not diffusive | Delta | Delta - Delta_ref | "
                 "Delta within 2 sigma | D bias vs heun (smallest dt) | D within 2 sigma |\n")
        fh.write("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n")
        for b in barriers:
            shift = ("" if b["Delta_within"] == "" else
                     f"{b['Delta_shift']:+.3f} +- {b['Delta_shift_error']:.3f}")
            fh.write(f"| {b['phi']:g} | {b['stepper']} | {b['dt']:g} | {b['temperatures']} | "
                     f"{b['not_diffusive']} | {b['Delta']:.3f} +- {b['Delta_error']:.3f} | "
                     f"{shift} | {b['Delta_within']} | "
                     f"{b['D_bias']:+.4f} +- {b['D_bias_error']:.4f} | {b['within']} |\n")
        fh.write("\nLargest dt from which on each stepper's D bias stays within 2 sigma:\n\n")
        for phi in sorted({b["phi"] for b in barriers}):
            for stepper in sorted({b["stepper"] for b in barriers if b["phi"] == phi}):
                bs = sorted([b for b in barriers if b["phi"] == phi and b["stepper"] == stepper],
                            key=lambda b: b["dt"])
                ok = None
                for b in bs:
                    if b["within"] in (1, "reference"):
                        ok = b["dt"]
                    else:
                        break
                if all(b["within"] == "" for b in bs):
                    verdict = "no reference (heun at the smallest dt) yet"
                else:
                    verdict = ("dt <= %g" % ok) if ok else "none of the dt measured"
                fh.write(f"- phi {phi:g}, {stepper}: {verdict}\n")
        write_cost_and_temperature(fh, rows, points)
    plots(results, points, barriers)
    return points, barriers, cpu


def write_cost_and_temperature(fh, rows, points):
    """CPU per stepper and dt, and the range over T* of T / T_ref - 1 (same reference as D)."""
    fh.write("\nCPU per stepper and dt (mean CPU seconds a run, and the total), and T / T_ref - 1 "
             "over T* (T_ref: heun at the smallest dt):\n\n")
    fh.write("| phi | stepper | dt | CPU s a run | CPU h in all | T bias min | T bias max |\n")
    fh.write("| --- | --- | --- | --- | --- | --- | --- |\n")
    for phi in sorted({p["phi"] for p in points}):
        ref = {tt: p["T"] for tt, p in reference([p for p in points if p["phi"] == phi]).items()}
        for stepper in sorted({p["stepper"] for p in points if p["phi"] == phi}):
            for dt in sorted({p["dt"] for p in points if p["phi"] == phi and p["stepper"] == stepper}):
                c = [r["cpu_seconds"] for r in rows
                     if r["phi"] == phi and r["stepper"] == stepper and r["dt"] == dt]
                tb = [p["T"] / ref[p["T_target"]] - 1 for p in points
                      if p["phi"] == phi and p["stepper"] == stepper and p["dt"] == dt
                      and p["T_target"] in ref]
                lo, hi = (f"{min(tb):+.4f}", f"{max(tb):+.4f}") if tb else ("", "")
                fh.write(f"| {phi:g} | {stepper} | {dt:g} | {np.mean(c):.0f} | {sum(c) / 3600:.3f} | "
                         f"{lo} | {hi} |\n")
    fh.write("\nCPU h per stepper in all: " + ", ".join(
        f"{st} {sum(r['cpu_seconds'] for r in rows if r['stepper'] == st) / 3600:.2f}"
        for st in sorted({r["stepper"] for r in rows})) + "\n")


def plots(results, points, barriers):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    phis = sorted({p["phi"] for p in points})
    fig, axes = plt.subplots(1, len(phis), figsize=(6 * len(phis), 4.5), squeeze=False)
    for ax, phi in zip(axes[0], phis):
        for stepper in sorted({p["stepper"] for p in points}):
            for dt in sorted({p["dt"] for p in points if p["stepper"] == stepper}):
                sel = [p for p in points if p["phi"] == phi and p["stepper"] == stepper
                       and p["dt"] == dt and np.isfinite(p["D"])]
                if not sel:
                    continue
                x = [1 / p["T"] for p in sel]
                y = [np.log(p["D"] / np.sqrt(p["T"])) for p in sel]
                ax.errorbar(x, y, yerr=[p["D_error"] / p["D"] for p in sel], marker="o", ms=3,
                            capsize=2, label=f"{stepper} dt {dt:g}")
        ax.set_xlabel("1 / T")
        ax.set_ylabel("ln(D / sqrt(T))")
        ax.set_title(f"phi = {phi:g}")
        ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(results, "arrhenius.png"), dpi=110)
    plt.close(fig)
    fig, axes = plt.subplots(1, len(phis), figsize=(6 * len(phis), 4.5), squeeze=False)
    for ax, phi in zip(axes[0], phis):
        for stepper in sorted({b["stepper"] for b in barriers}):
            sel = [b for b in barriers if b["phi"] == phi and b["stepper"] == stepper
                   and np.isfinite(b["D_bias"])]
            if sel:
                ax.errorbar([b["dt"] for b in sel], [b["D_bias"] for b in sel],
                            yerr=[2 * b["D_bias_error"] for b in sel], marker="o", capsize=3,
                            label=stepper)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xscale("log")
        ax.set_xlabel("dt")
        ax.set_ylabel("D / D_ref - 1 (bars: 2 sigma)")
        ax.set_title(f"phi = {phi:g}, reference heun at the smallest dt")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(results, "bias.png"), dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--results", default=os.path.join(HERE, "results"))
    a = ap.parse_args()
    points, barriers, cpu = analyse(a.results)
    print(open(os.path.join(a.results, "table.md")).read())


if __name__ == "__main__":
    main()
