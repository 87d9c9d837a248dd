#!/usr/bin/python3
"""One leg of a run job: runs the command and appends a line to the run's ledger.

  leg.py LEGS.tsv OUT.h5 -- granudiff run ... --out OUT.h5 --resume

A job killed and restarted (--rerun-incomplete) runs several legs of the same run, each going
on from the checkpoint. The ledger LEGS.tsv has one line per leg: host, the SLURM job id
(SLURM_JOB_ID, "-" outside SLURM), the exit status and the leg's CPU seconds (the command's
user + system time). A leg that finds neither OUT.h5 nor its checkpoint starts the run afresh,
so it starts the ledger afresh too. SIGTERM and SIGINT are passed on to the command (which then
writes its checkpoint) and the leg is recorded; a leg killed with SIGKILL leaves no line, so the
CPU seconds of such legs are missing from the sum.
"""
import os
import resource
import signal
import socket
import subprocess
import sys

FIELDS = ["host", "slurm_job_id", "status", "cpu_seconds"]


def main():
    legs, out = sys.argv[1], sys.argv[2]
    if sys.argv[3] != "--" or len(sys.argv) < 5:
        sys.exit("usage: leg.py LEGS.tsv OUT.h5 -- COMMAND...")
    command = sys.argv[4:]
    checkpoint = out[:-3] + ".checkpoint.h5" if out.endswith(".h5") else out + ".checkpoint.h5"
    if not os.path.exists(out) and not os.path.exists(checkpoint) and os.path.exists(legs):
        os.remove(legs)
    child = subprocess.Popen(command)
    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, lambda s, _f: child.send_signal(s))
    status = child.wait()
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    new = not os.path.exists(legs)
    with open(legs, "a") as fh:
        if new:
            fh.write("\t".join(FIELDS) + "\n")
        fh.write(f"{socket.gethostname()}\t{os.environ.get('SLURM_JOB_ID', '-')}\t{status}\t"
                 f"{usage.ru_utime + usage.ru_stime:.2f}\n")
    sys.exit(status if status >= 0 else 128 - status)


if __name__ == "__main__":
    main()
