#!/usr/bin/env bash
# Thread-count independence (README "Threads"). Usage (from CTest): bash cli_threads.sh GRANUDIFF SOURCE_DIR
#
# Reference: the same run on one thread. For every stepper, a short agitated run from a jammed
# packing (N = 500, frictional, damped, every observer on) made on 2 and on 3 threads
# (--threads) must be equal to the one-thread run bit for bit: every dataset and attribute
# (h5diff, exact), except the wall-clock group /timing and the root attributes `threads` and
# `threads_reason`, which must say how many and why.
#
# The choice of the count (src/core/threads.hpp): --threads N wins, then OMP_NUM_THREADS, then
# auto, which takes one thread below 100000 disks; a bad --threads exits 2 with one line.
set -uo pipefail

source "$(dirname "$0")/harness.sh" cli_threads.sh "$@"
# The suite runs tests side by side on few cores: spinning waits would stall the 2-thread runs
# (README "Threads"). The bits do not depend on the wait policy.
export OMP_WAIT_POLICY=passive

cat >"$tmp/scene.toml" <<'TOML'
[system]
n = 500
phi = 0.83
[contact]
kn = 2e5
kt = 2e5
mu = 0.1
gamma_n = 5.0
[agitation]
gamma = 1.0
Gamma = 8.0
[prepare]
phi_initial = 0.4
[integrator]
dt = 5e-4
[run]
steps = 400
seed = 5
trajectory_every = 100
observers = ["thermo", "displacement", "pdf", "traces", "fields"]
TOML

OMP_NUM_THREADS=2 "$bin" prepare "$tmp/scene.toml" --out "$tmp/packing.h5" >"$tmp/prepare.out" 2>&1 ||
  fail "prepare failed: $(tail -n 2 "$tmp/prepare.out")"

root_attributes() { # FILE: the root attributes, one "name value" per line
  /usr/bin/python3 -c 'import h5py, sys
f = h5py.File(sys.argv[1], "r")
for k in sorted(f.attrs): print(k, f.attrs[k])' "$1"
}

attribute() { root_attributes "$1" | grep "^$2 " | cut -d' ' -f2-; }

for stepper in verlet heun euler baoab gjf arkode; do
  for threads in 1 2 3; do
    "$bin" run "$tmp/scene.toml" --set initial.from="$tmp/packing.h5" --threads $threads \
      --set integrator.stepper="\"$stepper\"" --out "$tmp/$stepper-$threads.h5" >"$tmp/$stepper-$threads.out" 2>&1 ||
      fail "$stepper on $threads threads: the run failed: $(tail -n 2 "$tmp/$stepper-$threads.out")"
    grep -q "$threads thread" "$tmp/$stepper-$threads.out" ||
      fail "$stepper on $threads threads: the summary does not print the thread count"
  done
  a="$tmp/$stepper-1.h5"
  for threads in 2 3; do
    b="$tmp/$stepper-$threads.h5"
    [[ -e $a && -e $b ]] || continue
    h5diff --exclude-path /timing --exclude-attribute / "$a" "$b" >"$tmp/$stepper.diff" 2>&1 ||
      fail "$stepper: $threads threads differ from 1: $(head -n 4 "$tmp/$stepper.diff")"
    diff <(root_attributes "$a" | grep -v '^threads') <(root_attributes "$b" | grep -v '^threads') >/dev/null ||
      fail "$stepper: root attributes differ"
    [[ $(attribute "$b" threads) == "$threads" ]] || fail "$stepper: threads attribute is not $threads"
    [[ $(attribute "$b" threads_reason) == "--threads $threads" ]] ||
      fail "$stepper: threads_reason is '$(attribute "$b" threads_reason)', not '--threads $threads'"
    echo "ran: $stepper, 1 vs $threads threads: $(grep -c . "$tmp/$stepper.diff") diff lines"
  done
  [[ $(attribute "$a" threads) == 1 ]] || fail "$stepper: threads attribute is not 1"
done

# The choice without --threads: auto (one thread for 500 disks), OMP_NUM_THREADS when set.
short=(--set initial.from="$tmp/packing.h5" --set run.steps=10 --set 'run.observers=["thermo"]')
(unset OMP_NUM_THREADS; "$bin" run "$tmp/scene.toml" "${short[@]}" --out "$tmp/auto.h5" >/dev/null 2>&1) ||
  fail "the auto run failed"
[[ $(attribute "$tmp/auto.h5" threads) == 1 ]] || fail "auto at 500 disks: $(attribute "$tmp/auto.h5" threads) threads, not 1"
[[ $(attribute "$tmp/auto.h5" threads_reason) == "auto: 500 disks < 100000" ]] ||
  fail "auto at 500 disks: reason '$(attribute "$tmp/auto.h5" threads_reason)'"
OMP_NUM_THREADS=2 "$bin" run "$tmp/scene.toml" "${short[@]}" --out "$tmp/env.h5" >/dev/null 2>&1 || fail "the OMP_NUM_THREADS run failed"
[[ $(attribute "$tmp/env.h5" threads) == 2 && $(attribute "$tmp/env.h5" threads_reason) == "OMP_NUM_THREADS=2" ]] ||
  fail "OMP_NUM_THREADS=2: $(attribute "$tmp/env.h5" threads) threads, reason '$(attribute "$tmp/env.h5" threads_reason)'"
OMP_NUM_THREADS=2 "$bin" run "$tmp/scene.toml" "${short[@]}" --threads 3 --out "$tmp/both.h5" >/dev/null 2>&1 || fail "the --threads 3 run failed"
[[ $(attribute "$tmp/both.h5" threads) == 3 ]] || fail "--threads 3 under OMP_NUM_THREADS=2: $(attribute "$tmp/both.h5" threads) threads"
echo "ran: auto -> $(attribute "$tmp/auto.h5" threads_reason); env -> $(attribute "$tmp/env.h5" threads_reason)"

# A bad --threads: exit 2, one line naming --threads and the value, nothing written.
for bad in 0 -1 two 2.5 2000; do
  "$bin" run "$tmp/scene.toml" "${short[@]}" --threads "$bad" --out "$tmp/bad.h5" >/dev/null 2>"$tmp/bad.err"
  status=$?
  [[ $status -eq 2 && $(wc -l <"$tmp/bad.err") -eq 1 ]] && grep -q -- "--threads.*$bad" "$tmp/bad.err" ||
    fail "--threads $bad: status $status, message $(cat "$tmp/bad.err")"
  [[ ! -e $tmp/bad.h5 ]] || fail "--threads $bad: an output was written"
done
echo "ran: --threads $bad -> $(cat "$tmp/bad.err")"

echo "$failures failures"
[[ $failures -eq 0 ]]
