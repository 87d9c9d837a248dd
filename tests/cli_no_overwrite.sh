#!/usr/bin/env bash
# No output is ever silently replaced (README "Running a scene", exit status 2).
# Usage (from CTest): bash cli_no_overwrite.sh GRANUDIFF_BINARY SOURCE_DIR
#
# For run, prepare, jam, export and tile: an existing --out is refused (exit 2, one line naming
# --force; the file unchanged, md5), --force replaces it; a forced run that stops (SIGTERM)
# leaves the old file as it was; an interrupted run's checkpoint is not started over without
# --resume or --force; prepare --reuse keeps a matching packing and refuses another one.
set -uo pipefail

source "$(dirname "$0")/harness.sh" cli_no_overwrite.sh "$@"

cat >"$tmp/run.toml" <<'TOML'
[system]
n = 64
box = [12.0, 12.0]
[agitation]
gamma = 1.0
Gamma = 4.0
[initial]
placement = "random"
[run]
steps = 2000
seed = 5
trajectory_every = 500
checkpoint_every = 1000
TOML
cat >"$tmp/prepare.toml" <<'TOML'
[system]
n = 64
phi = 0.6
[run]
seed = 9
TOML

# refused NAME FILE COMMAND...: exit 2, one line naming --force, FILE unchanged.
refused() {
  local name=$1 file=$2
  shift 2
  local sum
  sum=$(md5sum <"$file")
  "$@" >/dev/null 2>"$tmp/err"
  local status=$?
  [[ $status -eq 2 ]] || fail "$name over an existing file: status $status, expected 2"
  [[ $(wc -l <"$tmp/err") -eq 1 ]] || fail "$name: stderr is not one line: $(cat "$tmp/err")"
  grep -q -- "--force" "$tmp/err" || fail "$name: the message does not name --force: $(cat "$tmp/err")"
  [[ $(md5sum <"$file") == "$sum" ]] || fail "$name: the existing file was changed"
  echo "ran: $name over an existing file -> status $status: $(cat "$tmp/err")"
}
# replaced NAME FILE COMMAND...: with --force, exit 0 and FILE rewritten.
replaced() {
  local name=$1 file=$2
  shift 2
  touch -d '2000-01-01' "$file"
  "$@" --force >/dev/null 2>"$tmp/err" || fail "$name --force failed: $(cat "$tmp/err")"
  [[ $(stat -c %Y "$file") -gt 946684800 ]] || fail "$name --force did not rewrite the file"
}

"$bin" run "$tmp/run.toml" --out "$tmp/a.h5" --quiet >/dev/null 2>&1 || fail "the first run failed"
refused run "$tmp/a.h5" "$bin" run "$tmp/run.toml" --out "$tmp/a.h5" --quiet
replaced run "$tmp/a.h5" "$bin" run "$tmp/run.toml" --out "$tmp/a.h5" --quiet

# A forced run stopped by SIGTERM leaves the old file as it was.
cat "$tmp/run.toml" >"$tmp/long.toml"
sed -i 's/^steps = 2000/steps = 4000000/' "$tmp/long.toml"
sum=$(md5sum <"$tmp/a.h5")
rm -f "$tmp/a.checkpoint.h5"
"$bin" run "$tmp/long.toml" --out "$tmp/a.h5" --quiet --force >/dev/null 2>&1 &
pid=$!
sleep 2
kill -TERM "$pid"
wait "$pid"
status=$?
[[ $status -eq 143 ]] || fail "the forced long run: status $status, expected 143 (SIGTERM)"
[[ $(md5sum <"$tmp/a.h5") == "$sum" ]] || fail "a forced run that stopped changed the old file"
echo "ran: a forced run stopped by SIGTERM -> status $status, the old file unchanged"
# Its checkpoint is not started over without --resume or --force.
mv "$tmp/a.checkpoint.h5" "$tmp/b.checkpoint.h5"
refused "run beside a checkpoint" "$tmp/b.checkpoint.h5" "$bin" run "$tmp/long.toml" --out "$tmp/b.h5" --quiet

"$bin" prepare "$tmp/prepare.toml" --out "$tmp/p.h5" >/dev/null 2>&1 || fail "prepare failed"
refused prepare "$tmp/p.h5" "$bin" prepare "$tmp/prepare.toml" --out "$tmp/p.h5"
sum=$(md5sum <"$tmp/p.h5")
"$bin" prepare "$tmp/prepare.toml" --out "$tmp/p.h5" --reuse >"$tmp/reuse.out" 2>&1 || fail "prepare --reuse of a matching packing failed"
[[ $(md5sum <"$tmp/p.h5") == "$sum" ]] || fail "prepare --reuse rewrote a matching packing"
refused "prepare --reuse (other parameters)" "$tmp/p.h5" "$bin" prepare "$tmp/prepare.toml" --set run.seed=10 --out "$tmp/p.h5" --reuse
replaced prepare "$tmp/p.h5" "$bin" prepare "$tmp/prepare.toml" --out "$tmp/p.h5"

"$bin" jam "$tmp/prepare.toml" --set jam.seeds=1 --out "$tmp/j.h5" >/dev/null 2>&1 || fail "jam failed"
refused jam "$tmp/j.h5" "$bin" jam "$tmp/prepare.toml" --set jam.seeds=1 --out "$tmp/j.h5"
replaced jam "$tmp/j.h5" "$bin" jam "$tmp/prepare.toml" --set jam.seeds=1 --out "$tmp/j.h5"

for format in xyz xdmf lammps; do
  "$bin" export "$tmp/a.h5" --format "$format" --out "$tmp/e.$format" >/dev/null 2>&1 || fail "export $format failed"
  refused "export $format" "$tmp/e.$format" "$bin" export "$tmp/a.h5" --format "$format" --out "$tmp/e.$format"
  replaced "export $format" "$tmp/e.$format" "$bin" export "$tmp/a.h5" --format "$format" --out "$tmp/e.$format"
done
[[ -n $(find "$tmp" -name '*.partial') ]] && fail "a partial file is left: $(find "$tmp" -name '*.partial')"

"$bin" tile "$tmp/p.h5" --copies 2x1 --out "$tmp/t.h5" >/dev/null 2>&1 || fail "tile failed"
refused tile "$tmp/t.h5" "$bin" tile "$tmp/p.h5" --copies 2x1 --out "$tmp/t.h5"
replaced tile "$tmp/t.h5" "$bin" tile "$tmp/p.h5" --copies 2x1 --out "$tmp/t.h5"

echo "$failures failures"
[[ $failures -eq 0 ]]
