#!/usr/bin/python3
"""Independent reader of `granudiff export` files (tests/cli_export.sh):
check_export.py RUN.h5 RUN.xyz RUN.xmf

XYZ: parsed line by line (no OVITO here): one frame per /trajectory frame, N, the header's
Lattice (the /final box), Properties, Time and Step, and per disk species, x y (/trajectory
position folded into the box), radius, vx vy, omega, all equal to the HDF5 values as printed
with 17 significant digits (so exactly, after parsing).
XMF: parsed with xml.etree (no ParaView here): a temporal collection of one Uniform grid per
frame with the frame's Time, Polyvertex topology of N elements, XY geometry; every DataItem of
Format HDF names a dataset that exists in RUN.h5 (relative to the .xmf) with the declared
Dimensions; every hyperslab selects frame f of it, and the selected values are the frame's.
Prints "ok" and exits 0, or the first mismatch and exits 1.
"""
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np


def fail(msg):
    print("check_export: FAIL: " + msg)
    sys.exit(1)


def parse_header(line):
    out, i = {}, 0
    while i < len(line):
        j = line.index("=", i)
        key = line[i:j].strip()
        if line[j + 1] == '"':
            k = line.index('"', j + 2)
            out[key] = line[j + 2 : k]
            i = k + 1
        else:
            k = line.find(" ", j + 1)
            k = len(line) if k < 0 else k
            out[key] = line[j + 1 : k]
            i = k
        while i < len(line) and line[i] == " ":
            i += 1
    return out


def check_xyz(h, path):
    tr = h["trajectory"]
    pos, vel, om, time, step = (tr[k][()] for k in ("position", "velocity", "omega", "time", "step"))
    radius = h["final/radius"][()]
    box = np.asarray(h["final"].attrs["box"], float)
    frames, n = pos.shape[0], pos.shape[1]
    lines = open(path).read().splitlines()
    if len(lines) != frames * (n + 2):
        fail("%s: %d lines, expected %d frames of %d + 2" % (path, len(lines), frames, n))
    for f in range(frames):
        base = f * (n + 2)
        if int(lines[base]) != n:
            fail("frame %d: count line %r" % (f, lines[base]))
        hd = parse_header(lines[base + 1])
        lat = [float(v) for v in hd["Lattice"].split()]
        if lat != [box[0], 0, 0, 0, box[1], 0, 0, 0, 1]:
            fail("frame %d: Lattice %s, box %s" % (f, hd["Lattice"], box))
        if hd["Properties"] != "species:S:1:pos:R:2:radius:R:1:velo:R:2:omega:R:1":
            fail("frame %d: Properties %s" % (f, hd["Properties"]))
        if float(hd["Time"]) != time[f] or int(hd["Step"]) != int(step[f]):
            fail("frame %d: Time/Step %s %s" % (f, hd["Time"], hd["Step"]))
        rows = [lines[base + 2 + i].split() for i in range(n)]
        species = [r[0] for r in rows]
        if species != ["small"] * (n // 2) + ["large"] * (n - n // 2):
            fail("frame %d: species column" % f)
        v = np.array([[float(x) for x in r[1:]] for r in rows])
        folded = np.mod(pos[f], box)
        folded[folded >= box] = 0.0
        for name, got, want in (("position", v[:, 0:2], folded), ("radius", v[:, 2], radius),
                                ("velocity", v[:, 3:5], vel[f]), ("omega", v[:, 5], om[f])):
            if not np.array_equal(got, want):
                fail("frame %d: %s differs (max %g)" % (f, name, np.max(np.abs(got - want))))
        if np.any(v[:, 0:2] < 0) or np.any(v[:, 0:2] >= box):
            fail("frame %d: a position outside the box" % f)
    return frames


def dims(item):
    return [int(d) for d in item.get("Dimensions").split()]


def hdf_item(item, xmf_dir):
    if item.get("Format") != "HDF":
        fail("DataItem without Format HDF: %s" % ET.tostring(item)[:80])
    file, _, dataset = item.text.strip().partition(":")
    h5path = os.path.join(xmf_dir, file)
    with h5py.File(h5path, "r") as h:
        if dataset not in h:
            fail("%s has no %s" % (h5path, dataset))
        data = h[dataset][()]
    if list(data.shape) != dims(item):
        fail("%s: shape %s, Dimensions %s" % (dataset, data.shape, dims(item)))
    return dataset, data


def values(item, xmf_dir, frame):
    """The values a DataItem denotes (a plain HDF item or a hyperslab of one)."""
    if item.get("ItemType") == "HyperSlab":
        sel, ref = list(item)
        rank = len(dims(ref))
        s = np.array([int(x) for x in sel.text.split()]).reshape(3, rank)
        start, stride, count = s
        dataset, data = hdf_item(ref, xmf_dir)
        if start[0] != frame or count[0] != 1 or np.any(start[1:] != 0) or np.any(stride != 1):
            fail("hyperslab of %s does not select frame %d: %s" % (dataset, frame, sel.text))
        if list(count[1:]) != list(data.shape[1:]):
            fail("hyperslab of %s: count %s" % (dataset, count))
        out = data[frame]
        if list(out.shape) != dims(item):
            fail("hyperslab of %s: Dimensions %s" % (dataset, dims(item)))
        return dataset, out
    return hdf_item(item, xmf_dir)


def check_xmf(h, path, frames):
    tr = h["trajectory"]
    n = tr["position"].shape[1]
    xmf_dir = os.path.dirname(os.path.abspath(path))
    root = ET.parse(path).getroot()
    if root.tag != "Xdmf":
        fail("root element %s" % root.tag)
    coll = root.find("Domain/Grid")
    if coll.get("GridType") != "Collection" or coll.get("CollectionType") != "Temporal":
        fail("no temporal collection")
    grids = coll.findall("Grid")
    if len(grids) != frames:
        fail("%d grids, %d frames" % (len(grids), frames))
    want = {"position": tr["position"][()], "velocity": tr["velocity"][()],
            "omega": tr["omega"][()]}
    for f, g in enumerate(grids):
        if float(g.find("Time").get("Value")) != tr["time"][f]:
            fail("grid %d: Time" % f)
        topo = g.find("Topology")
        if topo.get("TopologyType") != "Polyvertex" or int(topo.get("NumberOfElements")) != n:
            fail("grid %d: Topology %s" % (f, topo.attrib))
        geo = g.find("Geometry")
        if geo.get("GeometryType") != "XY":
            fail("grid %d: GeometryType" % f)
        ds, v = values(geo.find("DataItem"), xmf_dir, f)
        if ds != "/trajectory/position" or not np.array_equal(v, want["position"][f]):
            fail("grid %d: geometry" % f)
        names = set()
        for a in g.findall("Attribute"):
            name = a.get("Name")
            names.add(name)
            ds, v = values(a.find("DataItem"), xmf_dir, f)
            if v.shape[0] != n:
                fail("grid %d: attribute %s of %d values" % (f, name, v.shape[0]))
            ref = h["final/radius"][()] if name == "radius" else want[name][f]
            if not np.array_equal(v, ref):
                fail("grid %d: attribute %s values" % (f, name))
        if names != {"radius", "velocity", "omega"}:
            fail("grid %d: attributes %s" % (f, sorted(names)))


def main():
    run, xyz, xmf = sys.argv[1:4]
    with h5py.File(run, "r") as h:
        frames = check_xyz(h, xyz)
        if frames < 2:
            fail("fewer than two frames: nothing checked about frames")
        check_xmf(h, xmf, frames)
    print("check_export: ok (%d frames)" % frames)


if __name__ == "__main__":
    main()
