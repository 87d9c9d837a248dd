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
# check_refusal NAME WANT STATUS NEEDLES DIR [after-progress]: a command that ran in DIR (its
# DIR/stdout, DIR/stderr, --out DIR/x.h5) and should have been refused with status WANT: STATUS
# is WANT, DIR/stderr is exactly one newline-terminated line holding every |-separated needle
# (fixed strings), DIR/stdout is empty (unless after-progress: failures found while running
# follow the progress lines), and neither DIR/x.h5 nor DIR/x.h5.partial was left.
check_refusal() {
  local name=$1 want=$2 status=$3 needles=$4 dir=$5 stdout=${6:-}
  local lines needle list
  lines=$(wc -l <"$dir/stderr")
  [[ $status -eq $want ]] || fail "$name: exit status $status, expected $want"
  if [[ $lines -ne 1 || $(tail -c 1 "$dir/stderr" | od -An -c | tr -d ' ') != '\n' ]]; then
    fail "$name: stderr has $lines lines, expected exactly one"
  fi
  IFS='|' read -ra list <<<"$needles"
  for needle in "${list[@]}"; do
    grep -qF -- "$needle" "$dir/stderr" || fail "$name: stderr does not mention '$needle'"
  done
  if [[ $stdout != after-progress ]]; then
    [[ -s "$dir/stdout" ]] && fail "$name: stdout not empty: $(head -c 200 "$dir/stdout")"
  fi
  [[ -e "$dir/x.h5" ]] && fail "$name: x.h5 left behind"
  [[ -e "$dir/x.h5.partial" ]] && fail "$name: x.h5.partial left behind"
  echo "ran: $name -> status $status: $(head -n 1 "$dir/stderr")"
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
