#!/usr/bin/python3
"""Figures of one granudiff run file: studies/plots/run.py RUN.h5 [--out DIR]

Run with /usr/bin/python3 (Debian's python3-matplotlib, python3-h5py, python3-numpy; scripts/setup
installs them). Reads the file through the granudiff package (python/granudiff, granudiff.open).
Writes PNGs into DIR (default: RUN's directory, figures/):
  msd.png        <d^2>(t), <d^4>(t) on log axes with the fitted power laws and D (/displacement)
  alpha2.png     the non-Gaussian parameter alpha_2(t) (/displacement)
  pdf.png        P(d_x, t) on a log scale with the Gaussian of the same variance, per lag (/pdf)
  pdf_xy.png     P(d_x, t) and P(d_y, t) superimposed (/pdf)
  traces.png     the squared displacements of the traced disks (/traces)
  fields.png     the displacement fields, arrows, small and large disks marked (/fields)
  packing.png    the final packing, disks to scale coloured by species (/final)
A figure whose group or attributes are missing is skipped with a message (exit status 0); a
file that is not a run file is an error. Each plot_* function takes a granudiff.Run and returns
its Figure (None when skipped), for the tests of what a figure shows (python/tests/test_plots.py).
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
# The package of this source tree, or of the prefix this script is installed in
# (PREFIX/share/granudiff/plots/run.py beside PREFIX/lib/python3/dist-packages/granudiff).
for _place in (os.path.join(HERE, "..", "..", "python"),
               os.path.join(HERE, "..", "..", "..", "lib", "python%d.%d" % sys.version_info[:2],
                            "dist-packages")):
    if os.path.isdir(os.path.join(_place, "granudiff")):
        sys.path.insert(0, os.path.normpath(_place))
        break

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    import granudiff
except ImportError as e:  # pragma: no cover
    sys.exit(
        "run.py: error: %s; run with /usr/bin/python3 (Debian python3-matplotlib, python3-h5py, "
        "python3-numpy: scripts/setup installs them)" % e
    )

SPECIES_COLOURS = ("tab:blue", "tab:orange")  # small, large


def skip(figure, why):
    print("run.py: skipping %s: %s" % (figure, why))


def save(fig, out, name):
    path = os.path.join(out, name)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    print("run.py: wrote %s" % path)
    return fig


def attrs(group, names):
    missing = [n for n in names if n not in group.attrs]
    if missing:
        return None, missing
    return {n: group.attrs[n] for n in names}, []


def plot_msd(run, out):
    g = run.displacement
    if g is None:
        return skip("msd.png", "no /displacement in the file")
    for d in ("lag_time", "d2", "d4"):
        if d not in g:
            return skip("msd.png", "no /displacement/%s" % d)
    t, d2, d4 = g["lag_time"], g["d2"], g["d4"]
    keep = (t > 0) & (d2 > 0)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    if "d2_error" in g:
        ax.errorbar(t[keep], d2[keep], yerr=g["d2_error"][keep], fmt="o", ms=3,
                    label=r"$\langle d^2 \rangle$")
    else:
        ax.plot(t[keep], d2[keep], "o", ms=3, label=r"$\langle d^2 \rangle$")
    ax.plot(t[keep], d4[keep], "s", ms=3, label=r"$\langle d^4 \rangle$")
    a, missing = attrs(g, ("D_window", "D_fit_range"))
    if a is not None:
        lo, hi = np.asarray(a["D_fit_range"], float)[:2]
        tt = np.geomspace(lo, hi, 50)
        err = " +- %.3g" % g.attrs["D_window_error"] if "D_window_error" in g.attrs else ""
        # The fit is <d^2> = 4 D t + c over the range; c (not stored) is taken here as the mean
        # offset of the data from 4 D t over the same range, so the line sits on the points.
        inside = keep & (t >= lo) & (t <= hi)
        D = a["D_window"]
        c = float(np.mean(d2[inside] - 4 * D * t[inside])) if inside.any() else 0.0
        ax.plot(tt, 4 * D * tt + c, "k-", label=r"$4 D t + c$, D = %.4g%s" % (D, err))
        # The window itself, marked when it is not diffusive (README "The D fit").
        flagged = int(g.attrs.get("not_diffusive", 0)) == 1
        slope = float(g.attrs.get("slope", np.nan))
        ax.axvspan(lo, hi, color="red" if flagged else "grey", alpha=0.12,
                   label=("fit window NOT diffusive (log slope %.2f)" % slope) if flagged
                   else "fit window (log slope %.2f)" % slope)
    else:
        print("run.py: msd.png without the D line: missing attributes %s" % ", ".join(missing))
    # The crossover form (README "The D fit"), where it was fitted.
    a, missing = attrs(g, ("D_crossover", "t_x", "eta", "beta", "crossover_fit_range"))
    if a is not None and np.isfinite(a["D_crossover"]):
        lo, hi = np.asarray(a["crossover_fit_range"], float)[:2]
        tt = np.geomspace(lo, hi, 100)
        D, tx, eta, beta = (float(a[k]) for k in ("D_crossover", "t_x", "eta", "beta"))
        ax.plot(tt, 4 * D * tt * (1 + (tx / tt) ** beta) ** ((1 - eta) / beta), "g-",
                label=r"crossover form, D = %.4g, $t_x$ = %.3g" % (D, tx))
    a, missing = attrs(g, ("A", "eta2", "eta2_fit_range"))
    if a is not None:
        lo, hi = np.asarray(a["eta2_fit_range"], float)[:2]
        tt = np.geomspace(lo, hi, 50)
        ax.plot(tt, a["A"] * tt ** a["eta2"], "r--",
                label=r"$A t^{\eta_2}$, $\eta_2$ = %.3g" % a["eta2"])
    else:
        print("run.py: msd.png without the eta2 line: missing attributes %s" % ", ".join(missing))
    if "t_cross" in g.attrs and np.isfinite(g.attrs["t_cross"]):
        ax.axvline(float(g.attrs["t_cross"]), color="grey", ls=":", label=r"$t_\times$")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("lag t")
    ax.set_ylabel("moments of the displacement")
    ax.legend(fontsize=8)
    return save(fig, out, "msd.png")


def plot_alpha2(run, out):
    g = run.displacement
    if g is None or "alpha2" not in g:
        return skip("alpha2.png", "no /displacement/alpha2 in the file")
    t, a2 = g["lag_time"], g["alpha2"]
    keep = t > 0
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(t[keep], a2[keep], "o-", ms=3)
    ax.axhline(0, color="grey", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("lag t")
    ax.set_ylabel(r"$\alpha_2(t)$")
    return save(fig, out, "alpha2.png")


def pdf_lags(run):
    g = run.pdf
    if g is None:
        return None
    for d in ("lag_time", "bin_edges", "x", "y"):
        if d not in g:
            return None
    return g


def plot_pdf(run, out):
    g = pdf_lags(run)
    if g is None:
        return skip("pdf.png", "no /pdf (or an incomplete one) in the file")
    t, edges, px = g["lag_time"], g["bin_edges"], g["x"]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(t), 1)))
    umax = 1.0
    for k in range(len(t)):
        c = 0.5 * (edges[k, 1:] + edges[k, :-1])
        w = np.diff(edges[k])
        if np.sum(px[k] * w) <= 0:
            continue
        var = np.sum(px[k] * w * c ** 2) / np.sum(px[k] * w)
        s = max(np.sqrt(var), 1e-300)
        keep = px[k] > 0
        umax = max(umax, float(np.max(np.abs(c[keep] / s))))
        ax.plot(c[keep] / s, px[k][keep] * s, "o", ms=2.5, color=colours[k],
                label="t = %.3g" % t[k])
        u = np.linspace(c[0] / s, c[-1] / s, 400)
        ax.plot(u, np.exp(-u ** 2 / 2) / np.sqrt(2 * np.pi), "-", lw=0.6, color=colours[k])
    ax.set_yscale("log")
    ax.set_ylim(1e-6, 1)
    ax.set_xlim(-1.15 * umax, 1.15 * umax)
    ax.set_xlabel(r"$d_x / \sigma$ (relative to the centre of mass)")
    ax.set_ylabel(r"$\sigma\, P(d_x, t)$; lines: Gaussian of the same variance")
    ax.legend(fontsize=7, ncol=2)
    return save(fig, out, "pdf.png")


def plot_pdf_xy(run, out):
    g = pdf_lags(run)
    if g is None:
        return skip("pdf_xy.png", "no /pdf (or an incomplete one) in the file")
    t, edges, px, py = g["lag_time"], g["bin_edges"], g["x"], g["y"]
    iso = g["isotropy"] if "isotropy" in g else np.full(len(t), np.nan)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    colours = plt.cm.plasma(np.linspace(0, 0.9, max(len(t), 1)))
    for k in range(len(t)):
        c = 0.5 * (edges[k, 1:] + edges[k, :-1])
        ax.plot(c[px[k] > 0], px[k][px[k] > 0], "-", lw=1, color=colours[k],
                label="t = %.3g (isotropy %.2g)" % (t[k], iso[k]))
        ax.plot(c[py[k] > 0], py[k][py[k] > 0], "--", lw=1, color=colours[k])
    # A linear d axis: the tails are what the figure shows (a symlog axis crowded its tick
    # labels around 0).
    ax.set_yscale("log")
    ax.set_xlabel(r"$d$ (solid: $d_x$, dashed: $d_y$)")
    ax.set_ylabel("P(d, t)")
    ax.legend(fontsize=6)
    return save(fig, out, "pdf_xy.png")


def plot_traces(run, out):
    g = run.traces
    if g is None or "d2" not in g or "time" not in g:
        return skip("traces.png", "no /traces in the file")
    t, d2 = g["time"], g["d2"]
    if len(t) < 2:
        return skip("traces.png", "fewer than two samples")
    t = t - t[0]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for k in range(d2.shape[1]):
        ax.plot(t[1:], d2[1:, k], lw=0.6)
    ax.plot(t[1:], d2[1:].mean(axis=1), "k-", lw=2, label="mean of the %d traces" % d2.shape[1])
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$t - t_0$")
    ax.set_ylabel(r"$|r_i(t) - r_i(t_0)|^2$ (relative to the centre of mass)")
    ax.legend(fontsize=8)
    return save(fig, out, "traces.png")


def box_of(run):
    """The run's box: /final box (None without /final)."""
    return run.box


def plot_fields(run, out):
    g = run.fields
    if g is None:
        return skip("fields.png", "no /fields in the file")
    names = sorted(k for k in g.keys() if k.startswith("interval_") and isinstance(g[k], dict))
    if not names:
        return skip("fields.png", "no field in /fields")
    box = box_of(run)
    fig, axes = plt.subplots(1, len(names), figsize=(5 * len(names), 6), squeeze=False)
    for ax, name in zip(axes[0], names):
        s = g[name]
        p, d, sp = s["position"], s["displacement"], s["species"]
        for species, label in ((0, "small"), (1, "large")):
            m = sp == species
            ax.quiver(p[m, 0], p[m, 1], d[m, 0], d[m, 1], angles="xy", scale_units="xy",
                      scale=1, width=0.002, color=SPECIES_COLOURS[species], label=label)
        if box is not None:
            ax.set_xlim(0, box[0])
            ax.set_ylim(0, box[1])
        ax.set_aspect("equal")
        ax.set_title("%s: %d steps, t = %.4g" % (name, s.attrs.get("interval_steps", -1),
                                                 s.attrs.get("interval_time", np.nan)), fontsize=9)
        ax.legend(fontsize=7, loc="upper right")
    return save(fig, out, "fields.png")


def plot_packing(run, out):
    g = run.final
    if g is None:
        return skip("packing.png", "no /final in the file")
    box = box_of(run)
    if box is None:
        return skip("packing.png", "no /final box attribute")
    p, r = g["position"], g["radius"]
    n = len(r)
    p = np.mod(p, box)
    fig, ax = plt.subplots(figsize=(5, 5 * box[1] / box[0]))
    for species in (0, 1):
        idx = range(0, n // 2) if species == 0 else range(n // 2, n)
        circles = []
        for i in idx:
            for sx in (-1, 0, 1):  # periodic images near the edges
                for sy in (-1, 0, 1):
                    x, y = p[i, 0] + sx * box[0], p[i, 1] + sy * box[1]
                    if -r[i] < x < box[0] + r[i] and -r[i] < y < box[1] + r[i]:
                        circles.append(Circle((x, y), r[i]))
        ax.add_collection(PatchCollection(circles, facecolor=SPECIES_COLOURS[species],
                                          edgecolor="k", linewidth=0.3))
    ax.set_xlim(0, box[0])
    ax.set_ylim(0, box[1])
    ax.set_aspect("equal")
    ax.set_title("final packing: %d disks (blue small, orange large)" % n, fontsize=9)
    return save(fig, out, "packing.png")


def draw(run, out=None):
    """Every figure of the run file `run` into `out` (default: RUN's directory/figures); returns
    the directory. SystemExit with a message for a file that is not a run file. Also called by
    the Python package (granudiff.plot)."""
    out = out or os.path.join(os.path.dirname(os.path.abspath(run)), "figures")
    os.makedirs(out, exist_ok=True)
    try:
        r = granudiff.open(run)
    except (OSError, ValueError) as e:  # absent, not HDF5, or not a run file (attribute kind)
        sys.exit("run.py: error: %s" % e)
    for plot in PLOTS:
        plot(r, out)
    return out


PLOTS = (plot_msd, plot_alpha2, plot_pdf, plot_pdf_xy, plot_traces, plot_fields, plot_packing)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", help="granudiff run file (HDF5)")
    ap.add_argument("--out", help="directory for the PNGs (default: RUN's directory/figures)")
    args = ap.parse_args()
    draw(args.run, args.out)


if __name__ == "__main__":
    main()
