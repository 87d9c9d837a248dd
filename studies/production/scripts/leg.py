#!/usr/bin/python3
"""One leg of a run job: runs the command and appends a line to the run's ledger.

  leg.py LEGS.tsv OUT.h5 -- granudiff run ... --out OUT.h5 --resume

The command is run as given, through the granudiff package (granudiff.execute: the binary's
stdout and stderr passed on, signals forwarded), so the Snakefile's command line is the
binary's.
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
import socket
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                "python"))
import granudiff  # noqa: E402

FIELDS = ["host", "slurm_job_id", "status", "cpu_seconds"]


def main():
    legs, out = sys.argv[1], sys.argv[2]
    if sys.argv[3] != "--" or len(sys.argv) < 5:
        sys.exit("usage: leg.py LEGS.tsv OUT.h5 -- COMMAND...")
    command = sys.argv[4:]
    checkpoint = out[:-3] + ".checkpoint.h5" if out.endswith(".h5") else out + ".checkpoint.h5"
    if not os.path.exists(out) and not os.path.exists(checkpoint) and os.path.exists(legs):
        os.remove(legs)
    status = granudiff.execute(command, quiet=False, forward_signals=True).returncode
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
