#!/usr/bin/env bash
# The sensitivity study's reduced version (studies/sensitivity/run.py --plan quick: free Langevin
# disks, N = 200, T* = 1.16, 1.5, 2.08, verlet and heun at dt = 0.2 and 0.05, two seeds) and
# what it must get right:
#   - bookkeeping: a run stopped after 5 jobs and restarted finishes the job list with every job
#     exactly once; a third start finds nothing left and appends nothing; the whole list run
#     again with --workers 2 gives the same rows (all but the timings), in another order;
#   - physics: free disks have D = T / (m gamma) (Einstein; heun's D is exact, README "Steppers"):
#     heun's D at every T within 3 sigma of its measured T; the Arrhenius fit of ln(D / sqrt(T))
#     against 1/T (the seed's Eq. dxib) then must give the free-gas barrier, the same fit applied
#     to ln(sqrt(T)), within 3 sigma; verlet's D bias at dt = 0.2 (about gamma dt, README) is
#     resolved (beyond 2 sigma) and heun's is not; verlet's D bias is a factor the same at every T
#     (a linear SDE), which the fit must not turn into a barrier: verlet's Delta within 3 sigma of
#     the free-gas value at verlet's own measured T (its T is biased too, which moves that value,
#     so the shift Delta - Delta_ref itself is resolved and is not what is checked).
source "$(dirname "$0")/harness.sh" cli_study_sensitivity "$@"
py=/usr/bin/python3
drv=$src/studies/sensitivity/run.py
GRANUDIFF=$bin "$py" "$drv" --plan quick --results "$tmp" --max-jobs 5 > "$tmp/log1" 2>&1 || fail "first start"
[[ $(($(wc -l < "$tmp/runs.csv") - 1)) == 5 ]] || fail "5 jobs expected after --max-jobs 5"
GRANUDIFF=$bin "$py" "$drv" --plan quick --results "$tmp" > "$tmp/log2" 2>&1 || fail "second start"
grep -q "^5 runs done, 19 left" "$tmp/log2" || fail "second start did not skip the 5 done: $(head -1 "$tmp/log2")"
GRANUDIFF=$bin "$py" "$drv" --plan quick --results "$tmp" > "$tmp/log3" 2>&1 || fail "third start"
grep -q "^24 runs done, 0 left" "$tmp/log3" || fail "third start: $(head -1 "$tmp/log3")"
mkdir "$tmp/two"
GRANUDIFF=$bin "$py" "$drv" --plan quick --results "$tmp/two" --workers 2 > "$tmp/log4" 2>&1 || fail "--workers 2"
"$py" "$src/studies/sensitivity/analyse.py" --results "$tmp" > "$tmp/table" || fail "analyse.py"
for f in arrhenius.png bias.png table.md barriers.csv state_points.csv; do
  [[ -s $tmp/$f ]] || fail "$f not written"
done
"$py" - "$tmp" "$src" <<'PY' || fail "assertions on the quick study"
import csv, sys
import numpy as np
sys.path.insert(0, sys.argv[2] + "/studies/sensitivity")
import analyse
out = sys.argv[1]
sys.path.insert(0, sys.argv[2] + "/tests")
from study_checks import check, finish
runs = list(csv.DictReader(open(out + "/runs.csv")))
keys = [(r["phi"], r["T_target"], r["seed"], r["stepper"], r["dt"]) for r in runs]
check(len(keys) == 24 and len(set(keys)) == 24, f"{len(keys)} rows, {len(set(keys))} distinct jobs")
timing = {"cpu_seconds", "production_seconds"}
rows = lambda rs: sorted(tuple((k, v) for k, v in r.items() if k not in timing) for r in rs)
two = list(csv.DictReader(open(out + "/two/runs.csv")))
check(rows(two) == rows(runs), f"--workers 2: the same {len(two)} rows as one worker but the timings")
pts = [p for p in csv.DictReader(open(out + "/state_points.csv"))]
heun = [p for p in pts if p["stepper"] == "heun" and float(p["dt"]) == 0.05]
for p in heun:
    d, e, t = float(p["D"]), float(p["D_error"]), float(p["T"])
    check(abs(d - t) < 3 * e, f"heun D {d:.4f} vs T/(m gamma) {t:.4f} +- {e:.4f}")
sel = [dict(T=float(p["T"]), D=float(p["D"]), D_error=float(p["D_error"])) for p in heun]
delta, err, _ = analyse.arrhenius(sel)
free = analyse.arrhenius([dict(p, D=p["T"]) for p in sel])[0]  # D = T exactly
check(abs(delta - free) < 3 * err, f"heun Delta {delta:.3f} +- {err:.3f} vs free gas {free:.3f}")
bar = {(b["stepper"], float(b["dt"])): b for b in csv.DictReader(open(out + "/barriers.csv"))}
check(bar[("verlet", 0.2)]["within"] == "0", f"verlet dt 0.2 D bias {float(bar[('verlet', 0.2)]['D_bias']):+.3f} resolved")
verlet = [dict(T=float(p["T"]), D=float(p["D"]), D_error=float(p["D_error"])) for p in pts
          if p["stepper"] == "verlet" and float(p["dt"]) == 0.2]
v_delta, v_err, _ = analyse.arrhenius(verlet)
v_free = analyse.arrhenius([dict(p, D=p["T"]) for p in verlet])[0]
check(abs(v_delta - v_free) < 3 * v_err,
      f"verlet dt 0.2 Delta {v_delta:.3f} +- {v_err:.3f} vs free gas at its own T {v_free:.3f}")
# heun's D is exact (README "Steppers"): its bias at dt = 0.2 within 2 sigma of 0, measured
# precisely enough to resolve a quarter of verlet's (about gamma dt = 0.2, README), so that a
# missing or noise-dominated measurement (no bias, NaN, a huge error) fails.
hb, hs = float(bar[("heun", 0.2)]["D_bias"]), float(bar[("heun", 0.2)]["D_bias_error"])
check(bar[("heun", 0.2)]["within"] == "1" and np.isfinite(hb) and 0 < hs < 0.2 / 4 / 2,
      f"heun dt 0.2 D bias {hb:+.4f} +- {hs:.4f}: within 2 sigma of 0, sigma below 0.025")
print(f"heun dt 0.2 D bias {hb:+.4f} +- {hs:.4f}; verlet {float(bar[('verlet', 0.2)]['D_bias']):+.4f}")
finish()
PY
exit $((failures > 0))
