#!/usr/bin/env bash
# Thread-count independence (README "Threads"). Usage (from CTest): bash cli_threads.sh GRANUDIFF SOURCE_DIR
#
# Reference: the same run on one thread. For every stepper, a short agitated run from a jammed
# packing (N = 500, frictional, damped, every observer on) made with OMP_NUM_THREADS=2 must be
# equal to the OMP_NUM_THREADS=1 run bit for bit: every dataset and attribute (h5diff, exact),
# except the wall-clock group /timing and the root attribute `threads`, which must say 1 and 2.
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
TOML

OMP_NUM_THREADS=2 "$bin" prepare "$tmp/scene.toml" --out "$tmp/packing.h5" >"$tmp/prepare.out" 2>&1 ||
  fail "prepare failed: $(tail -n 2 "$tmp/prepare.out")"

root_attributes() { # FILE: the root attributes, one "name value" per line
  /usr/bin/python3 -c 'import h5py, sys
f = h5py.File(sys.argv[1], "r")
for k in sorted(f.attrs): print(k, f.attrs[k])' "$1"
}

for stepper in verlet heun euler baoab gjf arkode; do
  for threads in 1 2; do
    OMP_NUM_THREADS=$threads "$bin" run "$tmp/scene.toml" --set initial.from="$tmp/packing.h5" \
      --set integrator.stepper="\"$stepper\"" --out "$tmp/$stepper-$threads.h5" >"$tmp/$stepper-$threads.out" 2>&1 ||
      fail "$stepper on $threads threads: the run failed: $(tail -n 2 "$tmp/$stepper-$threads.out")"
    grep -q "$threads threads" "$tmp/$stepper-$threads.out" ||
      fail "$stepper on $threads threads: the summary does not print the thread count"
  done
  a="$tmp/$stepper-1.h5" b="$tmp/$stepper-2.h5"
  [[ -e $a && -e $b ]] || continue
  h5diff --exclude-path /timing --exclude-attribute / "$a" "$b" >"$tmp/$stepper.diff" 2>&1 ||
    fail "$stepper: 2 threads differ from 1: $(head -n 4 "$tmp/$stepper.diff")"
  diff <(root_attributes "$a" | grep -v '^threads ') <(root_attributes "$b" | grep -v '^threads ') >/dev/null ||
    fail "$stepper: root attributes differ"
  [[ $(root_attributes "$a" | grep '^threads ') == "threads 1" ]] || fail "$stepper: threads attribute is not 1"
  [[ $(root_attributes "$b" | grep '^threads ') == "threads 2" ]] || fail "$stepper: threads attribute is not 2"
  echo "ran: $stepper, 1 vs 2 threads: $(grep -c . "$tmp/$stepper.diff") diff lines"
done

echo "$failures failures"
[[ $failures -eq 0 ]]
