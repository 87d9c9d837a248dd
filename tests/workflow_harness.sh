# Shared part of the workflow tests (tests/cli_workflow_local.sh, cli_workflow_slurm.sh), sourced
# after harness.sh: the reduced sweep of studies/production (config-reduced.yaml) and the checks
# both tests make on its results.
workflow=$src/studies/production
reduced=$workflow/config-reduced.yaml
export GRANUDIFF=$(realpath "$bin")  # the workflow runs in its own directory
# The run the tests interrupt: a long one of the reduced sweep (phi 0.75 runs longest).
victim=phi0.75_T2.08_seed2

if ! command -v snakemake >/dev/null; then
  echo "SKIPPED: snakemake is not installed (scripts/setup installs it)"
  exit 77
fi

# sweep DIR SNAKEMAKE_OPTIONS...: the reduced sweep into DIR.
sweep() {
  local dir=$1
  shift
  mkdir -p "$dir"
  snakemake -s "$workflow/Snakefile" -d "$dir" --configfile "$reduced" "$@"
}

# start_sweep DIR LOG OPTIONS...: sweep in the background, in a process group of its own whose
# id is left in sweep_pid (the group leader).
start_sweep() {
  local dir=$1 log=$2
  shift 2
  mkdir -p "$dir"
  setsid snakemake -s "$workflow/Snakefile" -d "$dir" --configfile "$reduced" "$@" >"$log" 2>&1 &
  sweep_pid=$!
}

# wait_for FILE SECONDS [PID]: until FILE exists; 1 if it did not within SECONDS (or PID ended).
wait_for() {
  local i
  for ((i = 0; i < $2 * 10; i++)); do
    [[ -e $1 ]] && return 0
    [[ -n ${3:-} ]] && ! kill -0 "$3" 2>/dev/null && return 1
    sleep 0.1
  done
  return 1
}

# same_files A B: every file the sweep made in A (packings, calibrations, runs) equals its twin
# in B dataset for dataset and attribute for attribute (h5diff, exact; /timing, the wall
# clock, aside): the binary is deterministic per seed (README "Threads").
same_files() {
  local a=$1 b=$2 f n=0
  shopt -s nullglob
  for f in "$a"/packings/*.h5 "$a"/calibration/*.h5 "$a"/runs/*.h5; do
    [[ $f == *.checkpoint.h5 ]] && continue
    n=$((n + 1))
    local twin=$b/${f#"$a"/}
    h5diff --exclude-path /timing "$f" "$twin" >"$tmp/h5diff.out" 2>&1 ||
      fail "${f#"$a"/} differs between $(basename "$a") and $(basename "$b"): $(head -n 3 "$tmp/h5diff.out")"
  done
  shopt -u nullglob
  [[ $n -gt 0 ]] || fail "no files to compare in $a"
  echo "compared $n files of $(basename "$a") and $(basename "$b") (h5diff, exact, /timing aside)"
}

# check_results DIR LEGS_RE: the sweep's outputs, checked against their inputs with
# tests/workflow_checks.py (which names its references); every leg's SLURM job id must match
# LEGS_RE ("-" outside SLURM).
check_results() {
  /usr/bin/python3 "$src/tests/workflow_checks.py" "$1" "$2" "$("$bin" --version)" ||
    fail "the sweep's results in $(basename "$1") fail their checks"
}

# check_resumed DIR: the interrupted run continued from its checkpoint.
check_resumed() {
  grep -q "resumed from" "$1/logs/run/$victim.log" ||
    fail "$victim did not resume from its checkpoint: $(tail -n 3 "$1/logs/run/$victim.log")"
  grep "resumed from" "$1/logs/run/$victim.log" | sed 's/^/  /'
  [[ -e $1/runs/$victim.checkpoint.h5 ]] || fail "$victim: no continuation checkpoint kept after the complete run"
}
