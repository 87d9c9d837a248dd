"""Running the granudiff binary from Python: granudiff.run(scene, set={...}, out=...) -> Run;
granudiff.prepare, tile, export for the other commands; execute for an argument list as given.

One call = one process, `granudiff run SCENE [--unset K]... [--set K=V]... --out OUT [--resume]
[--force] [--quiet]` in the caller's working directory (README "Running a scene"). The --unset
options come before the --set options, so `unset` then `set` replaces a key (the command line
is read in order). Every call records what the process did (Process: wall time, and with
timed=True its peak resident memory from /usr/bin/time -v).
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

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


def arguments(set=None, unset=None):
    """--unset K ... --set K=V ... as a list (unset first: see the module docstring)."""
    out = []
    for key in unset or ():
        out += ["--unset", key]
    pairs = set.items() if hasattr(set, "items") else (set or ())
    for key, value in pairs:
        out += ["--set", "%s=%s" % (key, toml_value(value))]
    return out


def with_observers(set, observers):
    """`set` as pairs, with run.observers = `observers` (a list of names) unless None; a `set`
    that already gives run.observers as well is refused (ValueError)."""
    pairs = list(set.items() if hasattr(set, "items") else (set or ()))
    if observers is None:
        return pairs
    if isinstance(observers, str):
        raise TypeError("granudiff.run: observers must be a list of names, not the string %r"
                        % observers)
    if any(key == "run.observers" for key, _ in pairs):
        raise ValueError("granudiff.run: give the observers once, as observers= or as "
                         "set={'run.observers': ...}")
    return pairs + [("run.observers", list(observers))]


def command(scene, set=None, unset=None, out=None, resume=False, force=False, binary=None,
            quiet=True, observers=None):
    """The argument list granudiff.run would execute."""
    cmd = [find_binary(binary), "run", os.fspath(scene)]
    cmd += arguments(with_observers(set, observers), unset)
    cmd += ["--out", os.fspath(out)]
    if resume:
        cmd.append("--resume")
    if force:
        cmd.append("--force")
    if quiet:
        cmd.append("--quiet")
    return cmd


class Process:
    """One process of the binary: command, returncode, stderr (all of it; None when not kept),
    wall_seconds, peak_rss_bytes (timed=True only, else None)."""

    def __init__(self, command, returncode, stderr, wall_seconds, peak_rss_bytes):
        self.command, self.returncode, self.stderr = command, returncode, stderr
        self.wall_seconds, self.peak_rss_bytes = wall_seconds, peak_rss_bytes

    def __repr__(self):
        return "<granudiff.Process exit %d, %.3g s: %s>" % (self.returncode, self.wall_seconds,
                                                            " ".join(self.command))


def execute(cmd, quiet=True, env=None, timed=False, forward_signals=False):
    """Runs an argument list (the binary first) and returns its Process; never raises on a
    failure of the command. quiet: stdout discarded, stderr kept; else stdout passed through and
    stderr shown as it comes (and kept). env: variables added to this process's environment.
    timed: under /usr/bin/time -v, for the peak resident set size (everything the process
    holds). forward_signals: SIGTERM and SIGINT sent to this process are passed on to the
    command (which then writes its checkpoint, README "Checkpoints") instead of stopping Python."""
    environment = dict(os.environ, **{k: str(v) for k, v in (env or {}).items()})
    report = None
    full = list(cmd)
    if timed:
        if not os.access("/usr/bin/time", os.X_OK):
            raise FileNotFoundError("granudiff: timed=True needs /usr/bin/time (Debian package "
                                    "time)")
        fd, report = tempfile.mkstemp(prefix="granudiff-time-")
        os.close(fd)
        full = ["/usr/bin/time", "-v", "-o", report] + full
    started = time.perf_counter()
    try:
        with subprocess.Popen(full, env=environment, stderr=subprocess.PIPE, text=True,
                              stdout=subprocess.DEVNULL if quiet else None) as p:
            previous = {}
            if forward_signals:
                for sig in (signal.SIGTERM, signal.SIGINT):
                    previous[sig] = signal.signal(sig, lambda s, _f: p.send_signal(s))
            try:
                kept = []
                for line in p.stderr:
                    if not quiet:
                        sys.stderr.write(line)
                        sys.stderr.flush()
                    kept.append(line)
                returncode = p.wait()
            finally:
                for sig, handler in previous.items():
                    signal.signal(sig, handler)
        wall = time.perf_counter() - started
        rss = None
        if timed:
            with open(report) as fh:
                found = re.search(r"Maximum resident set size \(kbytes\): (\d+)", fh.read())
            rss = int(found.group(1)) * 1024 if found else None
    finally:
        if report:
            os.remove(report)
    return Process(list(cmd), returncode, "".join(kept), wall, rss)


def _checked(cmd, **options):
    process = execute(cmd, **options)
    if process.returncode != 0:
        raise RunError(cmd, process.returncode, process.stderr)
    return process


def run(scene, set=None, unset=None, out=None, resume=False, force=False, binary=None,
        quiet=True, env=None, timed=False, observers=None):
    """Runs one scene and returns its Run, with .process (Process) set. `set`: dict (or pairs)
    key -> Python value; `unset`: keys; `observers`: the names of run.observers (None: the
    scene's, README "Observers"; [] none, ["thermo", "displacement"] ...); `out`: the run file (None: run.h5 in a new temporary
    directory, the caller's to remove); resume, force: --resume, --force (README "Running a
    scene": an existing --out is refused without them). quiet=False shows the binary's progress
    and summary; env, timed: as for execute. Raises RunError on failure."""
    if out is None:
        out = os.path.join(tempfile.mkdtemp(prefix="granudiff-run-"), "run.h5")
    cmd = command(scene, set, unset, out, resume, force, binary, quiet, observers)
    process = _checked(cmd, quiet=quiet, env=env, timed=timed)
    result = Run(out)
    result.process = process
    return result


def _other(name, inputs, options, out, force, binary, env):
    cmd = [find_binary(binary), name] + [os.fspath(a) for a in inputs] + options
    cmd += ["--out", os.fspath(out)] + (["--force"] if force else [])
    _checked(cmd, env=env)
    return os.fspath(out)


def prepare(scene, set=None, unset=None, out=None, reuse=False, force=False, binary=None,
            env=None):
    """`granudiff prepare`: a packing file at `out` (returned). reuse: --reuse, keeps an
    existing `out` made with the same preparation parameters (README "Preparing a packing")."""
    return _other("prepare", [scene], arguments(set, unset) + (["--reuse"] if reuse else []),
                  out, force, binary, env)


def tile(source, copies, out, force=False, binary=None, env=None):
    """`granudiff tile`: `copies` (A, B) of a packing or run file's final state in a box A Lx by
    B Ly, written to `out` (returned)."""
    a, b = copies
    return _other("tile", [source], ["--copies", "%dx%d" % (a, b)], out, force, binary, env)


def export(source, format, out, force=False, binary=None, env=None):  # noqa: A002
    """`granudiff export --format FORMAT` (xyz, xdmf, lammps) of a run or packing file to
    `out` (returned)."""
    return _other("export", [source], ["--format", format], out, force, binary, env)
