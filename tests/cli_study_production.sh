#!/usr/bin/env bash
# The production study's analysis (studies/production/analyse.py; README "Production study").
# Usage (from CTest): bash cli_study_production.sh GRANUDIFF SOURCE_DIR
#
# (1) Recovery from a known model. tests/production_synthetic.py writes the production grid's
#     80 extracts (8 phi x 5 T x 2 seeds) from the seed's equations with phi_J = 0.84, nu = 0.5,
#     Delta_J = 4, C = 10, G of Eq. g with t_xi of Eq. txi, PDFs generalised-normal of exponent
#     1.2, with noise (D 3 % per seed, <d^2> 0.3 % to 2 % per lag). Reference: the model's
#     numbers (production_synthetic.py --print). Tolerances: each fitted number within 3 of its
#     own fitted errors of the truth (the errors are the fits' own; 3 sigma keeps a false alarm
#     below 1 % per number), and each error below a stated size (phi_J 0.005, nu 0.1, Delta_J
#     10 %, C 15 %), so that a fit cannot pass by being vague. The leave-one-out prediction at
#     (0.815, 1.55): its rms ln error within 2 x (statistical (+) prediction error), the predicted
#     <d_x^2> within 10 % at both PDF lags and the predicted PDF's rms ln error within 3 x the
#     seeds' spread; the <d^2> collapse best at the fitted nu and d_w = 4 (every move worse).
# (2) The reduced sweep end to end: config-reduced.yaml (N = 64, 2 phi x 2 T x 2 seeds) with the
#     PDFs and fields switched on, run by the workflow in a temporary directory, then analysed.
#     Reference: the extracts themselves: diffusion.csv has one row per (phi, T) with D the
#     seeds' mean and D_error their sd/sqrt(2), Delta(phi) equals the two-temperature slope
#     -(ln(D2/sqrt T2) - ln(D1/sqrt T1))/(1/T2 - 1/T1) at each phi (Eq. dxib), claims.md says
#     "not yet" for phi_J (2 phi cannot give it), and every figure is a PNG. Skipped without
#     snakemake (the synthetic part still runs).
# (3) The campaign's gate of a new build (campaign.revision_agrees): a revision-check extract
#     whose D is the sweep's first build's D within its errors passes, one whose D is 10 of the
#     combined errors away is refused, and a build without a revision-check extract is refused.
#     Reference: the rule itself, |D_new - D_old| <= 3 sqrt(e_new^2 + e_old^2).
set -uo pipefail

source "$(dirname "$0")/harness.sh" cli_study_production.sh "$@"
py=/usr/bin/python3
analyse=$src/studies/production/analyse.py
started=$SECONDS

# (1) Synthetic recovery.
$py "$src/tests/production_synthetic.py" "$tmp/syn" || fail "production_synthetic.py failed"
$py "$analyse" --extracts "$tmp/syn" --out "$tmp/syn-out" >"$tmp/syn.log" 2>&1 ||
  fail "analyse.py on the synthetic extracts: $(tail -n 5 "$tmp/syn.log")"
echo "synthetic analysis done after $((SECONDS - started)) s"
$py - "$tmp/syn-out/summary.json" "$($py "$src/tests/production_synthetic.py" - --print)" <<'EOF' || fail "synthetic recovery"
import json, math, sys
s = json.load(open(sys.argv[1]))
true = json.loads(sys.argv[2])
bad = []
def near(name, value, error, truth, max_error):
    ok = abs(value - truth) <= 3 * error and error <= max_error
    print(f"{name}: {value:.4f} +- {error:.4f} (true {truth:g}, error allowed {max_error:g}){'' if ok else '  FAIL'}")
    if not ok:
        bad.append(name)
j, line = s["phi_J"]["joint"], s["delta_line"]
near("phi_J", j["phi_J"], j["phi_J_error"], true["phi_J"], 0.005)
near("nu", j["nu"], j["nu_error"], true["nu"], 0.1)
near("Delta_J", line["Delta_J"], line["Delta_J_error"], true["Delta_J"], 0.1 * true["Delta_J"])
near("C", line["C"], line["C_error"], true["C"], 0.15 * true["C"])
h = s["prediction"]["headline"]
allowed = 2 * math.hypot(h["rms_error_stat"], h["rms_error_pred"])
print(f"prediction at ({h['phi']}, {h['T_target']}): rms ln error {h['rms_ln_error']:.4f}, allowed {allowed:.4f} "
      f"(statistical {h['rms_error_stat']:.4f}, prediction {h['rms_error_pred']:.4f})")
if not h["rms_ln_error"] <= allowed:
    bad.append("prediction <d^2>")
for q in h["pdf"]:
    r = q["d2x_predicted"] / q["d2x_measured"] - 1
    print(f"  PDF at t = {q['lag_time']:g}: <d_x^2> predicted/measured - 1 = {r:+.3f}, rms ln error "
          f"{q['rms_ln_error']:.3f} vs statistical {q['rms_ln_stat']:.3f}")
    if not (abs(r) < 0.1 and q["rms_ln_error"] <= 3 * q["rms_ln_stat"]):
        bad.append(f"prediction PDF t = {q['lag_time']:g}")
if len(h["pdf"]) != 2:
    bad.append("prediction PDF at two lags")
cs = s["collapse_sensitivity"]
best = cs["fitted"]["quality"]["rms"]
worse = {k: v["quality"]["rms"] for k, v in cs.items() if k != "fitted"}
print(f"<d^2> collapse rms spread {best:.4f} at the fit; moved: " + ", ".join(f"{k} {v:.3f}" for k, v in worse.items()))
if not all(v > best for v in worse.values()):
    bad.append("collapse not best at the fit")
sys.exit(1 if bad else 0)
EOF

# (2) The reduced sweep end to end.
if ! command -v snakemake >/dev/null; then
  echo "snakemake missing: the reduced sweep part is skipped"
  exit $((failures > 0))
fi
$py - "$src/studies/production/config-reduced.yaml" "$tmp/reduced.yaml" <<'EOF' || fail "test config"
import sys, yaml
c = yaml.safe_load(open(sys.argv[1]))
c["run_sets"] = {"traces.every": 1000, "fields.intervals": [1000, 10000]}  # PDFs on (default lags)
c["figure_runs"] = [[0.75, 1.16, 1]]
yaml.safe_dump(c, open(sys.argv[2], "w"))
EOF
(cd "$src" && GRANUDIFF=$bin snakemake -s studies/production/Snakefile -d "$tmp/wf" --cores 1 \
  --configfile "$tmp/reduced.yaml" >"$tmp/wf.log" 2>&1) || fail "reduced sweep: $(tail -n 20 "$tmp/wf.log")"
echo "reduced sweep done after $((SECONDS - started)) s"
$py "$analyse" --extracts "$tmp/wf/extracts" --out "$tmp/red-out" >"$tmp/red.log" 2>&1 ||
  fail "analyse.py on the reduced sweep: $(tail -n 5 "$tmp/red.log")"
cat "$tmp/red.log"
$py - "$tmp/wf/extracts" "$tmp/red-out" <<'EOF' || fail "reduced analysis outputs"
import csv, glob, json, math, os, sys
extracts, out = sys.argv[1:]
runs = [json.load(open(p)) for p in sorted(glob.glob(os.path.join(extracts, "*.json")))]
points = {}
for r in runs:
    points.setdefault((r["run"]["phi"], r["run"]["temperature_target"]), []).append(r)
rows = {(float(r["phi"]), float(r["T_target"])): r for r in csv.DictReader(open(os.path.join(out, "diffusion.csv")))}
bad = []
if set(rows) != set(points):
    bad.append(f"diffusion.csv has points {sorted(rows)}, the extracts {sorted(points)}")
for key, rs in points.items():
    D = [r["fit"]["D"] for r in rs]
    mean = sum(D) / len(D)
    err = math.sqrt(sum((d - mean) ** 2 for d in D) / (len(D) - 1) / len(D))
    row = rows.get(key, {})
    if not (math.isclose(float(row.get("D", "nan")), mean, rel_tol=1e-12)
            and math.isclose(float(row.get("D_error", "nan")), err, rel_tol=1e-9) and int(row["seeds"]) == len(D)):
        bad.append(f"{key}: D {row.get('D')} +- {row.get('D_error')}, expected {mean} +- {err}")
s = json.load(open(os.path.join(out, "summary.json")))
for phi in sorted({k[0] for k in points}):
    (T1, r1), (T2, r2) = sorted((float(rows[k]["T"]), rows[k]) for k in rows if k[0] == phi)
    y1, y2 = (math.log(float(r["D"]) / math.sqrt(T)) for T, r in ((T1, r1), (T2, r2)))
    expected = -(y2 - y1) / (1 / T2 - 1 / T1)
    got = s["arrhenius"][repr(phi)]["Delta"]
    print(f"Delta({phi}) = {got:.6f}, two-point slope {expected:.6f}")
    if not math.isclose(got, expected, rel_tol=1e-9, abs_tol=1e-12):
        bad.append(f"Delta({phi})")
claims = open(os.path.join(out, "claims.md")).read()
phi_j_row = next(l for l in claims.splitlines() if l.startswith("| phi_J"))
if "not yet: 8 of 80 runs" not in phi_j_row:
    bad.append(f"claims.md phi_J row: {phi_j_row}")
for f in s["figures"]:
    with open(os.path.join(out, f), "rb") as fh:
        if fh.read(8) != b"\x89PNG\r\n\x1a\n":
            bad.append(f"{f} is not a PNG")
if not s["pdf_points"]:
    bad.append("no PDF shape from the reduced sweep's PDFs")
print(f"{len(rows)} points, {len(s['figures'])} figures, PDF shapes at {len(s['pdf_points'])} points")
for b in bad:
    print("FAIL:", b)
sys.exit(1 if bad else 0)
EOF
# (3) The revision gate, on a synthetic sweep extract.
$py - "$src/studies/production" "$tmp/syn/sweep" "$tmp/gate" <<'EOF' || fail "revision gate"
import json, math, os, sys
sys.path.insert(0, sys.argv[1])
import campaign
campaign.EXTRACTS = sys.argv[3]
os.makedirs(os.path.join(sys.argv[3], "sweep"))
name = "phi0.8_T1.55_seed1.json"
old = json.load(open(os.path.join(sys.argv[2], name)))
json.dump(old, open(os.path.join(sys.argv[3], "sweep", name), "w"))
e = math.hypot(float(old["fit"]["D_error"]), float(old["fit"]["D_error"]))
def check(shift):
    new = json.loads(json.dumps(old))
    new["run"]["git_revision"] = "new"
    new["fit"]["D"] = float(old["fit"]["D"]) + shift * e
    d = os.path.join(sys.argv[3], "revision-check", f"shift{shift}")
    os.makedirs(d)
    json.dump(new, open(os.path.join(d, name), "w"))
    return campaign.revision_agrees(d)
bad = []
if not check(1.0): bad.append("a build 1 sigma away was refused")
if check(10.0): bad.append("a build 10 sigma away passed")
if campaign.revision_agrees(os.path.join(sys.argv[3], "revision-check", "absent")):
    bad.append("a build without a check passed")
for b in bad:
    print("FAIL:", b)
sys.exit(1 if bad else 0)
EOF

echo "cli_study_production: $((SECONDS - started)) s"
exit $((failures > 0))
