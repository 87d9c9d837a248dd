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
