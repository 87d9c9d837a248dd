#!/usr/bin/env bash
# run.observers (README "Observers"): which observers production has, through the command line.
# Usage (from CTest): bash cli_observers.sh GRANUDIFF SOURCE_DIR
#
# Reference: the groups of the run file (h5ls) against the list asked for. A scene without the
# key has /thermo and no other measurement; ["pdf"] has /pdf and neither /thermo nor /traces; []
# has none; a listed observer whose own interval is 0 (pdf.every = 0) is still off. Bad lists
# (an unknown name, a name twice, a calibration without thermo) exit 2 with one line naming
# run.observers, the value and the allowed names. A resume keeps the checkpoint's observers:
# another list is refused (exit 2), also for a checkpoint whose scene lacks the key (written
# before run.observers existed: its observers are those of its checkpoint parts).
set -uo pipefail
source "$(dirname "$0")/harness.sh" cli_observers.sh "$@"
cd "$tmp"
liquid_scene scene.toml
cat >>scene.toml <<'TOML'
[run]
steps = 2000
seed = 17
TOML
measured=(thermo pdf traces fields displacement)
# groups FILE: the measurement groups of a run file, in the order of ${measured[@]}.
groups() {
  local out=() g
  for g in "${measured[@]}"; do h5ls "$1" | grep -q "^$g " && out+=("$g"); done
  echo "${out[*]}"
}
# has_groups NAME EXPECTED ARGS...: a run with ARGS writes exactly the EXPECTED measurements.
has_groups() {
  local name=$1 expected=$2
  shift 2
  "$bin" run scene.toml "$@" --out "$name.h5" --quiet >"$name.out" 2>&1 ||
    fail "$name: exit $? ($(tail -n 1 "$name.out"))"
  local got
  got=$(groups "$name.h5")
  [[ $got == "$expected" ]] || fail "$name: groups [$got], expected [$expected]"
  echo "ran: $name -> [$got]"
}
has_groups default "thermo"
has_groups pdf "pdf" --set 'run.observers=["pdf"]'
has_groups none "" --set 'run.observers=[]'
has_groups all "thermo pdf traces fields displacement" \
  --set 'run.observers=["displacement", "fields", "traces", "pdf", "thermo"]'
has_groups pdf-every-0 "thermo" --set 'run.observers=["thermo", "pdf"]' --set pdf.every=0
/usr/bin/python3 -c "import h5py, sys; v = h5py.File('pdf.h5')['parameters'].attrs['run.observers']
sys.exit(v != '[\"pdf\"]')" || fail "pdf: /parameters run.observers is not [\"pdf\"]"

# refused NAME WORDS ARGS...: exit 2, one line on stderr holding each of WORDS, no output file.
refused() {
  local name=$1 words=$2
  shift 2
  "$bin" run scene.toml "$@" --out "$name.h5" --quiet >/dev/null 2>"$name.err"
  local status=$?
  [[ $status == 2 ]] || fail "$name: exit $status, expected 2"
  [[ $(wc -l <"$name.err") == 1 ]] || fail "$name: stderr is not one line: $(cat "$name.err")"
  local w
  for w in $words; do grep -qF -- "$w" "$name.err" || fail "$name: the message lacks $w"; done
  [[ -e $name.h5 ]] && fail "$name: output written"
  echo "ran: $name -> $status: $(cat "$name.err")"
}
allowed="thermo, pdf, traces, fields, displacement"
refused unknown "run.observers pressure $allowed" --set 'run.observers=["thermo", "pressure"]'
refused twice "run.observers twice" --set 'run.observers=["pdf", "pdf"]'
refused not-names "run.observers strings" --set 'run.observers=[1]'
refused calibrated-without-thermo "run.observers thermo agitation.temperature" \
  --set 'run.observers=["pdf"]' --unset agitation.Gamma --set agitation.temperature=1.0

# A finished run extended (--resume with a larger run.steps) with another list: refused.
"$bin" run scene.toml --set 'run.observers=["thermo", "traces"]' --out ext.h5 --quiet >/dev/null ||
  fail "extend: the first run failed"
refused_resume() {
  local name=$1
  shift
  "$bin" run scene.toml --set run.steps=3000 "$@" --out ext.h5 --resume --quiet >/dev/null \
    2>"$name.err"
  local status=$?
  [[ $status == 2 ]] || fail "$name: exit $status, expected 2"
  [[ $(wc -l <"$name.err") == 1 ]] || fail "$name: stderr is not one line"
  grep -q "run.observers" "$name.err" || fail "$name: the message does not name run.observers"
  echo "ran: $name -> $status: $(cat "$name.err")"
}
refused_resume resume-other --set 'run.observers=["thermo", "pdf"]'
# The same checkpoint as if written before run.observers and contact.normal existed: the keys
# taken out of its scene (it resumes as the Hertz law it was).
/usr/bin/python3 - <<'PY' || fail "could not edit the checkpoint's scene"
import h5py, re
path = "ext.checkpoint.h5"
data = open(path, "rb").read()
trailer = len("\ngranudiff-fnv1a64 ") + 16  # src/io/checkpoint_file.cpp
open(path, "wb").write(data[:-trailer])
with h5py.File(path, "r+") as f:
    text = f["checkpoint"].attrs["scene"]
    text = text.decode() if isinstance(text, bytes) else text
    kept = re.sub(r'^observers = .*\n', "", text, flags=re.M)
    assert kept != text
    without_law = re.sub(r'^normal = ["\x27]hertz["\x27]\n', "", kept, flags=re.M)
    assert without_law != kept
    kept = without_law
    f["checkpoint"].attrs["scene"] = kept
h = 1469598103934665603
for b in open(path, "rb").read():
    h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
open(path, "ab").write(b"\ngranudiff-fnv1a64 " + b"%016x" % h)
PY
refused_resume resume-old-checkpoint-other --set 'run.observers=["thermo", "pdf"]'
"$bin" run scene.toml --set run.steps=3000 --set 'run.observers=["thermo", "traces"]' --out ext.h5 \
  --resume --quiet >ext.out 2>&1 || fail "resume of the old checkpoint with its observers: $(tail -n 1 ext.out)"
[[ $(groups ext.h5) == "thermo traces" ]] || fail "resumed old checkpoint: groups [$(groups ext.h5)]"

if [[ $failures != 0 ]]; then
  echo "cli_observers: $failures failure(s)"
  exit 1
fi
echo "cli_observers: all cases passed"
