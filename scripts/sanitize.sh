#!/usr/bin/env bash
# The whole suite under AddressSanitizer + UndefinedBehaviorSanitizer, in its own build
# directory (build-asan/, Debug-level checks at -O1 so it stays fast enough). Any finding fails
# (UBSan does not recover, ASan aborts). Usage: scripts/sanitize.sh [extra ctest args]
# The slowest reference-plant (Simbody) and long closed-loop cases are excluded by
# COOP_SANITIZE_EXCLUDE (a ctest -E regex; docs/security.md lists them); set it empty to run all.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build-asan"
bash "$root/scripts/setup.sh"
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOOP_BUILD_BENCHMARKS=OFF -DCOOP_BUILD_PYTHON=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags -DNDEBUG" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build "$build" -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Also excluded: the tests that build or time other binaries (the install and ABI consumers,
# the Doxygen run, the timing ratio, the Slurm cluster), which are not coop code under test.
exclude=${COOP_SANITIZE_EXCLUDE-"reference_tests|golden|verify_tests:.*closed loop|install_examples|install_shared|abi_layout|api_docs|ratio_guard|sweep_slurm"}
cd "$build"
ctest --output-on-failure -j"$(nproc)" ${exclude:+-E "$exclude"} "$@"
