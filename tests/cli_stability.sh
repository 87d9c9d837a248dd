#!/usr/bin/env bash
# Run-time stability (exit status 3) through the command line (README "Running a scene",
# "Stability"). Usage (from CTest): bash cli_stability.sh GRANUDIFF_BINARY SOURCE_DIR
#
# References: (a) a head-on impact at relative speed 100 on Kn = 2e5 (m_eff = 1/2) has the Hertz
# overlap delta_max = (5 m_eff v^2 / (4 Kn))^{2/5} = 0.250 = 0.208 (R_i + R_j) > 0.2, so at
# dt = 1e-6 (t_c / 7400) the message must say that no dt helps and name contact.kn; at relative
# speed 80 (delta_max = 0.175 (R_i + R_j)) the same run must succeed. (b) at relative speed 40 and
# dt = 5e-3 (above verlet's limit, 0.4 t_c = 3.5e-3) the energy of this scene without energy
# input grows about tenfold in the first impact: exit 3 naming the disks and their speeds and
# suggesting a dt; at that dt the run succeeds and gains no energy (T at the end below its start
# of 200, the contact being damped). Resume: the unstable run's last checkpoint continues with
# --resume --set integrator.dt=SUGGESTED, the change recorded in /resumes; any other changed key
# is still refused (exit 2).
set -uo pipefail

source "$(dirname "$0")/harness.sh" cli_stability.sh "$@"
py=/usr/bin/python3
two="$src/studies/scenes/two-disk.toml"
quiet=(--set 'run.observers=["thermo", "traces", "fields"]' --quiet)

# (a) physical overlap: no dt helps.
"$bin" run "$two" --set 'initial.velocity=[[50,0],[-50,0]]' --set integrator.dt=1e-6 \
  --set run.steps=10000 "${quiet[@]}" >/dev/null 2>"$tmp/a.err"
rc=$?
[[ $rc == 3 ]] || fail "(a) exit status $rc, expected 3"
grep -q "cannot hold this impact at any dt" "$tmp/a.err" || fail "(a) no 'at any dt': $(cat "$tmp/a.err")"
grep -q "raise contact.kn" "$tmp/a.err" || fail "(a) no 'raise contact.kn'"
grep -q "disks 0 and 1" "$tmp/a.err" || fail "(a) the disks are not named"
# The overlap named is the one that tripped, of the pair that reached it (not a pair's overlap now).
overlap=$(sed -n 's/.*unstable run: overlap \([0-9.e+-]*\) (R_i + R_j) of disks 0 and 1.*/\1/p' "$tmp/a.err")
"$py" -c "import sys; sys.exit(not float('${overlap:-0}') > 0.2)" ||
  fail "(a) the tripped overlap and its pair are not named: $(cat "$tmp/a.err")"
grep -q "reduce\|use integrator.dt" "$tmp/a.err" && fail "(a) suggests a smaller dt for a physical overlap"
"$bin" run "$two" --set 'initial.velocity=[[40,0],[-40,0]]' --set integrator.dt=1e-6 \
  --set run.steps=10000 "${quiet[@]}" >/dev/null 2>"$tmp/a80.err" ||
  fail "(a) relative speed 80 (delta_max 0.175 (R_i + R_j)) failed: $(cat "$tmp/a80.err")"

# (b) energy growth without energy input, caught by the first check.
"$bin" run "$two" --set 'initial.velocity=[[20,0],[-20,0]]' --set 'initial.position=[[4.0,5.0],[5.4,5.0]]' \
  --set integrator.dt=5e-3 "${quiet[@]}" >/dev/null 2>"$tmp/b.err"
rc=$?
[[ $rc == 3 ]] || fail "(b) exit status $rc, expected 3"
grep -q "total energy grew" "$tmp/b.err" || fail "(b) no energy message: $(cat "$tmp/b.err")"
grep -q "by step 100 " "$tmp/b.err" || fail "(b) not caught by the first check (step 100)"
grep -q "disks [01] (speed [0-9.e+]*) and [01] (speed" "$tmp/b.err" || fail "(b) disks and speeds not named"
dt=$(sed -n 's/.*use integrator.dt = \([0-9.e+-]*\).*/\1/p' "$tmp/b.err")
[[ -n $dt ]] || fail "(b) no suggested dt"
dt=${dt:-1e-4}
"$py" -c "import sys; sys.exit(not 0 < $dt < 5e-3)" || fail "(b) suggestion $dt not below 5e-3"
"$bin" run "$two" --set 'initial.velocity=[[20,0],[-20,0]]' --set 'initial.position=[[4.0,5.0],[5.4,5.0]]' \
  --set integrator.dt="$dt" --out "$tmp/b.h5" "${quiet[@]}" >/dev/null 2>"$tmp/b2.err" ||
  fail "(b) the suggested dt $dt failed: $(cat "$tmp/b2.err")"
"$py" - "$tmp/b.h5" <<'PY' || fail "(b) energy gained at the suggested dt"
import sys, h5py
v = h5py.File(sys.argv[1], "r")["/final/velocity"][...]
T = 0.5 * (v ** 2).sum() / 2
print("final T at the suggested dt:", T)
sys.exit(not T < 200)
PY

# Resume an unstable run with a smaller dt: the impact at step ~109, checkpoints every 50 steps.
scene=(--set 'system.box=[40.0,10.0]' --set 'initial.velocity=[[20,0],[-20,0]]'
  --set 'initial.position=[[4.0,5.0],[27.0,5.0]]' --set run.steps=400 --set run.checkpoint_every=50)
"$bin" run "$two" "${scene[@]}" --set integrator.dt=5e-3 --out "$tmp/r.h5" "${quiet[@]}" \
  >/dev/null 2>"$tmp/r.err"
rc=$?
[[ $rc == 3 ]] || fail "resume: the first run's exit status $rc, expected 3"
[[ -f $tmp/r.checkpoint.h5 ]] || fail "resume: the last checkpoint is gone"
[[ -e $tmp/r.h5 ]] && fail "resume: an unstable run left an output file"
dt=$(sed -n 's/.*use integrator.dt = \([0-9.e+-]*\).*/\1/p' "$tmp/r.err")
dt=${dt:-1e-4}
"$bin" run "$two" "${scene[@]}" --set integrator.dt=5e-3 --set contact.kn=3e5 --out "$tmp/r.h5" \
  --resume "${quiet[@]}" >/dev/null 2>"$tmp/r-kn.err"
rc=$?
[[ $rc == 2 ]] || fail "resume: another changed key gave exit $rc, expected 2"
grep -q "contact.kn" "$tmp/r-kn.err" || fail "resume: the refusal does not name contact.kn"
"$bin" run "$two" "${scene[@]}" --set integrator.dt="$dt" --out "$tmp/r.h5" --resume \
  "${quiet[@]}" >/dev/null 2>"$tmp/r2.err" || fail "resume with dt = $dt failed: $(cat "$tmp/r2.err")"
"$py" - "$tmp/r.h5" "$dt" <<'PY' || fail "resume: /resumes does not record the change"
import sys, h5py
f = h5py.File(sys.argv[1], "r")
g = f["/resumes"]
ok = list(g["step"][...]) == [100] and list(g["dt_before"][...]) == [5e-3] \
    and abs(g["dt_after"][0] / float(sys.argv[2]) - 1) < 1e-12
print("resumes:", g["step"][...], g["dt_before"][...], g["dt_after"][...])
sys.exit(not ok)
PY
# In production with /displacement on, lag times are steps x dt: a change is refused, and the
# unstable run's message says what works instead: a new run from its last checkpoint.
# (periodic here: a start file must be periodic; the two-disk box is much wider than the disks)
scene+=(--set system.periodic=true)
"$bin" run "$two" "${scene[@]}" --set integrator.dt=5e-3 --out "$tmp/p.h5" --quiet \
  >/dev/null 2>"$tmp/p0.err"
advice=$(sed -n 's/.*: the same command with \(.*\) and another --out.*/\1/p' "$tmp/p0.err")
grep -q -- "--set initial.from=$tmp/p.checkpoint.h5" <<<"$advice" ||
  fail "unstable in production: no new run from the checkpoint advised: $(cat "$tmp/p0.err")"
# shellcheck disable=SC2086
"$bin" run "$two" "${scene[@]}" $advice --out "$tmp/p-new.h5" --quiet >/dev/null 2>"$tmp/p-new.err" ||
  fail "the advised command failed: $advice: $(cat "$tmp/p-new.err")"
echo "ran: unstable in production, advised: $advice"
"$bin" run "$two" "${scene[@]}" --set integrator.dt="$dt" --out "$tmp/p.h5" --resume --quiet \
  >/dev/null 2>"$tmp/p.err"
rc=$?
[[ $rc == 2 ]] || fail "resume in production with /displacement: exit $rc, expected 2"
grep -q "integrator.dt" "$tmp/p.err" || fail "resume in production: the refusal does not name integrator.dt"

[[ $failures == 0 ]] && echo "cli_stability: all passed"
exit $((failures > 0))
