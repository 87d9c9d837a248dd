#!/usr/bin/env bash
# The convergence study's reduced version (studies/convergence/run.py --quick: two-disk
# collisions with verlet and heun at dt = t_c/16, /64, /256; free Langevin disks with verlet and
# baoab at dt = 0.5, 0.25) and its references:
#   - the study's own reference ODE (DOP853, rtol 1e-12) against the closed forms: elastic head-on
#     t_c = 2.943275 delta_max / v0 within 1e-7 relative and e = 1 within 1e-9; damped e = 0.917565
#     (gamma_n = 5, v0 = 2; the independent value quoted in issue 10) within 1e-6;
#   - damped collisions are first order (README "Steppers"): the error of e over the two smallest
#     steps falls with an order in [0.7, 1.4] for both steppers, below 5e-4 at dt = t_c/256;
#   - elastic head-on contact durations converge at order >= 1.6 (gap interpolation is second
#     order), e within 2e-5 at dt = t_c/256; sticking impact spins within 5e-4 of the reference;
#   - free Langevin disks: verlet's T equals its exact discrete value Gamma dt / (2 m (1 -
#     exp(-2 gamma dt))) and baoab's the continuum Gamma / (4 m gamma) = 1.5, each within 3 block
#     errors, and verlet's continuum error at dt = 0.5 exceeds 10 of them.
source "$(dirname "$0")/harness.sh" cli_study_convergence "$@"
py=/usr/bin/python3
GRANUDIFF=$bin "$py" "$src/studies/convergence/run.py" --quick --part two-disk --part langevin \
  --out "$tmp" > "$tmp/log" 2>&1 || { cat "$tmp/log"; fail "run.py --quick exited $?"; exit 1; }
for png in two_disk_elastic two_disk_damped two_disk_sliding two_disk_sticking langevin_uniform \
           langevin_gaussian; do
  [[ -s $tmp/$png.png ]] || fail "$png.png not written"
done
"$py" - "$tmp" "$src" <<'PY' || fail "assertions on the quick study"
import csv, math, sys
sys.path.insert(0, sys.argv[2] + "/studies/convergence")
import two_disk
out = sys.argv[1]
sys.path.insert(0, sys.argv[2] + "/tests")
from study_checks import check, finish
el, dm = two_disk.reference("elastic"), two_disk.reference("damped")
check(abs(el["tc"] / el["tc_closed"] - 1) < 1e-7, f"reference elastic t_c {el['tc']:.9g} vs closed form {el['tc_closed']:.9g}")
check(abs(el["e"] - 1) < 1e-9, f"reference elastic e {el['e']:.12g}")
check(abs(dm["e"] - 0.917565) < 1e-6, f"reference damped e {dm['e']:.7f} vs 0.917565")
rows = [r for r in csv.DictReader(open(out + "/two_disk.csv")) if r["unstable"] == "0"]
def series(case, label, key):
    s = sorted(((float(r["dt"]), float(r[key])) for r in rows if r["case"] == case and r["label"] == label))
    return s
def order(s):  # over the two smallest steps
    (h0, e0), (h1, e1) = s[0], s[1]
    return math.log(e1 / e0) / math.log(h1 / h0)
for label in ["verlet", "heun"]:
    s = series("damped", label, "err_e")
    check(0.7 <= order(s) <= 1.4 and s[0][1] < 5e-4, f"{label} damped e: order {order(s):.2f}, error {s[0][1]:.2e}")
    s = series("elastic", label, "err_tc")
    check(order(s) >= 1.6, f"{label} elastic t_c order {order(s):.2f}")
    s = series("elastic", label, "err_e")
    check(s[0][1] < 2e-5, f"{label} elastic e error {s[0][1]:.2e}")
    s = series("sticking", label, "err_w")
    check(s[0][1] < 5e-4, f"{label} sticking spin error {s[0][1]:.2e}")
lg = list(csv.DictReader(open(out + "/langevin.csv")))
for r in lg:
    dt, t, e = float(r["dt"]), float(r["T"]), float(r["T_error"])
    if r["stepper"] == "verlet":
        exact = 6.0 * dt / (2 * (1 - math.exp(-2 * dt)))
        check(abs(t - exact) < 3 * e, f"verlet {r['noise']} dt {dt}: T {t:.4f} vs discrete {exact:.4f} +- {e:.4f}")
        if dt == 0.5:
            check(abs(t - 1.5) > 10 * e, f"verlet {r['noise']} dt 0.5 continuum error {t - 1.5:.3f} resolved")
    if r["stepper"] == "baoab":
        check(abs(t - 1.5) < 3 * e, f"baoab {r['noise']} dt {dt}: T {t:.4f} vs 1.5 +- {e:.4f}")
finish()
PY
exit $((failures > 0))
