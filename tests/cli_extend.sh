#!/usr/bin/env bash
# Extending a finished run (README "Extending a run").
# Usage (from CTest): bash cli_extend.sh GRANUDIFF_BINARY SOURCE_DIR
#
# Reference: the run asked for the longer length at once. A calibrated run of 6050 production
# steps (not a multiple of run.check_every), then the same command with --resume (nothing to do:
# the file unchanged, md5), then the
# same command with --resume and run.steps = 15000, must end with an output equal to the
# 15000-step run dataset for dataset and attribute for attribute (h5diff, exact; /timing, the
# wall-clock figures, excluded), every observer on: /thermo, /displacement (and its blocks),
# /pdf, /traces, /fields, /trajectory, /summary, /final. A shorter run.steps is refused (exit 2).
set -uo pipefail

source "$(dirname "$0")/harness.sh" cli_extend.sh "$@"

cat >"$tmp/scene.toml" <<'TOML'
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
steps = 6050
seed = 31
checkpoint_every = 5000
trajectory_every = 2000
observers = ["thermo", "pdf", "traces", "fields", "displacement"]
[displacement]
every = 10
[pdf]
every = 10
[traces]
every = 100
[fields]
intervals = [3000, 9000, 20000]
TOML

short="$tmp/short.h5" long="$tmp/long.h5"
"$bin" run "$tmp/scene.toml" --out "$short" --quiet >"$tmp/short.out" 2>&1 || fail "the 6050-step run failed: $(tail -n 3 "$tmp/short.out")"
[[ -e "${short%.h5}.checkpoint.h5" ]] || fail "a finished run keeps no continuation checkpoint"
sum=$(md5sum <"$short")

# The same command with --resume: finished, nothing to do, nothing changed.
"$bin" run "$tmp/scene.toml" --out "$short" --quiet --resume >"$tmp/again.out" 2>&1
status=$?
[[ $status -eq 0 ]] || fail "--resume of a finished run: status $status, expected 0"
grep -q "has finished" "$tmp/again.out" || fail "--resume of a finished run does not say it has finished: $(cat "$tmp/again.out")"
[[ $(md5sum <"$short") == "$sum" ]] || fail "--resume of a finished run changed the file"
echo "ran: --resume at the same length -> status $status: $(head -n 1 "$tmp/again.out")"

# A shorter run.steps: refused, the file unchanged.
"$bin" run "$tmp/scene.toml" --set run.steps=3000 --out "$short" --quiet --resume >/dev/null 2>"$tmp/shorter.err"
status=$?
[[ $status -eq 2 ]] || fail "a shorter run.steps: status $status, expected 2"
grep -q "run.steps" "$tmp/shorter.err" || fail "a shorter run.steps: the message does not name run.steps"
[[ $(md5sum <"$short") == "$sum" ]] || fail "a refused shorter run changed the file"
echo "ran: --resume with a shorter run.steps -> status $status: $(cat "$tmp/shorter.err")"

# Extended to 15000 steps, against the 15000-step run.
"$bin" run "$tmp/scene.toml" --set run.steps=15000 --out "$short" --quiet --resume >"$tmp/extend.out" 2>&1 ||
  fail "the extension failed: $(tail -n 3 "$tmp/extend.out")"
grep -q "extended from 6050 to 15000" "$tmp/extend.out" || fail "the extension does not say so: $(head -n 3 "$tmp/extend.out")"
"$bin" run "$tmp/scene.toml" --set run.steps=15000 --out "$long" --quiet >/dev/null 2>&1 || fail "the 15000-step run failed"
same_h5 "$long" "$short" "$tmp/diff" ||
  fail "the extended run differs from the run asked for at the longer length: $(head -n 6 "$tmp/diff")"
for group in thermo displacement displacement/blocks pdf traces fields trajectory summary final; do
  h5ls "$short/$group" >/dev/null 2>&1 || fail "the extended run has no /$group"
done
echo "ran: extended 6050 -> 15000 steps, h5diff against the 15000-step run: $(wc -l <"$tmp/diff") lines of differences"

echo "$failures failures"
[[ $failures -eq 0 ]]
