# Shared prologue of the command-line tests: `source "$(dirname "$0")/harness.sh" NAME "$@"`.
# Sets bin (the granudiff binary) and src (the source tree) from the arguments, a scratch
# directory tmp removed on exit, and fail MESSAGE, which prints and counts a failure in failures.
bin=${2:?usage: $1 GRANUDIFF SOURCE_DIR}
src=${3:?usage: $1 GRANUDIFF SOURCE_DIR}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() {
  echo "FAIL: $1"
  failures=$((failures + 1))
}
# same_h5 A B OUT: h5diff of two HDF5 files, /timing (wall-clock figures) excluded, into OUT;
# true only when nothing differs. h5diff exits 0 on objects it cannot compare (a dataset of
# another shape or type), so its "not comparable" report counts as a difference too.
same_h5() {
  h5diff -c --exclude-path /timing "$1" "$2" >"$3" 2>&1 && ! grep -qi "not comparable" "$3"
}
# liquid_scene FILE: a small agitated liquid (100 disks at phi 0.52, fixed Gamma, random start)
# without its [run] section, which the test appends.
liquid_scene() {
  cat >"$1" <<'TOML'
[system]
n = 100
box = [15.0, 15.0]
[agitation]
gamma = 1.0
Gamma = 8.0
[initial]
placement = "random"
TOML
}
