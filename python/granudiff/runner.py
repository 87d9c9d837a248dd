"""Running the granudiff binary from Python: granudiff.run(scene, set={...}, out=...) -> Run.

One call = one process, `granudiff run SCENE [--unset K]... [--set K=V]... --out OUT [--resume]
[--force] [--quiet]` in the caller's working directory (README "Running a scene"). The --unset
options come before the --set options, so `unset` then `set` replaces a key (the command line
is read in order).
"""
import os
import shutil
import subprocess
import sys
import tempfile

from .run_file import Run

HERE = os.path.dirname(os.path.abspath(__file__))


class RunError(RuntimeError):
    """The binary failed: .returncode (2 bad input, 3 unstable, README "Running a scene"),
    .message (the last line of its stderr), .stderr (all of it), .command."""

    def __init__(self, command, returncode, stderr):
        self.command, self.returncode, self.stderr = command, returncode, stderr
        lines = [line for line in stderr.splitlines() if line.strip()]
        self.message = lines[-1].strip() if lines else "(no message)"
        super().__init__("granudiff exited with status %d: %s" % (returncode, self.message))


def find_binary(binary=None):
    """The granudiff executable: `binary`, else $GRANUDIFF, else build/granudiff of the source
    tree this package sits in, else bin/granudiff of the prefix it is installed in, else
    `granudiff` on PATH."""
    given = os.fspath(binary) if binary is not None else os.environ.get("GRANUDIFF")
    if given:  # a path made absolute now (a bare name is looked up on PATH when run)
        return os.path.abspath(given) if os.sep in given else given
    source_tree = os.path.join(HERE, "..", "..", "build", "granudiff")
    # Installed as PREFIX/lib/python3.X/dist-packages/granudiff (CMakeLists.txt).
    prefix = os.path.join(HERE, "..", "..", "..", "..", "bin", "granudiff")
    for candidate in (source_tree, prefix):
        if os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return os.path.normpath(candidate)
    on_path = shutil.which("granudiff")
    if on_path:
        return on_path
    raise FileNotFoundError("granudiff.run: no granudiff binary: pass binary=, set GRANUDIFF, "
                            "build it (scripts/build) or put it on PATH")


def toml_value(value):
    """A Python value as the TOML text of `--set KEY=VALUE`."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (str, os.PathLike)):
        text = os.fspath(value)
        return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if hasattr(value, "tolist") and not isinstance(value, (int, float)):
        return toml_value(value.tolist())  # numpy scalars and arrays
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value) if value == value and abs(value) != float("inf") else (
            "nan" if value != value else ("inf" if value > 0 else "-inf"))
    raise TypeError("granudiff.run: cannot write %r (%s) as a TOML value"
                    % (value, type(value).__name__))


def command(scene, set=None, unset=None, out=None, resume=False, force=False, binary=None,
            quiet=True):
    """The argument list granudiff.run would execute."""
    cmd = [find_binary(binary), "run", os.fspath(scene)]
    for key in unset or ():
        cmd += ["--unset", key]
    pairs = set.items() if hasattr(set, "items") else (set or ())
    for key, value in pairs:
        cmd += ["--set", "%s=%s" % (key, toml_value(value))]
    cmd += ["--out", os.fspath(out)]
    if resume:
        cmd.append("--resume")
    if force:
        cmd.append("--force")
    if quiet:
        cmd.append("--quiet")
    return cmd


def run(scene, set=None, unset=None, out=None, resume=False, force=False, binary=None,
        quiet=True):
    """Runs one scene and returns its Run. `set`: dict (or pairs) key -> Python value; `unset`:
    keys; `out`: the run file (None: run.h5 in a new temporary directory, the caller's to
    remove). quiet=False shows the binary's progress and summary. Raises RunError on failure."""
    if out is None:
        out = os.path.join(tempfile.mkdtemp(prefix="granudiff-run-"), "run.h5")
    cmd = command(scene, set, unset, out, resume, force, binary, quiet)
    if quiet:
        p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        stderr, returncode = p.stderr, p.returncode
    else:  # progress to the terminal as it comes, and kept for the error message
        with subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True) as p:
            kept = []
            for line in p.stderr:
                sys.stderr.write(line)
                kept.append(line)
        stderr, returncode = "".join(kept), p.returncode
    if returncode != 0:
        raise RunError(cmd, returncode, stderr)
    return Run(out)
