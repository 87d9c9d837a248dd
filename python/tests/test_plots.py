"""granudiff.plot draws the figures of studies/plots/run.py. Reference: the script run on the same
file from the command line; the same PNG files, each a valid PNG (its signature), are written."""
import os
import subprocess

import granudiff

from conftest import REPO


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
