# Snakemake profile: the sweep submitted to SLURM through the generic cluster mode
# (README "Sweeps: Snakemake on local cores or SLURM"). Use: snakemake ... --profile studies/production/slurm
# Each job is one sbatch job of one task and one CPU; its stdout/stderr go to
# logs/slurm/<rule>.<stem>.<jobid>.out in the working directory. On a real cluster add the
# account and partition here (e.g. --account=ACC --partition=NAME) and size the resources below.
cluster: >-
  sbatch --parsable --job-name=gd.{rule}.{params.stem}
  --ntasks=1 --cpus-per-task={threads} --mem={resources.mem_mb} --time={resources.runtime}
  --output=logs/slurm/{rule}.{params.stem}.%j.out
cluster-status: status.py        # reads scontrol / squeue (sacct when there is accounting)
cluster-cancel: scancel          # Ctrl-C on snakemake cancels its jobs
jobs: 100                        # jobs queued or running at once
latency-wait: 60                 # shared file systems may show outputs late
max-status-checks-per-second: 2
rerun-incomplete: true           # a killed run goes on from its checkpoint (it passes --resume)
keep-going: true                 # one failed state point does not stop the others
# Per-rule resources: runtime in minutes (sbatch --time), memory in MB (sbatch --mem).
# runtime of run: the longest run of config.yaml (phi 0.80, 1.6e7 steps of N = 1000) with
# room; a job hitting it is killed (SIGTERM first: the run writes a checkpoint) and the next
# snakemake start resumes it.
default-resources:
  - mem_mb=500
  - runtime=30
set-resources:
  - calibrate:runtime=240
  - run:runtime=1440
  - run:mem_mb=1000
