"""Work-precision figures: error against production wall time and against force evaluations,
log-log, one curve per stepper (label), points labelled by dt or tolerance."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def point_label(row):
    return f"tol {float(row['rtol']):.0e}" if row.get("rtol") not in ("", None) else f"{row['dt']:.2g}"


def work_precision(rows, errors, path, title, errbars=None):
    """rows: dicts with label, dt, rtol, force_evaluations, production_seconds and the error
    keys; errors: [(key, axis title)]; errbars: {key: key of its standard error}."""
    labels = list(dict.fromkeys(r["label"] for r in rows))
    fig, axes = plt.subplots(2, len(errors), figsize=(5 * len(errors), 8.5), squeeze=False)
    for col, (key, name) in enumerate(errors):
        for row_i, (xkey, xname) in enumerate([("production_seconds", "production wall time [s]"),
                                                ("force_evaluations", "force evaluations")]):
            ax = axes[row_i][col]
            for lab in labels:
                pts = [r for r in rows if r["label"] == lab and np.isfinite(r.get(key, np.nan))
                       and r.get(key, 0) > 0]
                if not pts:
                    continue
                x = np.array([p[xkey] for p in pts])
                y = np.array([p[key] for p in pts])
                if errbars and key in errbars:
                    ax.errorbar(x, y, yerr=[p[errbars[key]] for p in pts], marker="o", ms=3,
                                label=lab, capsize=2)
                else:
                    ax.plot(x, y, "o-", ms=3, label=lab)
                for p, xx, yy in zip(pts, x, y):
                    ax.annotate(point_label(p), (xx, yy), fontsize=6, alpha=0.7)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel(xname)
            ax.set_ylabel(name)
            ax.grid(True, which="both", alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
