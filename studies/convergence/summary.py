#!/usr/bin/python3
"""The README's tables of the convergence study, from the CSVs of run.py.

  /usr/bin/python3 studies/convergence/summary.py [--results DIR]

two-disk: per case and stepper, the fewest force evaluations (per collision run) whose error of e
is below 1e-3, 1e-4, 1e-6 and stays below at every smaller dt or tolerance ("-": not reached over dt = t_c/8 .. t_c/1024 or the tolerances);
langevin: relative errors of T and <d^2> with their statistical errors; packing: relative
differences from the reference, with "*" where they exceed 2 statistical errors.
"""
import argparse
import csv
import os
from collections import defaultdict

HERE = os.path.dirname(os.path.abspath(__file__))


def two_disk(path):
    rows = [r for r in csv.DictReader(open(path)) if r["unstable"] == "0"]
    print("| case | stepper | e error < 1e-3 | < 1e-4 | < 1e-6 | spin error at dt = t_c/32 |")
    print("| --- | --- | --- | --- | --- | --- |")
    groups = defaultdict(list)
    for r in rows:
        groups[(r["case"], r["label"])].append(r)
    for (case, label), rs in groups.items():
        cells = []
        for thr in [1e-3, 1e-4, 1e-6]:
            # the cheapest run from which on every costlier one is below thr (errors of the
            # first-order steppers oscillate with where in a step the contact begins)
            rs_sorted = sorted(rs, key=lambda r: float(r["force_evaluations"]))
            ok = None
            for r in reversed(rs_sorted):
                if float(r["err_e"]) >= thr:
                    break
                ok = float(r["force_evaluations"])
            cells.append(f"{ok:.0f}" if ok else "-")
        at32 = [r for r in rs if r["rtol"] == "" and abs(float(r["dt"]) - 0.0161 / 32) < 1e-9]
        spin = f"{float(at32[0]['err_w']):.1e}" if at32 and case in ("sliding", "sticking") else ""
        print(f"| {case} | {label} | " + " | ".join(cells) + f" | {spin} |")


def langevin(path):
    rows = list(csv.DictReader(open(path)))
    print("| noise | stepper | dt | T / T_exact - 1 | <d^2>(1) / exact - 1 | <d^2>(5) / exact - 1 |")
    print("| --- | --- | --- | --- | --- | --- |")
    for r in rows:
        def cell(k):
            return f"{float(r['bias_' + k] if 'bias_' + k in r else r['err_' + k]):.4f} +- {float(r['err_' + k + '_sigma']):.4f}"
        t = (float(r["T"]) - float(r["T_exact"])) / float(r["T_exact"])
        d0 = float(r["d2_0"]) / float(r["d2_0_exact"]) - 1
        d2 = float(r["d2_2"]) / float(r["d2_2_exact"]) - 1
        print(f"| {r['noise']} | {r['label']} | {float(r['dt']):g} | {t:+.4f} +- {float(r['err_T_sigma']):.4f} | "
              f"{d0:+.4f} +- {float(r['err_d2_0_sigma']):.4f} | {d2:+.4f} +- {float(r['err_d2_2_sigma']):.4f} |")


def packing(path):
    rows = list(csv.DictReader(open(path)))
    keys = ["temperature", "pressure", "contact_number", "d2_0", "d2_1", "d2_2"]
    print("| phi | stepper | dt | force evaluations | " + " | ".join(keys) + " |")
    print("| --- | --- | --- | --- | " + " | ".join("---" for _ in keys) + " |")
    for r in rows:
        cells = [f"{float(r['bias_' + k]):+.4f} +- {float(r['err_' + k + '_sigma']):.4f}"
                 + ("*" if r["significant_" + k] == "1" else "") for k in keys]
        print(f"| {r['phi']} | {r['label']} | {float(r['dt']):g} | {float(r['force_evaluations']):.0f} | "
              + " | ".join(cells) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--results", default=os.path.join(HERE, "results"))
    a = ap.parse_args()
    for name, fn in [("two_disk.csv", two_disk), ("langevin.csv", langevin), ("packing.csv", packing)]:
        p = os.path.join(a.results, name)
        if os.path.exists(p):
            print(f"\n{name}:\n")
            fn(p)


if __name__ == "__main__":
    main()
