#!/usr/bin/env bash
# Command-line behaviour of `granudiff run` on bad input and on runs that go unstable.
# Usage (from CTest): bash cli_bad_input.sh GRANUDIFF_BINARY SOURCE_DIR
#
# Bad input: exit status exactly 2, stderr exactly one line naming the key and the value,
# nothing on stdout, and no output file (x.h5 or x.h5.partial) left behind.
# Unstable run: exit status exactly 3, one line on stderr, no output file.
# A good run: status 0, a readable HDF5 file, no partial file.
set -uo pipefail

source "$(dirname "$0")/harness.sh" cli_bad_input.sh "$@"
two="$src/studies/scenes/two-disk.toml"
cases=0

# run_case NAME EXPECTED_STATUS "needle1|needle2|..." -- ARGS...
# Runs `granudiff run ARGS... --out DIR/x.h5` in a fresh DIR and checks status, stderr (one
# line containing every needle, as fixed strings), stdout (empty) and that no file is left.
run_case() {
  local name=$1 want=$2 needles=$3
  shift 4
  cases=$((cases + 1))
  local dir="$tmp/case$cases"
  mkdir -p "$dir"
  "$bin" run "$@" --out "$dir/x.h5" >"$dir/stdout" 2>"$dir/stderr"
  check_refusal "$name" "$want" $? "$needles" "$dir"
}

# Scene files for the cases that --set cannot express.
grep -v '^steps' "$two" >"$tmp/no-steps.toml"
grep -q '^steps' "$tmp/no-steps.toml" && fail "setup: could not remove run.steps"
printf '[system\nn = 2\n' >"$tmp/syntax.toml"

# Bad input: status 2.
run_case "unknown key" 2 "contact.friction|0.25|unknown key" -- "$two" --set contact.friction=0.25
run_case "unknown section" 2 "[walls]|unknown section" -- "$two" --set walls.k=1
run_case "missing value" 2 "run.steps|(missing)" -- "$tmp/no-steps.toml"
run_case "missing agitation.Gamma" 2 "agitation.Gamma|(missing)" -- "$two" --set agitation.gamma=1
run_case "wrong type" 2 "system.n|2.5|integer" -- "$two" --set system.n=2.5
run_case "kn <= 0" 2 "contact.kn|-1|> 0" -- "$two" --set contact.kn=-1
run_case "kn = 0" 2 "contact.kn = 0|> 0" -- "$two" --set contact.kn=0
run_case "mu < 0" 2 "contact.mu|-0.5|>= 0" -- "$two" --set contact.mu=-0.5
run_case "dt <= 0" 2 "integrator.dt = 0|> 0" -- "$two" --set integrator.dt=0
run_case "radius <= 0" 2 "system.radii[1] = 0|> 0" -- "$two" --set 'system.radii=[0.5,0.0]'
run_case "n < 2" 2 "system.n = 1|>= 2" -- "$two" --set system.n=1
run_case "overlapping initial positions" 2 "initial.position|overlap by 0.7" -- \
  "$two" --set 'initial.position=[[4.0,5.0],[4.5,5.0]]'
run_case "out-of-box position" 2 "initial.position[0]|11.0|must lie in the box" -- \
  "$two" --set 'initial.position=[[11.0,5.0],[5.3,5.0]]'
run_case "box too small (area)" 2 "system.box|1.6|too small" -- \
  "$two" --set 'system.box=[1.6,1.6]' --set 'initial.position=[[0.4,0.8],[1.2,0.8]]'
run_case "box too small (periodic side)" 2 "system.box|2.5|too small|periodic side" -- \
  "$two" --set system.periodic=true --set 'system.box=[2.5,10.0]' \
  --set 'initial.position=[[1.0,3.0],[1.0,7.0]]'
run_case "unknown stepper" 2 "integrator.stepper|rk99|must be one of|verlet" -- \
  "$two" --set integrator.stepper=rk99
run_case "malformed --set" 2 "--set|contact.mu|section.key=VALUE" -- "$two" --set contact.mu
run_case "nonexistent scene file" 2 "$tmp/none.toml|cannot be read" -- "$tmp/none.toml"
run_case "TOML syntax error" 2 "$tmp/syntax.toml|syntax error|line 1" -- "$tmp/syntax.toml"
# An output directory that does not exist is bad input too (checked before the run starts).
cases=$((cases + 1))
"$bin" run "$two" --out "$tmp/no/such/dir/x.h5" >"$tmp/o.out" 2>"$tmp/o.err"
status=$?
[[ $status -eq 2 ]] || fail "--out in a missing directory: exit status $status, expected 2"
grep -qF -- "--out" "$tmp/o.err" || fail "--out in a missing directory: stderr does not name --out"
[[ -s "$tmp/o.out" ]] && fail "--out in a missing directory: stdout not empty"

# Scene edits and value rules.
run_case "non-integral float for an integer key" 2 "run.steps = 1.5|must be an integer" -- \
  "$two" --set run.steps=1.5
run_case "ARKODE option with another stepper" 2 \
  "integrator.adaptive = true|applies to integrator.stepper = \"arkode\" only" -- \
  "$two" --set integrator.adaptive=true
run_case "radii in the wrong order" 2 "system.radii|must be [small, large]" -- \
  "$two" --set 'system.radii=[0.7,0.5]'
run_case "--unset of an unknown key" 2 "--unset = contact.friction|unknown key" -- \
  "$two" --unset contact.friction
run_case "--unset of a required key" 2 "run.steps = (missing)" -- "$two" --unset run.steps
run_case "--set then --unset, in order" 2 "run.steps = (missing)" -- \
  "$two" --set run.steps=5 --unset run.steps
run_case "a --set does not replace the other of an exclusive pair" 2 \
  "agitation.temperature|exactly one|agitation.Gamma = 1|--unset" -- \
  "$two" --set agitation.temperature=1.0 --set agitation.Gamma=1.0 --set run.seed=1

# --out must name a file in an existing directory, for every command: status 2, one line naming
# --out, nothing on stdout, nothing written (no FILE.partial beside it, nothing in it).
demo="$src/studies/scenes/agitated.toml"
for command in run prepare jam; do
  scene=$two
  [[ $command != run ]] && scene=$demo
  for kind in directory parent; do
    cases=$((cases + 1))
    dir="$tmp/out-$command-$kind"
    mkdir -p "$dir/d"
    out="$dir/d"
    [[ $kind == parent ]] && out="$dir/no/such/x.h5"
    "$bin" "$command" "$scene" --set system.n=64 --out "$out" >"$dir/stdout" 2>"$dir/stderr"
    status=$?
    name="$command --out ($kind)"
    [[ $status -eq 2 ]] || fail "$name: exit status $status, expected 2"
    [[ $(wc -l <"$dir/stderr") -eq 1 ]] || fail "$name: stderr is not one line: $(cat "$dir/stderr")"
    grep -qF -- "--out = $out" "$dir/stderr" || fail "$name: stderr does not name --out"
    [[ -s "$dir/stdout" ]] && fail "$name: stdout not empty"
    left=$(find "$dir" -mindepth 1 -not -name stdout -not -name stderr -not -path "$dir/d")
    [[ -n $left ]] && fail "$name: left behind: $left"
    echo "ran: $name -> status $status: $(head -n 1 "$dir/stderr")"
  done
done

# granudiff keys and --version: status 0, generated from the declarations.
cases=$((cases + 1))
"$bin" keys >"$tmp/keys.out" 2>"$tmp/keys.err" || fail "keys: exit status $?"
for needle in "[system]" "[agitation]" "calibration_block" "Gamma_from" "[integrator]" "rtol" \
  "checkpoint_every" "equilibrate" "[jam]" "phi_max"; do
  grep -qF -- "$needle" "$tmp/keys.out" || fail "keys: does not list '$needle'"
done
cases=$((cases + 1))
version=$("$bin" --version 2>&1)
status=$?
[[ $status -eq 0 ]] || fail "--version: exit status $status"
[[ $version =~ ^granudiff\ [0-9]+\.[0-9]+\.[0-9]+\ \(git\ [0-9a-z]+\)$ ]] ||
  fail "--version: unexpected: $version"
echo "ran: keys, --version -> $version"

# Unstable runs: status 3. Two disks approaching at 20 overlap by 0.75 (R_i + R_j) after one
# step of 0.05; the agitated packing at dt = 0.01 overlaps beyond 0.2 within 100 steps.
run_case "unstable two-disk run (checked every step)" 3 "unstable" -- \
  "$two" --set integrator.dt=0.05 --set 'initial.velocity=[[10.0,0.0],[-10.0,0.0]]' \
  --set run.check_every=1
run_case "unstable two-disk run (default checks)" 3 "unstable" -- \
  "$two" --set integrator.dt=0.05 --set 'initial.velocity=[[10.0,0.0],[-10.0,0.0]]'
printf '[system]\nn = 200\nbox = [16.12, 28.84]\n[agitation]\nGamma = 6.0\n[initial]\nplacement = "random"\n[run]\nsteps = 1000\nseed = 20261213\n' >"$tmp/agitated-random.toml"
run_case "unstable agitated run" 3 "unstable|integrator.dt" -- \
  "$tmp/agitated-random.toml" --set integrator.dt=0.01

# A good run: status 0, summary on stdout, nothing on stderr, a readable HDF5 file.
cases=$((cases + 1))
good="$tmp/good"
mkdir -p "$good"
"$bin" run "$two" --out "$good/x.h5" >"$good/stdout" 2>"$good/stderr"
status=$?
[[ $status -eq 0 ]] || fail "two-disk run: exit status $status, expected 0: $(cat "$good/stderr")"
[[ -s "$good/stderr" ]] && fail "two-disk run: stderr not empty: $(head -c 200 "$good/stderr")"
grep -q "temperature" "$good/stdout" || fail "two-disk run: no summary on stdout"
[[ -s "$good/x.h5" ]] || fail "two-disk run: x.h5 missing or empty"
[[ -e "$good/x.h5.partial" ]] && fail "two-disk run: x.h5.partial left behind"
if command -v h5dump >/dev/null 2>&1; then
  h5dump -H "$good/x.h5" >"$good/dump" 2>&1 || fail "two-disk run: h5dump -H cannot read x.h5"
  for name in parameters trajectory summary; do
    grep -q "GROUP \"/\?$name\"" "$good/dump" || fail "two-disk run: no group $name in x.h5"
  done
  echo "checked x.h5 with h5dump -H"
elif /usr/bin/python3 -c "import h5py" >/dev/null 2>&1; then
  # 20000 steps with a frame every 100, plus the initial frame: 201 frames of 2 disks.
  /usr/bin/python3 - "$good/x.h5" <<'EOF' || fail "two-disk run: x.h5 content is not as expected"
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    assert f["trajectory/position"].shape == (201, 2, 2), f["trajectory/position"].shape
    assert f["trajectory/time"].shape == (201,)
    assert f["parameters"].attrs["contact.kn"] == 2e5
    assert "temperature" in f["summary"].attrs
EOF
  echo "checked x.h5 with h5py"
else
  echo "neither h5dump nor h5py: checked only that x.h5 is non-empty"
fi

echo "$cases cases, $failures failures"
[[ $failures -eq 0 ]]
