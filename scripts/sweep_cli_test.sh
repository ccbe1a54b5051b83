#!/usr/bin/env bash
# `coop sweep` from the command line: bad input exits 2 with one line on stderr naming the file
# (or option) and the key, nothing on stdout and nothing overwritten; a study run as shards fed
# to GNU parallel gives the same bytes as `coop sweep run --jobs 2`.
#   scripts/sweep_cli_test.sh [COOP_BINARY]     exit 0 pass, 1 fail
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
coop=${1:-$root/build/coop}
work=$(mktemp -d /tmp/coop_sweep_cli.XXXXXX)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "sweep_cli_test: FAIL: $*" >&2; failures=$((failures + 1)); }

cp "$root/fixtures/paper_peeling.yaml" "$work/paper.yaml"
sweep() {  # sweep NAME BODY: a sweep file over the paper scenario
  printf 'base: paper.yaml\nplant: reduced\nduration: 1\n%s\n' "$2" >"$work/$1"
}
# expect_bad WHAT PATTERN COMMAND...: exit 2, one stderr line matching PATTERN, empty stdout.
expect_bad() {
  local what=$1 pattern=$2
  shift 2
  "$@" >"$work/out" 2>"$work/err"
  local code=$?
  [ $code -eq 2 ] || fail "$what: exit $code, expected 2"
  [ "$(wc -l <"$work/err")" -eq 1 ] || fail "$what: stderr has $(wc -l <"$work/err") lines"
  grep -q -- "$pattern" "$work/err" || fail "$what: stderr '$(cat "$work/err")' lacks '$pattern'"
  [ ! -s "$work/out" ] || fail "$what: stdout not empty"
}

sweep unknown.yaml 'axes: [{key: object.mas, values: [1]}]'
expect_bad "unknown key" "unknown.yaml: axes\[0\].key: .*has no key 'object.mas'" \
  "$coop" sweep plan "$work/unknown.yaml" --out "$work/never"
[ ! -e "$work/never" ] || fail "unknown key: the run directory was created"
sweep empty.yaml 'axes: [{key: noise.seed, values: []}]'
expect_bad "empty grid" "empty.yaml: axes\[0\].values: empty grid" \
  "$coop" sweep plan "$work/empty.yaml" --out "$work/never"
sweep sd.yaml 'axes: [{key: object.mass, normal: {mean: 10, sd: -1}}]'
expect_bad "invalid distribution" "sd.yaml: axes\[0\].normal.sd: invalid distribution" \
  "$coop" sweep plan "$work/sd.yaml" --out "$work/never"

sweep good.yaml 'axes: [{key: noise.seed, range: {from: 1, to: 8}}]'
"$coop" sweep plan "$work/good.yaml" --out "$work/run" >/dev/null || fail "plan of a good sweep"
expect_bad "shard out of range" "--shard: shard index out of range" \
  "$coop" sweep run "$work/run" --shard 4/4
sweep other.yaml 'axes: [{key: noise.seed, range: {from: 1, to: 9}}]'
before=$(sha256sum "$work/run/plan.tsv" "$work/run/sweep.yaml")
expect_bad "different sweep" "run/plan.tsv: sweep_sha256: .*different sweep file" \
  "$coop" sweep plan "$work/other.yaml" --out "$work/run"
[ "$before" = "$(sha256sum "$work/run/plan.tsv" "$work/run/sweep.yaml")" ] || fail "different sweep: files changed"
expect_bad "not a run directory" "plan.tsv: missing" "$coop" sweep collect "$work"

# GNU parallel: four shards as four processes, two at a time.
if command -v parallel >/dev/null; then
  "$coop" sweep plan "$work/good.yaml" --out "$work/par" >/dev/null
  parallel --will-cite -j2 "$coop" sweep run "$work/par" --shard {}/4 ::: 0 1 2 3 >/dev/null ||
    fail "parallel: a shard failed"
  "$coop" sweep run "$work/run" --jobs 2 >/dev/null || fail "run --jobs 2"
  for r in "$work/run"/runs/*; do
    cmp -s "$r/summary.json" "$work/par/runs/$(basename "$r")/summary.json" ||
      fail "parallel: $(basename "$r") differs from --jobs 2"
  done
  [ "$(ls "$work/par/runs" | wc -l)" -eq 8 ] || fail "parallel: not 8 runs"
  "$coop" sweep collect "$work/par" >/dev/null && "$coop" sweep collect "$work/run" >/dev/null
  cmp -s "$work/par/results.csv" "$work/run/results.csv" || fail "parallel: results.csv differs"
else
  fail "GNU parallel is not installed (scripts/setup.sh)"
fi

[ $failures -eq 0 ] && echo "sweep_cli_test: passed" || echo "sweep_cli_test: $failures failures" >&2
[ $failures -eq 0 ]
