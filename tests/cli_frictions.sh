#!/usr/bin/env bash
# What a new user tripped on (issue "The user's side", item 4), each reproduced and checked gone.
# Usage (from CTest): bash cli_frictions.sh GRANUDIFF_BINARY SOURCE_DIR
#
#  - `--set run.steps 100` (no "="): exit 2, one line giving the form that works, not the
#    parser's "argument was not expected";
#  - one name per stage: a calibrated run's summary calls its calibration "calibration" (no
#    "equilibration" line for it), and after a resume the first progress line names its stage
#    ("production: step ...", not ": step ...");
#  - agitation.Gamma_from accepts a continuation file (a run that itself took Gamma_from) and
#    gets the calibration's Gamma;
#  - scripts/demo takes an existing binary and an output folder (--binary, --out) and writes
#    only there (run with a shortened scene: --set run.steps and a smaller N).
set -uo pipefail

source "$(dirname "$0")/harness.sh" cli_frictions.sh "$@"

# --set KEY VALUE.
"$bin" run "$src/studies/scenes/liquid.toml" --set run.steps 100 --out "$tmp/x.h5" >/dev/null 2>"$tmp/set.err"
status=$?
[[ $status -eq 2 ]] || fail "--set KEY VALUE: status $status, expected 2"
grep -q -- "--set run.steps=100" "$tmp/set.err" || fail "--set KEY VALUE: no working form given: $(cat "$tmp/set.err")"
[[ $(wc -l <"$tmp/set.err") -eq 1 ]] || fail "--set KEY VALUE: not one line"
echo "ran: --set run.steps 100 -> status $status: $(cat "$tmp/set.err")"

cat >"$tmp/cal.toml" <<'TOML'
[system]
n = 100
box = [15.0, 15.0]
[agitation]
gamma = 1.0
temperature = 1.2
calibration_block = 2000
calibration_warmup = 20000
calibration_tolerance = 0.05
[initial]
placement = "random"
[run]
steps = 400000
seed = 8
checkpoint_every = 10000
TOML

# The calibration's name in the summary (a short production).
"$bin" run "$tmp/cal.toml" --set run.steps=2000 --out "$tmp/cal.h5" --quiet >"$tmp/cal.out" 2>&1 ||
  fail "the calibrated run failed: $(tail -n 3 "$tmp/cal.out")"
grep -q "^  calibration  *[0-9]* steps" "$tmp/cal.out" || fail "the summary has no calibration line: $(cat "$tmp/cal.out")"
grep -q "^  equilibration " "$tmp/cal.out" && fail "the summary calls the calibration equilibration"

# The progress line after a resume names its stage: a long production stopped by SIGTERM at its
# first progress line (2 s into the stage), resumed, and the resume stopped at its first line.
long=(--set run.steps=4000000 --out "$tmp/long.h5")
first_line() { # FILE PATTERN PID: wait (at most 300 s) for a line matching PATTERN in FILE, then stop PID
  for _ in $(seq 1500); do
    grep -q "$2" "$1" && break
    kill -0 "$3" 2>/dev/null || break
    sleep 0.2
  done
  kill -TERM "$3" 2>/dev/null
  wait "$3"
}
"$bin" run "$tmp/cal.toml" "${long[@]}" >/dev/null 2>"$tmp/long.err" &
first_line "$tmp/long.err" "^production: step" $!
[[ -e "$tmp/long.checkpoint.h5" ]] || fail "no checkpoint after SIGTERM: $(tail -n 2 "$tmp/long.err")"
"$bin" run "$tmp/cal.toml" "${long[@]}" --resume >"$tmp/resume.out" 2>"$tmp/resume.err" &
first_line "$tmp/resume.err" "step [0-9]" $!
first=$(grep -m 1 "step [0-9]" "$tmp/resume.err")
grep -q "resumed from .* (production)" "$tmp/resume.out" "$tmp/resume.err" || fail "the resume did not start in production: $(head -n 3 "$tmp/resume.out")"
[[ $first == production:* ]] || fail "the first progress line after a resume has no stage name: '$first'"
echo "ran: first progress line after the resume: $first"

# Gamma_from through a continuation: cal.h5 (calibrated) -> c1.h5 (Gamma_from cal.h5) -> c2.h5.
cont=(--unset agitation.temperature --set run.steps=1000 --quiet)
"$bin" run "$tmp/cal.toml" "${cont[@]}" --set agitation.Gamma_from="$tmp/cal.h5" --out "$tmp/c1.h5" >/dev/null 2>&1 ||
  fail "the first continuation failed"
"$bin" run "$tmp/cal.toml" "${cont[@]}" --set agitation.Gamma_from="$tmp/c1.h5" --out "$tmp/c2.h5" >/dev/null 2>"$tmp/c2.err" ||
  fail "Gamma_from a continuation file refused: $(cat "$tmp/c2.err")"
# The calibrated Gamma is /run Gamma with Gamma_source "calibrated" (README "Output"); each
# continuation names the file it took Gamma from. Reference: the calibrated file, exact.
/usr/bin/python3 - "$tmp/cal.h5" "$tmp/c1.h5" "$tmp/c2.h5" <<'PY' || fail "the continuation of a continuation has another Gamma"
import sys, h5py
cal, c1, c2 = (h5py.File(p, "r")["run"].attrs for p in sys.argv[1:])
source = lambda a: a["Gamma_source"].decode() if isinstance(a["Gamma_source"], bytes) else a["Gamma_source"]
print("calibrated Gamma", cal["Gamma"], "(", source(cal), ") -> the second continuation's",
      c2["Gamma"], "(", source(c2), ")")
sys.exit(int(not (source(cal) == "calibrated" and source(c1) == sys.argv[1]
                  and source(c2) == sys.argv[2] and cal["Gamma"] == c1["Gamma"] == c2["Gamma"])))
PY

# scripts/demo with an existing binary and an output folder.
"$src/scripts/demo" --binary "$bin" --out "$tmp/demo" --set system.n=100 --set run.steps=2000 \
  --set agitation.calibration_warmup=20000 >"$tmp/demo.out" 2>&1 || fail "scripts/demo --binary --out failed: $(tail -n 3 "$tmp/demo.out")"
grep -q "writing into $tmp/demo" "$tmp/demo.out" || fail "scripts/demo does not say where it writes"
[[ -e "$tmp/demo/agitated.h5" && -d "$tmp/demo/figures" ]] || fail "scripts/demo wrote nothing into --out"

echo "$failures failures"
[[ $failures -eq 0 ]]
