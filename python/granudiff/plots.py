"""The figures of one run file from Python: granudiff.plot(run, out=None) -> the directory.

The plotting itself is studies/plots/run.py (README "Export and figures"), found beside the
source tree or where `cmake --install` puts it (PREFIX/share/granudiff/plots/run.py).
"""
import importlib.util
import os

HERE = os.path.dirname(os.path.abspath(__file__))
PLACES = [os.path.join(HERE, "..", "..", "studies", "plots", "run.py"),  # the source tree
          os.path.join(HERE, "..", "..", "..", "..", "share", "granudiff", "plots", "run.py")]


def _module():
    for path in PLACES:
        if os.path.isfile(path):
            spec = importlib.util.spec_from_file_location("granudiff_plots_run", path)
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            return module
    raise FileNotFoundError("granudiff.plot: no studies/plots/run.py beside the package (looked "
                            "in %s)" % ", ".join(os.path.normpath(p) for p in PLACES))


def plot(run, out=None):
    """Every figure of `run` (a path or a granudiff.Run) as PNGs into `out` (default: the run
    file's directory/figures): msd, alpha2, pdf, pdf_xy, traces, fields, packing, where the
    file has their groups. Returns the directory."""
    path = run.path if hasattr(run, "path") else os.fspath(run)
    return _module().draw(path, out)
