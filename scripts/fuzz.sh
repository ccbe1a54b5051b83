#!/usr/bin/env bash
# Fuzzes scenario + state parsing and validation through the reduced model's evaluation
# (fuzz/fuzz_scenario_state.cpp) with libFuzzer, ASan and UBSan, for SECONDS (default 60).
# Usage: scripts/fuzz.sh [SECONDS] [extra libFuzzer flags]
# Builds in build-fuzz/ with clang-14; the corpus is build-fuzz/corpus, seeded from fixtures/
# (each scenario alone and with each state) and fuzz/regressions/ (earlier findings). A finding
# (crash, leak, UB report, out-of-memory or a timeout above 10 s) is written to
# build-fuzz/artifacts/ and fails the script; turn it into a regression test (docs/security.md).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}
shift || true
bash "$root/scripts/setup.sh"
build="$root/build-fuzz"
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCOOP_FUZZ=ON -DCOOP_BUILD_TESTS=OFF -DCOOP_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target fuzz_scenario_state
corpus="$build/corpus"
artifacts="$build/artifacts"
rm -rf "$artifacts.previous"
if [ -d "$artifacts" ]; then mv "$artifacts" "$artifacts.previous"; fi
mkdir -p "$corpus" "$artifacts"
seeds="$build/seeds"
rm -rf "$seeds"
mkdir -p "$seeds"
i=0
for scenario in "$root"/fixtures/*.yaml; do
  cp "$scenario" "$seeds/scenario_$i"
  for state in "$root"/fixtures/states/*.yaml; do
    { cat "$scenario"; echo "#---state---"; cat "$state"; } >"$seeds/pair_${i}_$(basename "$state" .yaml)"
  done
  i=$((i + 1))
done
cp "$root"/fuzz/regressions/* "$seeds/"
# Leaks are findings too (ASan's leak check at exit of each crash/timeout report).
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
"$build/fuzz/fuzz_scenario_state" "$corpus" "$seeds" -max_total_time="$seconds" -timeout=10 \
  -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/" "$@" ||
  status=$?
findings=$(find "$artifacts" -type f | wc -l)
echo "coop fuzz: $findings finding(s); artifacts in $artifacts" >&2
if [ "$findings" -gt 0 ]; then exit 1; fi
exit "$status"
