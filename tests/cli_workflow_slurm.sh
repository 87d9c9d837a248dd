#!/usr/bin/env bash
# The production workflow on a real one-node SLURM cluster started here (README "Sweeps:
# Snakemake on local cores or SLURM"). Usage (from CTest): bash cli_workflow_slurm.sh GRANUDIFF SOURCE_DIR
#
# The test writes a slurm.conf into its temporary directory (this host as the one node, 2 CPUs,
# proctrack/linuxproc, task/none, its own ports, state, spool, logs and pid files there), starts
# munged with its own key and socket, then slurmctld and slurmd, and waits until sinfo shows the
# node idle. The reduced sweep runs through it with the profile studies/production/slurm
# (sbatch, status.py); one run ($victim) is cancelled with scancel (found by its job name) once
# it has a checkpoint, and the workflow is started again. References: the same reduced sweep
# with --cores 2, equal file for file (h5diff, exact, /timing aside); the victim says "resumed
# from"; tests/workflow_checks.py with every leg a SLURM job (numeric ids, two for the victim).
# The daemons it started are stopped by their pids on exit. Not root: skipped (77) with the
# reason; as root, daemons that do not start fail the test with the reason.
set -uo pipefail

source "$(dirname "$0")/harness.sh" cli_workflow_slurm.sh "$@"
source "$(dirname "$0")/workflow_harness.sh"

if [[ $(id -u) -ne 0 ]]; then
  echo "SKIPPED: a private SLURM cluster needs root (slurmd runs jobs as their users)"
  exit 77
fi
for tool in munged mungekey slurmctld slurmd sbatch squeue scancel sinfo scontrol; do
  command -v "$tool" >/dev/null || {
    echo "FAIL: $tool is missing (scripts/setup installs munge and slurm-wlm)"
    exit 1
  }
done

cluster=$tmp/cluster
mkdir -p "$cluster"/{munge,state,spool}
chmod 700 "$cluster/munge"
daemons=()
stop_daemons() {
  local ids pid
  # jobs left by a failed check: only those of our own controller (never another cluster's)
  if [[ -n ${ctld_pid:-} ]]; then
    ids=$(squeue -h -o %i 2>/dev/null) && [[ -n $ids ]] && scancel $ids 2>/dev/null && sleep 2
  fi
  for pid in "${daemons[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${daemons[@]}"; do wait "$pid" 2>/dev/null; done
  rm -rf "$tmp"
}
trap stop_daemons EXIT
started=$SECONDS

# munged, in the foreground (-F) so that its pid is ours; --force (-f) lets its socket live in
# the private (mode 700) temporary directory: every client here is root.
mungekey -c -k "$cluster/munge/munge.key" && chmod 400 "$cluster/munge/munge.key"
socket=$cluster/munge/munge.socket
munged -F -f --key-file="$cluster/munge/munge.key" --socket="$socket" \
  --pid-file="$cluster/munge/munged.pid" --log-file="$cluster/munge/munged.log" \
  --seed-file="$cluster/munge/munged.seed" 2>>"$cluster/munge/munged.err" &
daemons+=($!)
wait_for "$socket" 10 || {
  echo "FAIL: munged did not start: $(tail -n 3 "$cluster/munge/munged.log" "$cluster/munge/munged.err")"
  exit 1
}

node=$(hostname -s)
port=$((20000 + RANDOM % 20000))
if command -v ss >/dev/null; then  # two free ports in a row (slurmctld, slurmd)
  while ss -Hltn | awk '{print $4}' | grep -Eq ":($port|$((port + 1)))\$"; do
    port=$((20000 + RANDOM % 20000))
  done
fi
export SLURM_CONF=$cluster/slurm.conf
cat >"$SLURM_CONF" <<CONF
ClusterName=granudifftest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$cluster/state
SlurmdSpoolDir=$cluster/spool
SlurmctldPidFile=$cluster/slurmctld.pid
SlurmdPidFile=$cluster/slurmd.pid
SlurmctldLogFile=$cluster/slurmctld.log
SlurmdLogFile=$cluster/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MinJobAge=600
KillWait=10
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 RealMemory=4000 State=UNKNOWN
PartitionName=granudifftest Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -D -f "$SLURM_CONF" >>"$cluster/slurmctld.err" 2>&1 &
ctld_pid=$!
daemons+=($ctld_pid)
slurmd -D -f "$SLURM_CONF" >>"$cluster/slurmd.err" 2>&1 &
daemons+=($!)
for ((i = 0; i < 60; i++)); do
  [[ $(sinfo -h -o %t 2>/dev/null) == idle ]] && break
  sleep 1
done
if [[ $(sinfo -h -o %t 2>/dev/null) != idle ]]; then
  echo "FAIL: the SLURM node is not idle after 60 s: $(sinfo 2>&1 | tail -n 2)"
  tail -n 5 "$cluster"/slurmctld.log "$cluster"/slurmd.log "$cluster"/*.err 2>/dev/null
  exit 1
fi
echo "SLURM node $node idle after $((SECONDS - started)) s (ports $port, $((port + 1)))"

# The reference: the same sweep on local cores.
sweep "$tmp/local" --cores 2 >"$tmp/local.out" 2>&1 || fail "the local sweep failed: $(tail -n 20 "$tmp/local.out")"
echo "local sweep done after $((SECONDS - started)) s"

# Through SLURM; the victim is cancelled once it has a checkpoint. CI=true: Snakemake 7.21 then
# asks for the jobs' states every second instead of every 10 s (its executors' sleep(); it
# reads CI for nothing else).
export CI=true
profile=(--profile "$workflow/slurm" --jobs 2)
start_sweep "$tmp/slurm" "$tmp/slurm.out" "${profile[@]}"
job=""
if wait_for "$tmp/slurm/runs/$victim.checkpoint.h5" 180 "$sweep_pid"; then
  job=$(squeue -h --name="gd.run.$victim" -o %i)
  [[ -n $job ]] && scancel "$job"
  echo "scancel $job (gd.run.$victim) after $((SECONDS - started)) s"
fi
[[ -n $job ]] || fail "no checkpoint or no SLURM job of $victim to cancel: $(tail -n 5 "$tmp/slurm.out")"
wait "$sweep_pid"
status=$?
[[ $status -ne 0 ]] || fail "the sweep with a cancelled job exited 0"
[[ -e $tmp/slurm/runs/$victim.h5 ]] && fail "$victim finished before scancel (make it longer)"
grep -c "^gd\." <(squeue -h -o %j) >/dev/null && fail "jobs left in the queue: $(squeue -h)"

sweep "$tmp/slurm" "${profile[@]}" --rerun-incomplete >"$tmp/rerun.out" 2>&1 ||
  fail "the rerun through SLURM failed: $(tail -n 20 "$tmp/rerun.out")"
echo "SLURM sweep completed after $((SECONDS - started)) s"
check_resumed "$tmp/slurm"
grep -q "^host" "$tmp/slurm/runs/$victim.legs.tsv" && cut -f 2,3 "$tmp/slurm/runs/$victim.legs.tsv" |
  sed 's/^/  legs of the victim (job, exit): /'
[[ $(grep -c . "$tmp/slurm/runs/$victim.legs.tsv") -eq 3 ]] || fail "$victim: not two legs in its ledger"
for rule in prepare calibrate run; do
  n=$(find "$tmp/slurm/logs/slurm" -name "$rule.*.out" | wc -l)
  [[ $n -gt 0 ]] || fail "no $rule job ran through SLURM"
  echo "$n $rule jobs ran through SLURM"
done

same_files "$tmp/local" "$tmp/slurm"
check_results "$tmp/slurm" "[0-9]+"

echo "$((SECONDS - started)) s"
echo "$failures failures"
[[ $failures -eq 0 ]]
