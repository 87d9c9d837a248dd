"""Assertions of the study tests (tests/cli_study_*.sh): check() prints each result and records
failures; finish() exits 1 when any failed, so every check runs and all failures are listed."""
import sys

failed = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failed.append(what)


def finish():
    sys.exit(1 if failed else 0)
