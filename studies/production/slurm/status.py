#!/usr/bin/python3
"""Snakemake --cluster-status for SLURM: status.py JOBID prints running, success or failed.

JOBID is what `sbatch --parsable` printed ("ID" or "ID;CLUSTER"). The state comes from
`scontrol show job` (the controller's memory of a job lasts MinJobAge after it ends, 300 s by
default), else from `sacct` where the cluster keeps accounting. A job SLURM no longer knows is
"failed" (a finished job's outputs are then checked again by the next run of the workflow); a
controller that does not answer is "running", so a busy controller never fails a job.
"""
import subprocess
import sys

RUNNING = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED",
           "REQUEUE_HOLD", "REQUEUE_FED", "RESIZING", "SIGNALING", "STAGE_OUT", "STOPPED",
           "RESV_DEL_HOLD", "PREEMPTED"}


def scontrol_state(job):
    p = subprocess.run(["scontrol", "show", "job", "-o", job], capture_output=True, text=True)
    if p.returncode != 0:
        return "unknown" if "Invalid job id" in p.stderr else None
    for field in p.stdout.split():
        if field.startswith("JobState="):
            return field.split("=", 1)[1]
    return None


def sacct_state(job):
    try:
        p = subprocess.run(["sacct", "-j", job, "-X", "-n", "-P", "-o", "State"],
                           capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return None
    lines = p.stdout.split()
    return lines[0].split()[0] if p.returncode == 0 and lines else None


def main():
    job = sys.argv[1].split(";")[0]
    state = scontrol_state(job)
    if state == "unknown":
        state = sacct_state(job)
        if state is None:
            print(f"status.py: SLURM knows no job {job}", file=sys.stderr)
            print("failed")
            return
    if state is None:
        print("running")  # the controller did not answer: ask again later
    elif state == "COMPLETED":
        print("success")
    elif state in RUNNING:
        print("running")
    else:
        print("failed")


if __name__ == "__main__":
    main()
