#!/usr/bin/env bash
# studies/plots/run.py on a small run with the displacement observers: every figure it can draw
# from the file exists and is a non-empty PNG; the figures of /displacement (msd.png,
# alpha2.png) are expected when the file has that group and otherwise skipped with a message;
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
expected=(pdf.png pdf_xy.png traces.png fields.png packing.png)
if h5ls run.h5 | grep -q '^displacement'; then
  expected+=(msd.png alpha2.png)
else
  for f in msd.png alpha2.png; do
    grep -q "skipping $f" plots.txt || fail "$f: no /displacement and no skip message"
  done
fi
for f in "${expected[@]}"; do
  [[ -s figures/$f ]] || fail "$f missing or empty"
  [[ $(head -c 8 "figures/$f" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] ||
    fail "$f is not a PNG"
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
