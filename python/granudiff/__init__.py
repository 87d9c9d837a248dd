"""granudiff from Python: run the binary, read its run files, combine seeds, fit the barrier.

    import granudiff
    r = granudiff.run("studies/scenes/liquid.toml", set={"run.steps": 20000}, out="a.h5")
    r = granudiff.open("a.h5")                 # Run: parameters, summary, displacement, pdf, ...
    e = granudiff.ensemble(["s1.h5", "s2.h5"])  # seeds of one state point: means, errors
    b = granudiff.arrhenius(T, D, D_error)      # Delta of ln(D / sqrt(T)) = a - Delta / T
    granudiff.plot("a.h5", "figures")           # the figures of studies/plots/run.py
    granudiff.prepare(scene, out="p.h5"); granudiff.tile(...); granudiff.export(...)

README "Python package" shows a first measurement; the file layout is README "Output".
"""
from . import contact
from .barrier import arrhenius
from .groups import Group
from .run_file import Displacement, Packing, Pdf, Run, open, open_packing
from .plots import plot
from .runner import Process, RunError, execute, export, find_binary, prepare, run, tile
from .seeds import Ensemble, ensemble

__all__ = ["contact", "open", "open_packing", "Packing", "Run", "Displacement", "Pdf", "Group", "ensemble", "Ensemble", "arrhenius",
           "run", "RunError", "find_binary", "plot", "prepare", "tile", "export", "execute",
           "Process"]
