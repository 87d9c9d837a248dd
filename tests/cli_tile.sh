#!/usr/bin/env bash
# `granudiff tile PACKING.h5 --copies AxB --out OUT.h5` and `granudiff export FILE.h5 --format
# lammps`: exit statuses, one-line messages, nothing left behind on bad input, the provenance
# group, and the LAMMPS data file checked by an independent reader (h5py: every atom's type,
# diameter, folded position and velocity equal the HDF5 values).
# Usage (from CTest): bash cli_tile.sh GRANUDIFF SOURCE_DIR
set -uo pipefail
source "$(dirname "$0")/harness.sh" cli_tile.sh "$@"
cd "$tmp"
"$bin" prepare "$src/studies/scenes/agitated.toml" --set system.n=64 --out p.h5 >/dev/null ||
  fail "prepare: exit $?"
"$bin" tile p.h5 --copies 3x2 --out t.h5 >out.txt || fail "tile: exit $?"
/usr/bin/python3 - <<'PY' || fail "tiled file"
import h5py
f = h5py.File("t.h5", "r")
p = h5py.File("p.h5", "r")
assert f["packing"].attrs["n"] == 384 and f["packing/position"].shape == (384, 2)
source = f["tiling"].attrs["source"]
source = source.decode() if isinstance(source, bytes) else source
assert list(f["tiling"].attrs["copies"]) == [3, 2] and source == "p.h5", source
assert f["tiling"].attrs["source_n"] == 64
assert f["packing/pairs"].shape[0] == 6 * p["packing/pairs"].shape[0]
assert f["packing"].attrs["phi"] == p["packing"].attrs["phi"]
assert "parameters" in f and "compression" in f
PY
"$bin" run "$src/studies/scenes/agitated.toml" --set system.n=384 --set initial.from=t.h5 \
  --unset agitation.temperature --set agitation.Gamma=40 --set run.steps=100 --quiet >/dev/null ||
  fail "run from the tiled packing: exit $?"
# Bad input: exit 2, one line, no output file.
"$bin" run "$src/studies/scenes/liquid.toml" --set system.n=64 --set system.box=[12.0,12.0] \
  --set system.periodic=false --set run.steps=1 --out open.h5 --quiet >/dev/null || fail "open run"
for args in "p.h5 --copies 2" "p.h5 --copies 0x2" "p.h5 --copies 2x-1" "p.h5 --copies axb" \
  "missing.h5 --copies 2x2" "open.h5 --copies 2x2"; do
  # shellcheck disable=SC2086
  "$bin" tile $args --out bad.h5 >stdout 2>stderr
  status=$?
  [[ $status -eq 2 ]] || fail "tile $args: exit $status, expected 2"
  [[ $(wc -l <stderr) -eq 1 ]] || fail "tile $args: not one line on stderr"
  [[ ! -e bad.h5 && ! -e bad.h5.partial ]] || fail "tile $args left a file behind"
done
# LAMMPS data file.
"$bin" export t.h5 --format lammps >/dev/null || fail "export lammps: exit $?"
/usr/bin/python3 - <<'PY' || fail "lammps data file"
import h5py, numpy as np
f = h5py.File("t.h5", "r")["packing"]
x, r = np.array(f["position"]), np.array(f["radius"])
lx, ly = f.attrs["box"]
lines = open("t.data").read().split("\n")
assert "384 atoms" in lines and "2 atom types" in lines
a = lines.index("Atoms # sphere") + 2
atoms = np.array([[float(v) for v in l.split()] for l in lines[a:a + 384]])
v = lines.index("Velocities") + 2
vel = np.array([[float(v) for v in l.split()] for l in lines[v:v + 384]])
assert (atoms[:, 0] == np.arange(1, 385)).all()
assert (atoms[:, 1] == np.where(np.arange(384) < 192, 1, 2)).all()
assert np.allclose(atoms[:, 2], 2 * r, rtol=1e-15, atol=0)
assert np.allclose(atoms[:, 3] * np.pi * r ** 2, 1, rtol=1e-15)
assert (atoms[:, 4:6] >= 0).all() and (atoms[:, 4] < lx).all() and (atoms[:, 5] < ly).all()
assert np.allclose(atoms[:, 4], x[:, 0] % lx, rtol=0, atol=1e-12) and np.allclose(atoms[:, 5], x[:, 1] % ly, rtol=0, atol=1e-12)
assert (vel[:, 1:] == 0).all()
PY
"$bin" export missing.h5 --format lammps >stdout 2>stderr
[[ $? -eq 2 ]] || fail "export lammps of a missing file: not exit 2"
[[ ! -e missing.data ]] || fail "export lammps of a missing file left missing.data"
if ((failures)); then
  echo "cli_tile: $failures failure(s)"
  exit 1
fi
echo "cli_tile: all cases passed"
