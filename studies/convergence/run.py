#!/usr/bin/python3
"""Work-precision diagrams (README "Convergence study").

  /usr/bin/python3 studies/convergence/run.py [--part two-disk|langevin|packing]... [--quick]
                                              [--out DIR]

Writes DIR/*.csv and DIR/*.png (default DIR: studies/convergence/results). --quick is the
reduced version the test suite runs (tests/cli_study_convergence.sh). Needs build/granudiff
(or $GRANUDIFF) and Debian's python3-numpy, -scipy, -matplotlib, -h5py.
"""
import argparse
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(HERE))
import plot  # noqa: E402

PARTS = ["two-disk", "langevin", "packing"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--part", action="append", choices=PARTS)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    parts = a.part or PARTS
    with tempfile.TemporaryDirectory() as scratch:
        if "two-disk" in parts:
            import two_disk
            rows, refs = two_disk.study(a.out, scratch, a.quick)
            ok = [r for r in rows if not r["unstable"]]
            for case, r in refs.items():
                print(f"two-disk {case}: reference e = {r['e']:.6f}, w0 = {r['w0']:.6f}, "
                      f"w1 = {r['w1']:.6f}, t_c = {r['tc']:.7f}"
                      + (f" (closed form {r['tc_closed']:.7f})" if "tc_closed" in r else ""))
                errors = [("err_e", "|e - e_ref|"), ("err_tc", "|t_c / t_c,ref - 1|")]
                if case in ("sliding", "sticking"):
                    errors.insert(1, ("err_w", "max |w - w_ref|"))
                plot.work_precision([x for x in ok if x["case"] == case], errors,
                                    os.path.join(a.out, f"two_disk_{case}.png"),
                                    f"two-disk collision, {case} (v0 = 2, Kn = 2e5)")
        if "langevin" in parts:
            import langevin
            rows = langevin.study(a.out, scratch, a.quick)
            for noise in ["uniform", "gaussian"]:
                sel = [r for r in rows if r["noise"] == noise]
                plot.work_precision(sel, [("err_T", "|T / T_exact - 1|")] +
                                    [(f"err_d2_{k}", f"|<d^2>(t={t:g}) / exact - 1|")
                                     for k, t in enumerate(langevin.LAGS)],
                                    os.path.join(a.out, f"langevin_{noise}.png"),
                                    f"free Langevin disks, {noise} noise (gamma = 1, T = 1.5)",
                                    errbars={"err_T": "err_T_sigma", **{f"err_d2_{k}": f"err_d2_{k}_sigma"
                                                                        for k in range(3)}})
        if "packing" in parts:
            import packing
            rows, p = packing.study(a.out, scratch, a.quick)
            for phi in p["phis"]:
                sel = [r for r in rows if r["phi"] == phi]
                keys = packing.KEYS
                names = {"temperature": "T", "pressure": "P", "contact_number": "z"}
                names.update({f"d2_{k}": f"<d^2>(t={t:g})" for k, t in enumerate(packing.LAGS)})
                plot.work_precision(sel, [(f"err_{k}", f"|{names[k]} / ref - 1|") for k in keys],
                                    os.path.join(a.out, f"packing_phi{phi}.png"),
                                    f"agitated packing N = {p['n']}, phi = {phi} "
                                    f"(reference heun dt = {p['ref_dt']:g})",
                                    errbars={f"err_{k}": f"err_{k}_sigma" for k in keys})
    print("wrote", a.out)


if __name__ == "__main__":
    main()
