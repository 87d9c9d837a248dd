"""Reading a granudiff run file (README "Output"): granudiff.open(path) -> Run.

Each property reads its group when first asked for and keeps it; the file is open only while a
group is read. Groups absent from the file give None.
"""
import os
from functools import cached_property

import h5py
import numpy as np

from .groups import Group, attributes, dataset_value, decode, read_group


def checked_path(path, kind, caller):
    """PATH as a string, once it is a granudiff file of `kind` (its root attribute "kind");
    FileNotFoundError or ValueError naming the caller otherwise."""
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError("%s: no file %s" % (caller, path))
    with h5py.File(path, "r") as f:
        found = decode(f.attrs.get("kind", "none"))
    if found != kind:
        raise ValueError("%s: %s is not a %s file (kind = %r; a %s file has kind = %r)"
                         % (caller, path, kind, found, kind, kind))
    return path


class Displacement(Group):
    """/displacement (README "Output", /displacement in detail): lag_time, lag_steps, origins,
    d2, d2_error, d2x, d2y, d4, d4_error, d6, alpha2 (all disks) and whatever else the file has;
    .small and .large the same for each species; .fit the group's attributes (D, D_error,
    slope, ...; with .units and .definition where the file has them)."""

    @property
    def fit(self):
        return self.attrs


class Pdf(Group):
    """/pdf: lag_time, lag_steps, origins, samples, scale, bin_edges, x, y, counts_x, counts_y,
    outside_x, outside_y, isotropy, ... (one row per lag; README "/pdf in detail")."""


class Run:
    """One run file. Run.path; parameters, summary, run_info, calibration, timing: dicts; box:
    the run's box (/final box); displacement, pdf, thermo, traces, fields, final, trajectory: Groups of numpy arrays (None
    when absent); any other group by group(name).
    """

    def __init__(self, path):
        self.path = checked_path(path, "run", "granudiff.open")

    def __repr__(self):
        return "<granudiff.Run %s>" % self.path

    def _attrs(self, name):
        with h5py.File(self.path, "r") as f:
            return attributes(f[name]) if name in f else None

    def group(self, name, cls=Group):
        """Any group of the file, read whole (None when absent)."""
        with h5py.File(self.path, "r") as f:
            return read_group(f[name], cls) if name in f else None

    @cached_property
    def attrs(self):
        """The file's root attributes (schema_version, granudiff_version, git_revision, ...)."""
        return self._attrs("/")

    @cached_property
    def parameters(self):
        """Every resolved scene key, 'section.key' -> value (the large arrays stored as
        datasets of /parameters included; the group's own units and description are not keys)."""
        with h5py.File(self.path, "r") as f:
            g = f["parameters"]
            out = {k: v for k, v in attributes(g).items() if k not in ("units", "description")}
            out.update({name: dataset_value(ds) for name, ds in g.items()})
        return out

    @cached_property
    def summary(self):
        return self._attrs("summary")

    @cached_property
    def run_info(self):
        """/run attributes: Gamma (of production: the calibrated one when Gamma_source is
        "calibrated"), Gamma_source, first_step, prepared_in_process (files of schema_version 2
        also have box and last_step)."""
        return self._attrs("run")

    @cached_property
    def box(self):
        """The run's box [Lx, Ly] as a numpy array: /final box (constant in a run), read without
        the final state's arrays; None without /final."""
        with h5py.File(self.path, "r") as f:
            return np.asarray(f["final"].attrs["box"], dtype=float) if "final" in f else None

    @cached_property
    def calibration(self):
        """/calibration attributes (None without a calibration): temperature_target,
        Gamma_initial, temperature_within_tolerance, equilibration_*, rounds; the calibrated Gamma
        is run_info["Gamma"], the production T summary["temperature"]."""
        return self._attrs("calibration")

    @cached_property
    def timing(self):
        return self._attrs("timing")

    @cached_property
    def displacement(self):
        d = self.group("displacement", Displacement)
        for part in ("small", "large"):  # the species share the lag grid of all disks
            if d is not None and part in d:
                for name in ("lag_time", "lag_steps", "origins"):
                    if name in d and name not in d[part]:
                        d[part][name] = d[name]
        return d

    @cached_property
    def pdf(self):
        return self.group("pdf", Pdf)

    @cached_property
    def thermo(self):
        return self.group("thermo")

    @cached_property
    def traces(self):
        return self.group("traces")

    @cached_property
    def fields(self):
        return self.group("fields")

    @cached_property
    def final(self):
        return self.group("final")

    @cached_property
    def trajectory(self):
        """/trajectory: time, step [F]; position, velocity [F, N, 2]; omega [F, N] (read whole:
        a long trajectory is better read with h5py and slices)."""
        return self.group("trajectory")


class Packing:
    """A packing file (granudiff prepare, tile; README "Packing file"): Packing.path;
    packing: a Group of its arrays (position, radius, pairs, history, ...) with .attrs phi, lx,
    ly, pressure, contact_number, ...; compression: the compression log (None when absent);
    parameters: the scene it was prepared from."""

    def __init__(self, path):
        self.path = checked_path(path, "packing", "granudiff.open_packing")

    def __repr__(self):
        return "<granudiff.Packing %s>" % self.path

    def _group(self, name):
        with h5py.File(self.path, "r") as f:
            return read_group(f[name], Group) if name in f else None

    @cached_property
    def packing(self):
        return self._group("packing")

    @cached_property
    def compression(self):
        return self._group("compression")

    @cached_property
    def parameters(self):
        with h5py.File(self.path, "r") as f:
            return attributes(f["parameters"]) if "parameters" in f else {}


def open_packing(path):
    """Opens a packing file: granudiff.open_packing('p.h5') -> Packing."""
    return Packing(path)


def open(path):  # noqa: A001 (granudiff.open, as h5py.File or gzip.open)
    """Opens a run file: granudiff.open('run.h5') -> Run."""
    return Run(path)
