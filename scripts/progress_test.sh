#!/usr/bin/env bash
# Progress on stderr for the commands users wait for (simulate, golden check/update, sweep run):
# on a terminal (a pseudo-terminal made by script(1)) a line rewritten in place that ends with
# "done"; with --quiet nothing; on a pipe, short work prints nothing. Never on stdout.
#   scripts/progress_test.sh [COOP_BINARY]     exit 0 pass, 1 fail
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
coop=${1:-$root/build/coop}
work=$(mktemp -d /tmp/coop_progress.XXXXXX)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "progress_test: FAIL: $*" >&2; failures=$((failures + 1)); }
command -v script >/dev/null || { echo "progress_test: script(1) missing (bsdutils)" >&2; exit 1; }

cp "$root/fixtures/paper_peeling.yaml" "$work/paper.yaml"
printf 'base: paper.yaml\nplant: reduced\nduration: 1\naxes: [{key: noise.seed, values: [1, 2]}]\n' \
  >"$work/sweep.yaml"
"$coop" golden record "$work/paper.yaml" --dir "$work/golden" --plant reduced --duration 1 \
  >/dev/null 2>&1 || fail "golden record"

# on_terminal NAME COMMAND...: runs COMMAND with stderr on a pseudo-terminal (its transcript
# in $work/NAME.tty) and stdout in $work/NAME.out.
on_terminal() {
  local name=$1
  shift
  script -qec "$(printf '%q ' "$@") >$(printf '%q' "$work/$name.out")" /dev/null \
    >"$work/$name.tty" 2>&1
}
# expect LABEL NAME QUIET_NAME: the terminal run shows "LABEL: done", the quiet one no LABEL.
expect() {
  grep -q "$1: done" "$work/$2.tty" || fail "$1: no progress on a terminal: $(tr '\r' '\n' <"$work/$2.tty" | head -3)"
  grep -q "$1" "$work/$3.tty" && fail "$1: progress printed with --quiet"
  grep -qP '\r(?!\n)' "$work/$2.tty" || fail "$1: the terminal line is not rewritten in place"
  grep -q "ETA\|: done" "$work/$2.out" && fail "$1: a progress line on stdout"
}

on_terminal sim "$coop" simulate "$work/paper.yaml" --plant reduced --duration 2 --out "$work/s1"
on_terminal simq "$coop" simulate "$work/paper.yaml" --plant reduced --duration 2 --out "$work/s2" --quiet
expect "coop simulate reduced" sim simq

on_terminal check "$coop" golden check "$work/golden"
on_terminal checkq "$coop" golden check "$work/golden" --quiet
expect "coop golden check" check checkq
on_terminal update "$coop" golden update "$work/golden"
on_terminal updateq "$coop" golden update "$work/golden" --quiet
expect "coop golden update" update updateq

for d in a b; do "$coop" sweep plan "$work/sweep.yaml" --out "$work/sw$d" >/dev/null; done
on_terminal sweep "$coop" sweep run "$work/swa"
on_terminal sweepq "$coop" sweep run "$work/swb" --quiet
expect "coop sweep run" sweep sweepq

# On a pipe short work prints nothing on stderr, and stdout never has a progress line.
"$coop" golden check "$work/golden" >"$work/pipe.out" 2>"$work/pipe.err" || fail "golden check on a pipe"
[ ! -s "$work/pipe.err" ] || fail "golden check on a pipe: stderr '$(cat "$work/pipe.err")'"
grep -q "ETA\|: done" "$work/pipe.out" && fail "golden check: a progress line on stdout"

[ $failures -eq 0 ] && echo "progress_test: passed" || echo "progress_test: $failures failures" >&2
[ $failures -eq 0 ]
