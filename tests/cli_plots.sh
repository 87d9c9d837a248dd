#!/usr/bin/env bash
# studies/plots/run.py on a small run with the displacement observers: all seven figures exist
# and are non-empty PNGs; on a second run with displacement.every = 0 (no /displacement) the
# five others exist and msd.png, alpha2.png are skipped with a message and not written;
# run with a python3 without matplotlib, the script fails with a message naming
# /usr/bin/python3. Usage (from CTest): bash cli_plots.sh GRANUDIFF SOURCE_DIR
set -uo pipefail
source "$(dirname "$0")/harness.sh" cli_plots.sh "$@"
cd "$tmp"
"$bin" run "$src/studies/scenes/liquid.toml" --set system.n=200 --set system.box=[16.0,29.0] \
  --set run.steps=2000 --set run.check_every=20 --set fields.intervals=[500,2000] \
  --out run.h5 --quiet >/dev/null || fail "run: exit $?"
/usr/bin/python3 "$src/studies/plots/run.py" run.h5 --out figures >plots.txt 2>&1 ||
  fail "run.py: exit $? ($(tail -1 plots.txt))"
expected=(pdf.png pdf_xy.png traces.png fields.png packing.png msd.png alpha2.png)
is_png() { [[ -s $1 && $(head -c 8 "$1" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]]; }
for f in "${expected[@]}"; do
  is_png "figures/$f" || fail "$f missing, empty or not a PNG"
done
[[ $(ls figures | wc -l) == "${#expected[@]}" ]] || fail "figures: $(ls figures | tr '\n' ' ')"
# Without /displacement: the same five figures, the two of /displacement skipped.
"$bin" run "$src/studies/scenes/liquid.toml" --set system.n=200 --set system.box=[16.0,29.0] \
  --set run.steps=2000 --set run.check_every=20 --set fields.intervals=[500,2000] \
  --set displacement.every=0 --out nodisp.h5 --quiet >/dev/null || fail "run without /displacement: exit $?"
h5ls nodisp.h5 | grep -q '^displacement' && fail "displacement.every = 0 still wrote /displacement"
/usr/bin/python3 "$src/studies/plots/run.py" nodisp.h5 --out nodisp >>plots.txt 2>&1 ||
  fail "run.py without /displacement: exit $?"
for f in pdf.png pdf_xy.png traces.png fields.png packing.png; do
  is_png "nodisp/$f" || fail "without /displacement: $f missing, empty or not a PNG"
done
for f in msd.png alpha2.png; do
  grep -q "skipping $f" plots.txt || fail "$f: no /displacement and no skip message"
  [[ ! -e nodisp/$f ]] || fail "$f written without /displacement"
done
# A python3 without matplotlib (a virtual environment without packages, when one can be made)
# fails clearly.
if /usr/bin/python3 -m venv --without-pip bare >/dev/null 2>&1; then
  bare/bin/python3 "$src/studies/plots/run.py" run.h5 --out f2 >bare.txt 2>&1
  status=$?
  [[ $status -ne 0 ]] || fail "run.py without matplotlib: exit 0"
  grep -q "/usr/bin/python3" bare.txt || fail "run.py without matplotlib: $(cat bare.txt)"
fi
if ((failures)); then
  cat plots.txt
  echo "cli_plots: $failures failure(s)"
  exit 1
fi
echo "cli_plots: all cases passed (${#expected[@]} figures)"
