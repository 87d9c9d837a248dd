#!/usr/bin/env bash
# `granudiff export RUN.h5 --format xyz|xdmf [--out FILE]`, checked by an independent reader
# (tests/check_export.py with /usr/bin/python3: the XYZ parsed line by line against the HDF5
# trajectory, the XMF parsed with xml.etree and its HDF5 references opened with h5py). OVITO and
# ParaView are not available here. Usage (from CTest): bash cli_export.sh GRANUDIFF SOURCE_DIR
set -uo pipefail
source "$(dirname "$0")/harness.sh" cli_export.sh "$@"
cd "$tmp"
"$bin" run "$src/studies/scenes/liquid.toml" --set system.n=200 --set system.box=[16.0,29.0] \
  --set run.steps=600 --set run.trajectory_every=200 --out run.h5 --quiet >/dev/null ||
  fail "run: exit $?"
"$bin" export run.h5 --format xyz >out.txt || fail "export xyz: exit $?"
[[ -s run.xyz ]] || fail "export xyz: no run.xyz (default name)"
mkdir sub
"$bin" export run.h5 --format xdmf --out sub/traj.xmf >>out.txt || fail "export xdmf: exit $?"
grep -q '>\.\./run\.h5:/trajectory/position<' sub/traj.xmf ||
  fail "xmf: the HDF5 file is not named relative to the .xmf"
/usr/bin/python3 "$src/tests/check_export.py" run.h5 run.xyz sub/traj.xmf || fail "check_export.py"

# A run without a trajectory, a missing file, an unknown format: exit 2 with one line.
"$bin" run "$src/studies/scenes/liquid.toml" --set system.n=200 --set system.box=[16.0,29.0] \
  --set run.steps=10 --out plain.h5 --quiet >/dev/null || fail "plain run: exit $?"
for args in "plain.h5 --format xyz" "missing.h5 --format xdmf" "run.h5 --format pdb"; do
  # shellcheck disable=SC2086
  "$bin" export $args >stdout 2>stderr
  status=$?
  [[ $status -eq 2 ]] || fail "export $args: exit $status, expected 2"
  [[ -s stderr ]] || fail "export $args: nothing on stderr"
done
grep -q "trajectory" <("$bin" export plain.h5 --format xyz 2>&1) ||
  fail "export without /trajectory: the message does not say trajectory"
[[ ! -e plain.xyz ]] || fail "export without /trajectory left plain.xyz"

if ((failures)); then
  echo "cli_export: $failures failure(s)"
  exit 1
fi
echo "cli_export: all cases passed"
