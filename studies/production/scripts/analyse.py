#!/usr/bin/python3
"""The sweep's first analysis: analyse.py RUNS.tsv D_TABLE.tsv FIGURE.png ROW.tsv...

RUNS.tsv: every run's row (row.py), sorted by phi, T, seed. D_TABLE.tsv: one line per state
point (phi, T), seeds combined (ensemble.combine): the number of seeds, the mean measured T,
D with its error from the seeds' spread (D_error) and from the runs' block errors
(D_error_blocks), and how many of the seeds' fit windows were diffusive. FIGURE.png: D against
1/T for each phi (log scale; the seed's D ~ sqrt(T) exp(-Delta / T), README "Sensitivity study"),
open markers where a seed's window was not diffusive.
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ensemble  # noqa: E402

TABLE_FIELDS = ["phi", "T", "seeds", "T_measured", "D", "D_error", "D_error_blocks", "diffusive"]


def read_rows(paths):
    rows = []
    for path in paths:
        with open(path, newline="") as fh:
            rows += list(csv.DictReader(fh, delimiter="\t"))
    rows.sort(key=lambda r: (float(r["phi"]), float(r["T"]), int(r["seed"])))
    return rows


def write_tsv(path, fields, rows):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields, delimiter="\t", lineterminator="\n")
        w.writeheader()
        w.writerows(rows)


def state_points(rows):
    points = {}
    for r in rows:
        points.setdefault((float(r["phi"]), float(r["T"])), []).append(r)
    table = []
    for (phi, temperature), runs in sorted(points.items()):
        D, spread, own = ensemble.combine([float(r["D"]) for r in runs],
                                          [float(r["D_error"]) for r in runs])
        t_measured = ensemble.combine([float(r["T_measured"]) for r in runs],
                                      [float(r["T_error"]) for r in runs])[0]
        table.append(dict(phi=f"{phi:g}", T=f"{temperature:g}", seeds=len(runs),
                          T_measured=repr(t_measured), D=repr(D), D_error=repr(spread),
                          D_error_blocks=repr(own),
                          diffusive=f"{sum(int(r['diffusive']) for r in runs)}/{len(runs)}"))
    return table


def figure(table, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 4))
    for phi in sorted({float(t["phi"]) for t in table}):
        pts = [t for t in table if float(t["phi"]) == phi]
        x = [1 / float(t["T"]) for t in pts]
        y = [float(t["D"]) for t in pts]
        err = [float(t["D_error"]) if float(t["D_error"]) == float(t["D_error"]) else 0 for t in pts]
        line = ax.errorbar(x, y, yerr=err, marker="o", capsize=2, label=f"phi = {phi:g}")
        partly = [int(t["diffusive"].split("/")[0]) < int(t["seeds"]) for t in pts]
        ax.plot([xi for xi, o in zip(x, partly) if o], [yi for yi, o in zip(y, partly) if o], "o",
                mfc="white", color=line[0].get_color(), zorder=3)
    ax.set_yscale("log")
    ax.set_xlabel("1 / T")
    ax.set_ylabel("D (seeds combined)")
    ax.set_title("D(phi, T); open: a seed not diffusive in its fit window", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    runs_out, table_out, figure_out, *row_files = sys.argv[1:]
    rows = read_rows(row_files)
    write_tsv(runs_out, list(rows[0].keys()), rows)
    table = state_points(rows)
    write_tsv(table_out, TABLE_FIELDS, table)
    figure(table, figure_out)


if __name__ == "__main__":
    main()
