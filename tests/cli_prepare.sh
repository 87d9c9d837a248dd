#!/usr/bin/env bash
# Command-line behaviour of `granudiff prepare`, `granudiff jam` and calibrated runs.
# Usage (from CTest): bash cli_prepare.sh GRANUDIFF_BINARY SOURCE_DIR
#
# Bad input: exit status exactly 2, stderr exactly one line naming the key and the value (and
# the cause), nothing on stdout, and no output file (x.h5 or x.h5.partial) left behind.
# Good runs: status 0, the files they promise, no partial files. Small systems (64 disks) keep
# the whole script to seconds.
set -uo pipefail

source "$(dirname "$0")/harness.sh" cli_prepare.sh "$@"
demo="$src/studies/scenes/agitated.toml"
cases=0

# bad_case NAME COMMAND "needle1|needle2|..." -- ARGS...
# Runs `granudiff COMMAND ARGS... --out DIR/x.h5` in a fresh DIR and checks status 2, stderr
# (one line containing every needle), stdout (empty) and that no file is left.
bad_case() {
  local name=$1 command=$2 needles=$3
  shift 4
  cases=$((cases + 1))
  local dir="$tmp/case$cases"
  mkdir -p "$dir"
  "$bin" "$command" "$@" --out "$dir/x.h5" >"$dir/stdout" 2>"$dir/stderr"
  local status=$? progress=
  # Failures found while running come after progress lines; the others print nothing.
  [[ $name == *"(after progress)" ]] && progress=after-progress
  check_refusal "$name" 2 $status "$needles" "$dir" $progress
}

small=(--set system.n=64)

# A good preparation: status 0, progress and summary on stdout, the packing file.
cases=$((cases + 1))
packing="$tmp/packing.h5"
"$bin" prepare "$demo" "${small[@]}" --out "$packing" >"$tmp/prep.out" 2>"$tmp/prep.err"
status=$?
[[ $status -eq 0 ]] || fail "prepare: exit status $status: $(cat "$tmp/prep.err")"
[[ -s "$tmp/prep.err" ]] && fail "prepare: stderr not empty: $(head -c 200 "$tmp/prep.err")"
[[ -s "$packing" ]] || fail "prepare: no packing file"
[[ -e "$packing.partial" ]] && fail "prepare: partial file left behind"
for word in "phi 0.8300" "pressure" "contact number" "force residual" "FIRE steps"; do
  grep -qF "$word" "$tmp/prep.out" || fail "prepare: stdout does not mention '$word'"
done
echo "ran: prepare -> status $status: $(tail -n 1 "$tmp/prep.out")"

# --reuse keeps a packing of the same parameters and refuses one of other parameters (no
# overwrite); with --force it prepares again.
cases=$((cases + 1))
"$bin" prepare "$demo" "${small[@]}" --reuse --out "$packing" >"$tmp/reuse.out" 2>&1
grep -q "up to date" "$tmp/reuse.out" || fail "prepare --reuse: did not reuse: $(cat "$tmp/reuse.out")"
"$bin" prepare "$demo" "${small[@]}" --set run.seed=5 --reuse --out "$tmp/other.h5" \
  >"$tmp/reuse2.out" 2>&1
cp "$tmp/other.h5" "$tmp/stale.h5"
"$bin" prepare "$demo" "${small[@]}" --reuse --out "$tmp/stale.h5" >"$tmp/reuse3.out" 2>&1
grep -q "up to date" "$tmp/reuse3.out" && fail "prepare --reuse: reused a packing of another seed"
grep -q -- "--force" "$tmp/reuse3.out" || fail "prepare --reuse: did not refuse a packing of another seed naming --force"
"$bin" prepare "$demo" "${small[@]}" --reuse --force --out "$tmp/stale.h5" >"$tmp/reuse4.out" 2>&1
grep -q "wrote" "$tmp/reuse4.out" || fail "prepare --reuse --force: did not prepare the packing of another seed again"
echo "ran: prepare --reuse"

# A calibrated run from the packing: status 0, calibration lines and the frozen Gamma.
cases=$((cases + 1))
"$bin" run "$demo" "${small[@]}" --set initial.from="$packing" --set run.steps=4000 \
  --set agitation.calibration_tolerance=0.05 --set agitation.calibration_warmup=2000 \
  --out "$tmp/run.h5" >"$tmp/run.out" 2>"$tmp/run.err"
status=$?
[[ $status -eq 0 ]] || fail "calibrated run: exit status $status: $(cat "$tmp/run.err")"
for word in "calibration round" "calibrated Gamma (frozen)" "equilibration" "temperature T"; do
  grep -qF "$word" "$tmp/run.out" || fail "calibrated run: stdout does not mention '$word'"
done
[[ -s "$tmp/run.h5" ]] || fail "calibrated run: no run file"
grep -qa "calibration" "$tmp/run.h5" || fail "calibrated run: no /calibration group in the file"
echo "ran: calibrated run -> status $status: $(grep "calibrated Gamma" "$tmp/run.out")"

# The calibrated demo at a fixed Gamma: --unset agitation.temperature (its calibration keys go
# with it), then --set agitation.Gamma: status 0, no calibration.
cases=$((cases + 1))
"$bin" run "$demo" "${small[@]}" --set initial.from="$packing" --set run.steps=200 \
  --unset agitation.temperature --set agitation.Gamma=23.33 >"$tmp/fixed.out" 2>"$tmp/fixed.err"
status=$?
[[ $status -eq 0 ]] || fail "fixed-Gamma run: exit status $status: $(cat "$tmp/fixed.err")"
grep -qE "calibrating|calibrated Gamma" "$tmp/fixed.out" && fail "fixed-Gamma run: calibrated: $(cat "$tmp/fixed.out")"
grep -qF "temperature T" "$tmp/fixed.out" || fail "fixed-Gamma run: no summary on stdout"
echo "ran: fixed-Gamma run -> status $status"

# jam on two small packings: status 0, phi_J reported and written.
cases=$((cases + 1))
"$bin" jam "$demo" "${small[@]}" --set jam.seeds=2 --out "$tmp/jam.h5" >"$tmp/jam.out" \
  2>"$tmp/jam.err"
status=$?
[[ $status -eq 0 ]] || fail "jam: exit status $status: $(cat "$tmp/jam.err")"
grep -q "phi_J = 0\.8" "$tmp/jam.out" || fail "jam: no phi_J = 0.8... in: $(cat "$tmp/jam.out")"
[[ -s "$tmp/jam.h5" ]] || fail "jam: no jam file"
echo "ran: jam -> status $status: $(grep "phi_J =" "$tmp/jam.out")"

# Bad input: status 2.
bad_case "phi at close packing" prepare "system.phi|0.95|0.9069" -- \
  "$demo" "${small[@]}" --set system.phi=0.95
bad_case "phi below the initial box" prepare "system.phi|0.3|initial box|0.4" -- \
  "$demo" "${small[@]}" --set system.phi=0.3
bad_case "phi below an explicit box" prepare "system.phi|0.42|initial box|0.44" -- \
  "$demo" "${small[@]}" --set system.phi=0.42 --set 'system.box=[12.0,14.0]'
bad_case "prepare without phi" prepare "system.phi|(missing)" -- \
  "$src/studies/scenes/two-disk.toml" --set system.periodic=true
bad_case "initial box beyond random placement" prepare "prepare.phi_initial|0.6|0.55" -- \
  "$demo" "${small[@]}" --set prepare.phi_initial=0.6
bad_case "compression that does not converge (after progress)" prepare \
  "prepare.max_relax_steps = 3|did not converge|phi = " -- \
  "$demo" "${small[@]}" --set prepare.max_relax_steps=3
bad_case "temperature <= 0" run "agitation.temperature = 0|> 0" -- \
  "$demo" "${small[@]}" --set agitation.temperature=0.0 --set initial.from="$packing"
bad_case "temperature and Gamma" run \
  "agitation.temperature|exactly one|agitation.Gamma|--unset agitation.temperature" -- \
  "$demo" "${small[@]}" --set agitation.Gamma=6.0 --set initial.from="$packing"
bad_case "calibration key without temperature" run \
  "agitation.calibration_tolerance|agitation.temperature" -- \
  "$src/studies/scenes/two-disk.toml" --set agitation.Gamma=1.0 \
  --set agitation.calibration_tolerance=0.1 --set run.seed=1
bad_case "temperature beyond Gamma_max (after progress)" run \
  "agitation.temperature = 1.5|agitation.Gamma_max = 1|swallows" -- \
  "$demo" "${small[@]}" --set agitation.Gamma_max=1.0 --set initial.from="$packing"
bad_case "calibration that does not converge (after progress)" run \
  "agitation.temperature = 1.5|agitation.calibration_max_steps = 9000|did not converge" -- \
  "$demo" "${small[@]}" --set agitation.calibration_max_steps=9000 --set initial.from="$packing"
bad_case "missing packing" run "initial.from|$tmp/none.h5|no such file" -- \
  "$demo" "${small[@]}" --set initial.from="$tmp/none.h5"
bad_case "not a packing" run "initial.from|not a packing" -- \
  "$demo" "${small[@]}" --set initial.from="$demo"
bad_case "box with a packing" run "system.box|must not be given with initial.from" -- \
  "$demo" "${small[@]}" --set initial.from="$packing" --set 'system.box=[10.0,10.0]'
bad_case "N differs from the packing" run "system.n = 66|N = 64" -- \
  "$demo" --set system.n=66 --set initial.from="$packing"
bad_case "phi differs from the packing" run "system.phi = 0.8|0.83" -- \
  "$demo" "${small[@]}" --set system.phi=0.8 --set initial.from="$packing"
bad_case "prepare from a packing" prepare "initial.from|prepare and jam place the disks" -- \
  "$demo" "${small[@]}" --set initial.from="$packing"
bad_case "jam not reaching jamming (after progress)" jam "jam.phi_max|0.6|no jamming below it" -- \
  "$demo" "${small[@]}" --set jam.phi_max=0.6 --set jam.seeds=1
bad_case "jam below the initial box" jam "jam.phi_max|0.3|initial box" -- \
  "$demo" "${small[@]}" --set jam.phi_max=0.3

echo "$cases cases, $failures failures"
[[ $failures -eq 0 ]]
