"""granudiff.plot draws the figures of studies/plots/run.py. Reference: the script run on the same
file from the command line; the same PNG files, each a valid PNG (its signature), are written.
Then what three figures show (below)."""
import os
import shutil
import subprocess

import h5py
import matplotlib
import numpy as np
import pytest

import granudiff

from conftest import REPO, SCENE, SMALL


def pngs(folder):
    return sorted(n for n in os.listdir(folder) if n.endswith(".png"))


def test_plot_writes_the_scripts_figures(one_run, tmp_path):
    out = granudiff.plot(one_run, tmp_path / "package")
    subprocess.run(["/usr/bin/python3", os.path.join(REPO, "studies", "plots", "run.py"),
                    one_run.path, "--out", str(tmp_path / "script")], check=True,
                   capture_output=True)
    names = pngs(out)
    assert names == pngs(tmp_path / "script")
    # The run has every group the figures read, so all seven are drawn.
    assert names == sorted(["msd.png", "alpha2.png", "pdf.png", "pdf_xy.png", "traces.png",
                            "fields.png", "packing.png"])
    for n in names:
        with open(os.path.join(out, n), "rb") as fh:
            assert fh.read(8) == b"\x89PNG\r\n\x1a\n", n


# What the figures show, for the frictions of issue 20 (a new user's demo): fields.png drew two
# identical panels (every interval longer than the run capped at its end), pdf_xy.png crowded
# its tick labels, msd.png drew the D fit with no sign that the window was not diffusive.
# Reference: the run file's own groups and attributes, and matplotlib's drawn text boxes.

@pytest.fixture(scope="module")
def figures():
    return granudiff.plots._module()


@pytest.fixture(scope="module")
def capped_run(tmp_path_factory, binary):
    """A 2000-step run asked for fields over 500, 100000 and 200000 steps: two beyond the run."""
    d = tmp_path_factory.mktemp("capped")
    sets = dict(SMALL, **{"run.steps": 2000, "fields.intervals": [500, 100000, 200000]})
    return granudiff.run(SCENE, set=sets, out=d / "capped.h5", binary=binary)


def panels(fig):
    """(group name, the panel's displacement arrows U, V) of each panel of fields.png."""
    out = []
    for ax in fig.axes:
        arrows = [c for c in ax.collections if hasattr(c, "U")]
        if arrows:
            name = ax.get_title().split(":")[0]
            out.append((name, np.concatenate([a.U for a in arrows]),
                        np.concatenate([a.V for a in arrows])))
    return out


def test_fields_panels_are_distinct_intervals_the_run_reached(figures, capped_run, tmp_path):
    fig = figures.plot_fields(capped_run, str(tmp_path))
    shown = panels(fig)
    steps = capped_run.parameters["run.steps"]
    lengths = [capped_run.fields[name].attrs["interval_steps"] for name, _, _ in shown]
    # The interval the run reached, and one field at its end for the two it did not.
    assert sorted(lengths) == [500, steps]
    assert all(length <= steps for length in lengths)
    for i in range(len(shown)):
        for j in range(i + 1, len(shown)):
            assert not (np.array_equal(shown[i][1], shown[j][1])
                        and np.array_equal(shown[i][2], shown[j][2])), \
                "panels %s and %s show the same field" % (shown[i][0], shown[j][0])
    # Each panel is its group's field (folded start positions and displacements of the file).
    for name, u, v in shown:
        d = capped_run.fields[name]["displacement"]
        assert np.array_equal(np.sort(u), np.sort(d[:, 0]))


def visible_tick_labels(axis):
    """The drawn tick labels of an axis: within its view, with text."""
    lo, hi = sorted(axis.get_view_interval())
    out = []
    for ticks in (axis.get_major_ticks(), axis.get_minor_ticks()):
        for tick in ticks:
            label = tick.label1
            if label.get_visible() and label.get_text() and lo <= tick.get_loc() <= hi:
                out.append(label)
    return out


def test_pdf_xy_tick_labels_do_not_overlap(figures, one_run, tmp_path):
    fig = figures.plot_pdf_xy(one_run, str(tmp_path))
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            labels = visible_tick_labels(axis)
            assert len(labels) >= 2, axis
            boxes = [label.get_window_extent(renderer) for label in labels]
            for i in range(len(boxes)):
                for j in range(i + 1, len(boxes)):
                    assert not boxes[i].overlaps(boxes[j]), \
                        "tick labels %r and %r overlap" % (labels[i].get_text(),
                                                           labels[j].get_text())


def fit_window(fig):
    """The shaded D fit window of msd.png: (its label, its colour)."""
    ax = fig.axes[0]
    spans = [p for p in ax.patches if "fit window" in (p.get_label() or "")]
    assert len(spans) == 1, [p.get_label() for p in ax.patches]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert spans[0].get_label() in legend
    return spans[0].get_label(), spans[0].get_facecolor()[:3]


def test_msd_marks_a_window_that_is_not_diffusive(figures, one_run, tmp_path):
    assert one_run.displacement.fit["not_diffusive"] == 1, "the short run must not be diffusive"
    label, colour = fit_window(figures.plot_msd(one_run, str(tmp_path)))
    assert "NOT diffusive" in label and np.allclose(colour, matplotlib.colors.to_rgb("red"))
    assert "%.2f" % one_run.displacement.fit["slope"] in label
    # The same file with the flag cleared: the window is drawn, unmarked.
    copy = tmp_path / "diffusive.h5"
    shutil.copyfile(one_run.path, copy)
    with h5py.File(copy, "r+") as f:
        f["displacement"].attrs["not_diffusive"] = np.int64(0)
    label, colour = fit_window(figures.plot_msd(granudiff.open(copy), str(tmp_path)))
    assert "NOT" not in label and np.allclose(colour, matplotlib.colors.to_rgb("grey"))
