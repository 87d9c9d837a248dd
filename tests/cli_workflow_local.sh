#!/usr/bin/env bash
# The production workflow end to end on local cores, killed and resumed (README "Sweeps:
# Snakemake on local cores or SLURM"). Usage (from CTest): bash cli_workflow_local.sh GRANUDIFF SOURCE_DIR
#
# The reduced sweep (studies/production/config-reduced.yaml: 2 phi x 2 T x 2 seeds, N = 64) runs
# with --cores 2; the whole snakemake process group is killed with SIGKILL while one run
# ($victim) is in production with a checkpoint written, then the workflow is started again
# (--unlock, then --rerun-incomplete). References: the victim must say "resumed from" and equal,
# with its packing and calibration, the same target made uninterrupted in a fresh directory
# (h5diff, exact, /timing aside); the results pass tests/workflow_checks.py with every leg
# outside SLURM. Skipped (77) without snakemake.
set -uo pipefail

source "$(dirname "$0")/harness.sh" cli_workflow_local.sh "$@"
source "$(dirname "$0")/workflow_harness.sh"

started=$SECONDS
start_sweep "$tmp/killed" "$tmp/killed.out" --cores 2
if wait_for "$tmp/killed/runs/$victim.checkpoint.h5" 120 "$sweep_pid"; then
  kill -KILL -- "-$sweep_pid"
  echo "killed the snakemake process group after $((SECONDS - started)) s, $victim checkpointed"
else
  fail "$victim wrote no checkpoint within 120 s: $(tail -n 5 "$tmp/killed.out")"
fi
wait "$sweep_pid" 2>/dev/null
[[ -e $tmp/killed/runs/$victim.h5 ]] && fail "$victim finished before the kill (make it longer)"

# The restart after a crash: the stale lock first, then the incomplete jobs again.
sweep "$tmp/killed" --unlock >/dev/null 2>&1
sweep "$tmp/killed" --cores 2 --rerun-incomplete >"$tmp/rerun.out" 2>&1 ||
  fail "the rerun failed: $(tail -n 20 "$tmp/rerun.out")"
echo "killed sweep completed after $((SECONDS - started)) s"
check_resumed "$tmp/killed"

# The reference: the victim's chain (prepare, calibrate, run) uninterrupted, in a fresh directory.
sweep "$tmp/reference" --cores 2 "runs/$victim.h5" >"$tmp/reference.out" 2>&1 ||
  fail "the reference run failed: $(tail -n 20 "$tmp/reference.out")"
same_files "$tmp/reference" "$tmp/killed"
check_results "$tmp/killed" "-"

echo "$((SECONDS - started)) s"
echo "$failures failures"
[[ $failures -eq 0 ]]
