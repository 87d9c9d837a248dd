#!/usr/bin/env bash
# Checkpoint and resume through the command line (README "Checkpoint and resume").
# Usage (from CTest): bash cli_resume.sh GRANUDIFF_BINARY SOURCE_DIR
#
# Reference: the uninterrupted run of the same scene and seed. A run killed with SIGKILL at a
# random moment (and a calibrated run killed during its calibration) and resumed with --resume
# must end with an output equal to it dataset for dataset and attribute for attribute (h5diff,
# exact, the wall-clock group /timing excluded). SIGTERM: checkpoint written, exit status 143,
# a message saying how to resume. Foreign checkpoints: exit 2, one line, the output untouched.
set -uo pipefail

source "$(dirname "$0")/harness.sh" cli_resume.sh "$@"

liquid_scene "$tmp/liquid.toml"
cat >>"$tmp/liquid.toml" <<'TOML'
[run]
observers = ["thermo", "pdf", "traces", "fields", "displacement"]
steps = 150000
seed = 17
checkpoint_every = 10000
trajectory_every = 10000
TOML
cat >"$tmp/calibrated.toml" <<'TOML'
[system]
n = 100
box = [15.0, 15.0]
[agitation]
gamma = 1.0
temperature = 1.2
calibration_block = 2000
calibration_warmup = 40000
calibration_tolerance = 0.03
[initial]
placement = "random"
[run]
observers = ["thermo", "pdf", "traces", "fields", "displacement"]
steps = 2000
seed = 23
checkpoint_every = 5000
TOML

now_ms() { date +%s%3N; }

# killed_and_resumed NAME SCENE SIGNAL: the uninterrupted run, then one killed with SIGNAL at a
# random moment between 20% and 80% of the uninterrupted run's wall time, then --resume.
killed_and_resumed() {
  local name=$1 scene=$2 signal=$3
  local a="$tmp/$name-a.h5" b="$tmp/$name-b.h5"
  local start end
  start=$(now_ms)
  "$bin" run "$scene" --out "$a" --quiet >/dev/null || fail "$name: the uninterrupted run failed"
  end=$(now_ms)
  local total=$((end - start)) wait_ms
  wait_ms=$((total * (20 + RANDOM % 61) / 100))
  "$bin" run "$scene" --out "$b" --quiet >"$tmp/$name.out" 2>"$tmp/$name.err" &
  local pid=$!
  sleep "$(printf '%d.%03d' $((wait_ms / 1000)) $((wait_ms % 1000)))"
  kill -"$signal" "$pid" 2>/dev/null
  wait "$pid"
  local status=$?
  echo "ran: $name: killed with SIG$signal after $wait_ms ms of $total ms -> status $status"
  if [[ $signal == TERM && $status -ne 143 ]]; then
    [[ $status -eq 0 ]] && echo "  (the run ended before the signal)" || fail "$name: SIGTERM gave status $status, expected 143"
  fi
  if [[ $signal == TERM && $status -eq 143 ]]; then
    grep -q -- "--resume" "$tmp/$name.err" || fail "$name: the SIGTERM message does not say how to resume"
    [[ -e "${b%.h5}.checkpoint.h5" ]] || fail "$name: no checkpoint after SIGTERM"
    [[ -e "$b.partial" ]] && fail "$name: a partial output left after SIGTERM"
  fi
  if [[ $status -ne 0 ]]; then
    "$bin" run "$scene" --out "$b" --quiet --resume >"$tmp/$name.resume" 2>&1 || fail "$name: --resume failed: $(cat "$tmp/$name.resume")"
    echo "  $(head -n 1 "$tmp/$name.resume")"
  fi
  same_h5 "$a" "$b" "$tmp/$name.diff" ||
    fail "$name: resumed output differs from the uninterrupted one: $(head -n 4 "$tmp/$name.diff")"
  [[ -e "${b%.h5}.checkpoint.h5" ]] || fail "$name: no continuation checkpoint kept after a complete run"
}

killed_and_resumed kill-production "$tmp/liquid.toml" KILL
killed_and_resumed kill-calibration "$tmp/calibrated.toml" KILL
killed_and_resumed term-production "$tmp/liquid.toml" TERM

# A foreign checkpoint (a run file, not a checkpoint) is refused: exit 2, one line, no output.
cp "$tmp/kill-production-a.h5" "$tmp/foreign.checkpoint.h5"
"$bin" run "$tmp/liquid.toml" --out "$tmp/foreign.h5" --resume >"$tmp/f.out" 2>"$tmp/f.err"
status=$?
[[ $status -eq 2 ]] || fail "foreign checkpoint: status $status, expected 2"
[[ $(wc -l <"$tmp/f.err") -eq 1 ]] || fail "foreign checkpoint: stderr is not one line"
grep -q -- "--resume" "$tmp/f.err" || fail "foreign checkpoint: the message does not name --resume"
[[ -e "$tmp/foreign.h5" || -e "$tmp/foreign.h5.partial" ]] && fail "foreign checkpoint: output written"
echo "ran: foreign checkpoint -> status $status: $(cat "$tmp/f.err")"

# --resume needs --out.
"$bin" run "$tmp/liquid.toml" --resume >/dev/null 2>"$tmp/n.err"
status=$?
[[ $status -eq 2 ]] || fail "--resume without --out: status $status, expected 2"
echo "ran: --resume without --out -> status $status: $(cat "$tmp/n.err")"

echo "$failures failures"
[[ $failures -eq 0 ]]
